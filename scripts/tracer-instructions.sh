#!/usr/bin/env bash
# Instructions per tracer of the two tracer passes (advect, tracer transfer) and the
# instructions per cycle they run at: the profile behind "Sixteenth pass, in short" in
# docs/performance.md (issue 5's tracer target).
#
#   scripts/tracer-instructions.sh             # 1,000 vortons, 50,000 tracers
#   VORTONS=2000 TRACERS=100000 scripts/tracer-instructions.sh
#
# Counts: callgrind runs the bench twice on one thread, with 40 and with 10 timed frames; the
# fill and the warm-up are the same in both (the simulation is deterministic), so the
# difference is 30 steady-state frames. Each pass is every function whose name holds its
# stage's (its loops are lambdas inside the stage). Times: the 1-thread bench pinned to CPU
# $CPU, with the core's clock measured before and after by a chain of dependent adds
# (scripts/clock.cpp). Needs valgrind, jq and a C++ compiler; takes a few minutes.
set -euo pipefail

VORTONS="${VORTONS:-1000}"
TRACERS="${TRACERS:-50000}"
CPU="${CPU:-0}"
for tool in valgrind callgrind_annotate jq c++; do
  command -v "$tool" >/dev/null || { echo "tracer-instructions.sh: $tool is required (apt-get install valgrind jq g++)" >&2; exit 1; }
done
source "$(dirname "${BASH_SOURCE[0]}")/release-cli.sh"  # ROOT, BUILD, CLI (built)
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
c++ -O2 -o "$TMP/clock" "$ROOT/scripts/clock.cpp"

echo "tracer-instructions.sh: callgrind, 10 and 40 frames (both at once)" >&2
for f in 10 40; do
  valgrind --tool=callgrind --callgrind-out-file="$TMP/cg$f" "$CLI" bench "$ROOT/presets/campfire.json" \
    --vortons "$VORTONS" --tracers "$TRACERS" --threads 1 --frames "$f" --json >"$TMP/b$f.json" 2>/dev/null &
done
wait
# instructions of every function whose name contains $2, in callgrind file $1 (all functions:
# the default threshold lists only those that make up 99% of the total)
instr() { callgrind_annotate --threshold=100 "$1" 2>/dev/null | awk -v pat="$2" 'index($0, pat) && $1 ~ /^[0-9,]+$/ { gsub(",", "", $1); s += $1 } END { printf "%.0f\n", s }'; }
tracers=$(jq .tracers "$TMP/b40.json")
substeps=$(jq .substeps "$TMP/b40.json")
a10=$(instr "$TMP/cg10" advectStage); a40=$(instr "$TMP/cg40" advectStage)
t10=$(instr "$TMP/cg10" tracerTransferStage); t40=$(instr "$TMP/cg40" tracerTransferStage)

echo "tracer-instructions.sh: 1-thread bench on CPU $CPU, clock before and after" >&2
g0=$(taskset -c "$CPU" "$TMP/clock")
b=$(taskset -c "$CPU" "$CLI" bench "$ROOT/presets/campfire.json" --vortons "$VORTONS" --tracers "$TRACERS" --threads 1 --frames 300 --json)
g1=$(taskset -c "$CPU" "$TMP/clock")

jq -rn --arg VORTONS "$VORTONS" --argjson a "$((a40 - a10))" --argjson t "$((t40 - t10))" --argjson n "$tracers" --argjson sub "$substeps" \
  --argjson g0 "$g0" --argjson g1 "$g1" --argjson b "$b" '
  def f(x; d): x * pow(10; d) | round / pow(10; d);
  ($a / 30 / $n / $sub) as $ai | ($t / 30 / $n) as $ti |
  (($g0 + $g1) / 2) as $ghz |
  ($b.stages.advect / $b.substeps * 1e6 / $b.tracers) as $ans |
  ($b.stages.tracerTransfer * 1e6 / $b.tracers) as $tns |
  "Campfire at \($VORTONS) vortons / \($n) tracers, one thread; clock \(f($g0;2))-\(f($g1;2)) GHz.\n",
  "| pass | instructions per tracer | ns per tracer | cycles per tracer | instructions per cycle |",
  "|---|---:|---:|---:|---:|",
  "| advect (per substep) | \(f($ai;1)) | \(f($ans;2)) | \(f($ans * $ghz;1)) | \(f($ai / ($ans * $ghz);2)) |",
  "| tracer transfer (per frame) | \(f($ti;1)) | \(f($tns;2)) | \(f($tns * $ghz;1)) | \(f($ti / ($tns * $ghz);2)) |",
  "| both, one substep | \(f($ai + $ti;1)) | \(f($ans + $tns;2)) | \(f(($ans + $tns) * $ghz;1)) | \(f(($ai + $ti) / (($ans + $tns) * $ghz);2)) |"
'
