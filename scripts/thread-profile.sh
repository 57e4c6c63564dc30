#!/usr/bin/env bash
# Where a second thread's time goes: profiles the same bench run on one thread (pinned to CPU 0)
# and on two with perf, and prints, per function, the CPU time each run spent in it.
#
#   scripts/thread-profile.sh                   # campfire at 1,000 vortons / 50,000 tracers
#   VORTONS=4096 TRACERS=262144 FRAMES=300 scripts/thread-profile.sh
#
# The two runs do the same work: the bench fills the same scene and every stage gives the same
# result bit for bit on any thread count (the determinism rule of core/parallel.h). So CPU time
# the two-thread run spends beyond the one-thread run's in a function is what sharing the work
# costs there: lines the other core wrote and this one reads, stores to lines the other core
# holds. Time in TBB's runtime and in the kernel is the scheduling around the loops (a waiting
# thread spins and yields there). The timed steps' wall-clock figures come from the runs' own
# JSON. perf samples CPU time (cpu-clock), so the figures are CPU milliseconds per run,
# fill and warm-up included; the ratios are what to read.
#
# Needs perf (apt-get install linux-perf), python3 and jq. Takes a minute or two at the default
# counts.
set -euo pipefail

VORTONS="${VORTONS:-1000}"
TRACERS="${TRACERS:-50000}"
FRAMES="${FRAMES:-1000}"
FREQ="${FREQ:-4999}"
TOP="${TOP:-20}"
for tool in perf python3 jq; do
  command -v "$tool" >/dev/null || { echo "thread-profile.sh: $tool is required (apt-get install linux-perf python3 jq)" >&2; exit 1; }
done
source "$(dirname "${BASH_SOURCE[0]}")/release-cli.sh"  # ROOT, BUILD, CLI (built)
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

for t in 1 2; do
  pin=()
  [[ $t == 1 ]] && pin=(taskset -c 0)
  echo "thread-profile.sh: perf record, $t thread(s), $VORTONS vortons / $TRACERS tracers, $FRAMES frames" >&2
  "${pin[@]}" perf record -q -F "$FREQ" -o "$TMP/perf$t.data" "$CLI" bench "$ROOT/presets/campfire.json" \
    --vortons "$VORTONS" --tracers "$TRACERS" --threads "$t" --frames "$FRAMES" --json >"$TMP/bench$t.json" 2>"$TMP/perf$t.err" || {
    cat "$TMP/perf$t.err" >&2
    echo "thread-profile.sh: perf record failed (in a container, perf_event_paranoid may forbid it)" >&2
    exit 1
  }
  perf report -i "$TMP/perf$t.data" --no-children --sort dso,symbol -F sample,dso,symbol --stdio -g none 2>/dev/null \
    >"$TMP/report$t.txt"
done

python3 - "$TMP" "$FREQ" "$TOP" <<'EOF'
import json, re, sys
tmp, freq, top = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])

def short(sym):
    """A readable name for a symbol of the pyrograph code: the innermost pyro function it runs
    (a loop body names its stage), with the lambda's number."""
    s = re.sub(r"pyro::(parallelFor|parallelReduce)<", "", sym)
    m = re.search(r"pyro::((?:[A-Za-z_]\w*::)*?(?:\(anonymous namespace\)::)?[A-Za-z_]\w*)(?:<[^()]*>)?\(", s)
    if not m:  # a name perf shows without its parameters
        m = re.search(r"pyro::((?:\(anonymous namespace\)::|[A-Za-z_]\w*::)*[A-Za-z_]\w*)", s)
    if not m:
        return "tbb::parallel_sort (the tree's keys)" if "quick_sort" in sym else sym[:60]
    name = m.group(1)
    name = re.sub(r"^(sim|velocity_detail)::", "", name).replace("(anonymous namespace)::", "")
    lam = re.search(r"\{lambda\([^)]*\)#(\d+)\}", s[m.end():])
    return name + (f" (loop {lam.group(1)})" if lam else "")

def load(t):
    groups, funcs = {}, {}
    for line in open(f"{tmp}/report{t}.txt"):
        m = re.match(r"\s*(\d+)\s+(\S+)\s+\[(.)\]\s+(.*?)\s*$", line)
        if not m:
            continue
        n, dso, kind, sym = int(m.group(1)), m.group(2), m.group(3), m.group(4)
        if kind == "k":
            g = "kernel"
        elif "pyrograph" in dso:
            g = "pyrograph code"
            k = short(sym)
            funcs[k] = funcs.get(k, 0) + n
        elif "libtbb" in dso:
            g = "TBB runtime"
        else:
            g = "other (" + dso + ")" if dso in ("libc.so.6", "libm.so.6") else "other"
        groups[g] = groups.get(g, 0) + n
    return groups, funcs

g1, f1 = load(1)
g2, f2 = load(2)
b1 = json.load(open(f"{tmp}/bench1.json"))
b2 = json.load(open(f"{tmp}/bench2.json"))
ms = lambda n: n / freq * 1000.0

print(f"Campfire at {b1['vortons']:.0f} vortons / {b1['tracers']:.0f} tracers: {b1['ms_per_step']:.3f} ms a step on one thread, "
      f"{b2['ms_per_step']:.3f} on two ({b1['ms_per_step'] / b2['ms_per_step']:.2f}x), {b1['frames']} timed steps "
      f"after filling; CPU time of each whole run (perf, {freq:.0f} Hz).\n")
print("| where | 1 thread, CPU ms | 2 threads, CPU ms | 2 / 1 |")
print("|---|---:|---:|---:|")
for g in sorted(set(g1) | set(g2), key=lambda k: -(g1.get(k, 0) + g2.get(k, 0))):
    a, b = g1.get(g, 0), g2.get(g, 0)
    print(f"| {g} | {ms(a):.0f} | {ms(b):.0f} | {b / a:.2f} |" if a else f"| {g} | 0 | {ms(b):.0f} | |")
a, b = sum(g1.values()), sum(g2.values())
print(f"| all | {ms(a):.0f} | {ms(b):.0f} | {b / a:.2f} |\n")

print(f"Functions of the pyrograph code, by the CPU time two threads spent beyond one ({top} largest):\n")
print("| function | 1 thread, CPU ms | 2 threads, CPU ms | 2 / 1 | extra CPU ms |")
print("|---|---:|---:|---:|---:|")
rows = sorted(set(f1) | set(f2), key=lambda k: -(f2.get(k, 0) - f1.get(k, 0)))
for k in rows[:top]:
    a, b = f1.get(k, 0), f2.get(k, 0)
    ratio = f"{b / a:.2f}" if a else ""
    print(f"| {k} | {ms(a):.0f} | {ms(b):.0f} | {ratio} | {ms(b - a):+.0f} |")
a, b = sum(f1.values()), sum(f2.values())
print(f"| all pyrograph code | {ms(a):.0f} | {ms(b):.0f} | {b / a:.2f} | {ms(b - a):+.0f} |")
EOF
