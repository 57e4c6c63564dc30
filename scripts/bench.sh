#!/usr/bin/env bash
# Runs the performance measurements of issue 5 with pyrograph-cli and prints them as markdown
# tables (the body of docs/performance.md). Every comparison is measured in this one run.
#
#   scripts/bench.sh                 # build build-release if needed, print markdown
#   scripts/bench.sh -o docs/performance.md
#   FRAMES=30 scripts/bench.sh       # fewer timed steps (quicker, noisier)
#   SEEDS=1 scripts/bench.sh         # skip the target rows' runs over seeds 2..SEEDS (default 5)
#   TARGET_REPEATS=1 scripts/bench.sh  # one run per target row instead of the best of 3
#
# Needs: cmake, ninja, jq. Uses 2 threads unless THREADS is set.
set -euo pipefail

FRAMES="${FRAMES:-100}"
THREAD_REPEATS="${THREAD_REPEATS:-3}"
TARGET_REPEATS="${TARGET_REPEATS:-3}"
THREADS="${THREADS:-2}"
OUT=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -o|--output) OUT="$2"; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "bench.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
command -v jq >/dev/null || { echo "bench.sh: jq is required (apt-get install jq)" >&2; exit 1; }

source "$(dirname "${BASH_SOURCE[0]}")/release-cli.sh"  # ROOT, BUILD, CLI (built)
CAMPFIRE="$ROOT/presets/campfire.json"

log() { echo "bench.sh: $*" >&2; }
# bench_cli PRESET VORTONS TRACERS [args]: JSON of one scene benchmark; with PIN=N set, pinned
# to CPU N (taskset)
bench_cli() {
  local preset="$1" v="$2" t="$3"; shift 3
  log "bench $(basename "$preset") vortons=$v tracers=$t $*${PIN:+ on cpu $PIN}"
  ${PIN:+taskset -c "$PIN"} "$CLI" bench "$preset" --vortons "$v" --tracers "$t" --frames "$FRAMES" --json "$@"
}
# bench PRESET VORTONS TRACERS THREADS [extra args]: the same on THREADS threads
bench() {
  local preset="$1" v="$2" t="$3" th="$4"; shift 4
  bench_cli "$preset" "$v" "$t" --threads "$th" "$@"
}
f2() { printf "%.2f" "$1"; }
f3() { printf "%.3f" "$1"; }
# best A M: the smaller of A and M (M empty: A)
best() { awk -v a="$1" -v m="$2" 'BEGIN{print (m == "" || a < m) ? a : m}'; }

{
echo "## Machine"
echo
echo "| | |"
echo "|---|---|"
echo "| CPU | $(lscpu | sed -n 's/^Model name: *//p' | head -1) (family $(lscpu | sed -n 's/^CPU family: *//p' | head -1), model $(lscpu | sed -n 's/^Model: *//p' | head -1)) |"
echo "| Cores used | $THREADS of $(nproc) |"
echo "| Memory | $(free -g | awk '/^Mem:/{print $2}') GiB |"
echo "| Compiler | $(c++ --version | head -1) |"
echo "| Build | Release (\`cmake --preset release\`), commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown) |"
echo "| Date | $(date -u '+%Y-%m-%d %H:%M UTC') |"
echo "| Timed steps per measurement | $FRAMES (after filling and 10 warm-up steps) |"
echo

# ---- memory bandwidth ----
log "triad bandwidth"
BW=$("$CLI" bench --bandwidth --threads "$THREADS" --json)
BW_GBS=$(jq '.bandwidth.triad_gb_per_s' <<<"$BW")
echo "## Memory bandwidth (STREAM-style triad, $THREADS threads)"
echo
echo "| GB/s | arrays | best of |"
echo "|---:|---|---:|"
echo "| $(f2 "$BW_GBS") | 3 x $(jq '.bandwidth.array_mib' <<<"$BW") MiB | $(jq '.bandwidth.repeats' <<<"$BW") |"
echo

# ---- targets ----
# Other guests on the host only ever slow a run down, so each target row is the best (fewest ms
# per step) of TARGET_REPEATS runs, as the threads table below takes the best of its runs; the
# other runs are listed. The table of seeds below uses each row's first run, so that its mean
# stays a mean of single runs. Every table after it compares against the best run.
echo "## Targets ($THREADS threads, steady state, best of $TARGET_REPEATS runs)"
echo
echo "| scene | vortons | tracers | ms per step | target ms | met | substeps | ms per substep | grid points computed | all runs ms |"
echo "|---|---:|---:|---:|---:|---|---:|---:|---:|---|"
declare -A RESULT FIRST
for row in "small 1000 50000 1.5" "large 2000 100000 4.5" "campfire 4096 262144 12"; do
  read -r name v t target <<<"$row"
  j="" all=""
  for ((r = 1; r <= TARGET_REPEATS; ++r)); do
    k=$(bench "$CAMPFIRE" "$v" "$t" "$THREADS" --bandwidth)
    [[ -z "$j" ]] && FIRST[$name]="$k"
    all="$all $(f2 "$(jq .ms_per_step <<<"$k")")"
    if [[ -z "$j" ]] || [[ $(jq -n "$(jq .ms_per_step <<<"$k") < $(jq .ms_per_step <<<"$j")") == true ]]; then j="$k"; fi
  done
  RESULT[$name]="$j"
  ms=$(jq '.ms_per_step' <<<"$j")
  met=$(awk -v a="$ms" -v b="$target" 'BEGIN{print (a<=b)?"yes":"no"}')
  echo "| $name | $(jq '.vortons|round' <<<"$j") | $(jq '.tracers|round' <<<"$j") | $(f2 "$ms") | $target | $met | $(f2 "$(jq '.substeps' <<<"$j")") | $(f2 "$(jq '.ms_per_step / .substeps' <<<"$j")") | $(jq '.grid_points_computed|round' <<<"$j") of $(jq '.grid_points|round' <<<"$j") |${all} |"
done
echo

# ---- the same targets over seeds ----
# The substep count of a row is set by its fastest particle and is chaotic: any change to the
# code, or the seed, moves it (docs/performance.md). So the target rows run again with seeds 2
# to SEEDS, and the table gives their mean beside the range.
SEEDS="${SEEDS:-5}"
if (( SEEDS > 1 )); then
  echo "## Targets over $SEEDS seeds ($THREADS threads, one run each; seed 1 is the first run of the row above)"
  echo
  echo "| scene | target ms | mean ms per step | range | mean substeps | range | mean ms per substep | met on average |"
  echo "|---|---:|---:|---|---:|---|---:|---|"
  for row in "small 1000 50000 1.5" "large 2000 100000 4.5" "campfire 4096 262144 12"; do
    read -r name v t target <<<"$row"
    runs="${FIRST[$name]}"
    for ((seed = 2; seed <= SEEDS; ++seed)); do
      seeded="$(mktemp --suffix=.json)"
      jq "(.nodes[] | select(.type == \"solver\") | .params.seed) = $seed" "$CAMPFIRE" > "$seeded"
      runs="$runs"$'\n'"$(bench "$seeded" "$v" "$t" "$THREADS")"
      rm -f "$seeded"
    done
    stats=$(jq -s '{ms: (map(.ms_per_step) | add / length), msLo: (map(.ms_per_step) | min), msHi: (map(.ms_per_step) | max),
                    sub: (map(.substeps) | add / length), subLo: (map(.substeps) | min), subHi: (map(.substeps) | max),
                    per: (map(.ms_per_step / .substeps) | add / length)}' <<<"$runs")
    mean=$(jq .ms <<<"$stats")
    met=$(awk -v a="$mean" -v b="$target" 'BEGIN{print (a<=b)?"yes":"no"}')
    echo "| $name | $target | $(f2 "$mean") | $(f2 "$(jq .msLo <<<"$stats")")–$(f2 "$(jq .msHi <<<"$stats")") | $(f2 "$(jq .sub <<<"$stats")") | $(f2 "$(jq .subLo <<<"$stats")")–$(f2 "$(jq .subHi <<<"$stats")") | $(f2 "$(jq .per <<<"$stats")") | $met |"
  done
  echo
fi

# ---- previous designs, side by side ----
# versus FILTER TITLE OLD_LABEL NEW_LABEL ROW...: the campfire changed by the jq FILTER (the
# previous design) against this run's target rows, one table row per "name vortons tracers".
# VERSUS_ARGS adds bench arguments to the previous design's runs.
versus() {
  local filter="$1" title="$2" old="$3" new="$4"; shift 4
  local -a extra; read -r -a extra <<<"${VERSUS_ARGS:-}"
  local preset; preset="$(mktemp --suffix=.json)"
  jq "$filter" "$CAMPFIRE" > "$preset"
  echo "## $title"
  echo
  echo "| scene | vortons | tracers | $old ms per step | substeps | $new ms per step | substeps | speed-up |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|"
  local row name v t a b
  for row in "$@"; do
    read -r name v t <<<"$row"
    a=$(bench "$preset" "$v" "$t" "$THREADS" "${extra[@]}")
    b="${RESULT[$name]}"
    echo "| $name | $v | $t | $(f2 "$(jq .ms_per_step <<<"$a")") | $(f2 "$(jq .substeps <<<"$a")") | $(f2 "$(jq .ms_per_step <<<"$b")") | $(f2 "$(jq .substeps <<<"$b")") | $(f2 "$(jq -n "$(jq .ms_per_step <<<"$a") / $(jq .ms_per_step <<<"$b")")") |"
  done
  rm -f "$preset"
  echo
}

# The previous grid design used a fixed 32^3 velocity grid (about 33 points per vorton at 1k
# vortons), so the CFL limit asked for ~3x more substeps and every grid pass was 33x larger.
versus '(.nodes[] | select(.type == "solver") | .params.grid_sizing) = "fixed"' \
  "Against the previous design: fixed 32-point grid vs a grid sized per vorton ($THREADS threads)" "fixed 32" "per vorton" \
  "small 1000 50000" "campfire 4096 262144"

# The previous velocity grid computed every point each substep; now only the points within a
# cell of a particle are (VelocityGridFill, bit-identical results).
VERSUS_ARGS="--grid-fill whole" versus '.' \
  "Against the previous design: every velocity-grid point vs the points around the particles ($THREADS threads)" "whole grid" "around particles" \
  "small 1000 50000" "large 2000 100000" "campfire 4096 262144"

# The design before the subgrid model: the same campfire with subgrid_constant 0, whose
# unresolved vorticity drove the particles to 15-28 m/s and the CFL limit to 3-5 substeps.
versus '(.nodes[] | select(.type == "solver") | .params.subgrid_constant) = 0' \
  "Against the design without the subgrid model (campfire with subgrid_constant 0, $THREADS threads)" "without:" "with (0.3):" \
  "small 1000 50000" "large 2000 100000" "campfire 4096 262144"

# The design before auto-mollification: the same campfire with auto_mollify 0, whose vortons
# smaller than a cell pushed themselves through their own unresolved swirl (docs/physics.md), so a
# few old, over-stretched pairs set the CFL substep count.
versus '(.nodes[] | select(.type == "solver") | .params.auto_mollify) = 0' \
  "Against the design without auto-mollification (campfire with auto_mollify 0, $THREADS threads)" "without:" "with (0.5):" \
  "small 1000 50000" "large 2000 100000" "campfire 4096 262144"

# The design before Adams-Bashforth tracers (preset version 5): the same campfire with every
# tracer moved by the vortons' midpoint rule, two velocity samples per tracer and substep
# instead of one (docs/physics.md, "Advect"). Substep counts are chaotic: compare ms per substep.
versus '(.nodes[] | select(.type == "solver") | .params.tracer_advection) = "as_vortons"' \
  "Against the design with midpoint-rule tracers (campfire with tracer_advection as_vortons, $THREADS threads)" "midpoint:" "Adams-Bashforth:" \
  "small 1000 50000" "large 2000 100000" "campfire 4096 262144"

# ---- per-stage breakdown ----
echo "## Per-stage milliseconds ($THREADS threads)"
echo
echo "The velocity stage's time includes the vortons' PSE rows, which it builds beside the solve"
echo "for the diffusion, heat and buoyancy stages (those then only read them), and the kill"
echo "stage's the tracer transfer's gather of the vortons onto the fluid grid, beside its cull."
echo
echo "| stage | small | large | campfire |"
echo "|---|---:|---:|---:|"
for stage in $(jq -r '.stages|keys_unsorted[]' <<<"${RESULT[campfire]}"); do
  echo "| $stage | $(f3 "$(jq ".stages[\"$stage\"]" <<<"${RESULT[small]}")") | $(f3 "$(jq ".stages[\"$stage\"]" <<<"${RESULT[large]}")") | $(f3 "$(jq ".stages[\"$stage\"]" <<<"${RESULT[campfire]}")") |"
done
echo "| **step** | **$(f3 "$(jq .ms_per_step <<<"${RESULT[small]}")")** | **$(f3 "$(jq .ms_per_step <<<"${RESULT[large]}")")** | **$(f3 "$(jq .ms_per_step <<<"${RESULT[campfire]}")")** |"
echo

# ---- tracer passes against the bandwidth bound ----
echo "## Tracer passes against the memory-bandwidth bound"
echo
echo "Two bounds at the triad bandwidth measured in the same run. \"Fields\": every tracer field"
echo "read and written once per step (2 x the size of all fields). \"Moved\": the bytes the passes"
echo "move, 44 per tracer per substep (advection under the midpoint rule; 56 under Adams–Bashforth,"
echo "which also reads the stored velocity) plus 32 per frame (transfer). The transfer's time is"
echo "its samples at the tracers: its gather of the vortons onto the fluid grid (work per grid point"
echo "and vorton, not per tracer) runs in the kill stage, beside the tracers' cull."
echo
echo "| scene | tracers | bytes per tracer | bytes moved per step | advect + transfer ms | fields bound ms | ratio | moved bound ms | ratio | triad GB/s |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for name in small large campfire; do
  j="${RESULT[$name]}"
  echo "| $name | $(jq '.tracers|round' <<<"$j") | $(jq .bytes_per_tracer <<<"$j") | $(f2 "$(jq .tracer_bytes_moved_per_step <<<"$j")") | $(f3 "$(jq .tracer_pass_ms <<<"$j")") | $(f3 "$(jq .tracer_bound_ms <<<"$j")") | $(f2 "$(jq .tracer_pass_vs_bound <<<"$j")") | $(f3 "$(jq .tracer_moved_bound_ms <<<"$j")") | $(f2 "$(jq .tracer_pass_vs_moved_bound <<<"$j")") | $(f2 "$(jq .bandwidth.triad_gb_per_s <<<"$j")") |"
done
echo

# ---- threads ----
# Beside 1 and 2 threads, two copies of the scene run at once, one thread each ("bench --copies
# 2": the copies never wait for each other): their throughput against one copy alone is the
# most two threads can give this workload on this machine, whose two vCPUs share a host that
# also runs other guests.
echo "## Threads"
echo
echo "The VM's timings drift by 10-30% between runs (other guests share the host), so 1 thread,"
echo "2 copies at once and 2 threads are run alternately, $THREAD_REPEATS times each, and the best of each"
echo "is compared. A 1-thread run is one run pinned to each vCPU in turn (taskset), the faster kept."
echo "Ceiling: 2 x (1 thread) / (the copies' ms per step at their mean rate, the harmonic mean of"
echo "the two; each copy's own is in the last column, as c1+c2). Round trip: a cache line handed"
echo "between the two vCPUs and back (\`bench --latency\`, median of 5), measured before each"
echo "alternation: what every loop pays when one core reads what the other has just written."
echo "Fork-join: the same command's parallel loop of 8 chunks of 1.25 us on 2 threads, its time"
echo "over work / 2 (the median of the alternations' measurements)."
echo
echo "| scene | vortons / tracers | 1 thread ms | 2 copies at once, ms each | 2 threads ms | ceiling | speed-up | speed-up / ceiling | round trip ns | fork-join us | all runs (round trip ns: 1 / copies / 2) |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
for spec in "small 1000 50000" "campfire 4096 262144"; do
  read -r name v t <<<"$spec"
  one=""; cop=""; two=""; runs=""; trips=""; forks=""
  for r in $(seq "$THREAD_REPEATS"); do
    lj=$("$CLI" bench --latency --threads 2 --json)
    trip=$(jq '.latency.round_trip_ns // empty' <<<"$lj")
    trips="$trips ${trip:-nan}"
    forks="$forks $(jq '.latency.fork_join.overhead_us' <<<"$lj")"
    a=""
    # One thread on each vCPU in turn (taskset), the best kept: the vCPUs of this VM type have
    # been measured to differ in speed by up to 1.35x, and a speed-up must be taken against the
    # fastest single core, not against whichever one the scheduler picked.
    for cpu in $(seq 0 $(($(nproc) - 1))); do
      x=$(PIN=$cpu bench "$CAMPFIRE" "$v" "$t" 1 | jq .ms_per_step)
      a=$(best "$x" "$a")
    done
    cj=$(bench_cli "$CAMPFIRE" "$v" "$t" --copies 2)
    c=$(jq .ms_per_step <<<"$cj")
    b=$(bench "$CAMPFIRE" "$v" "$t" 2 | jq .ms_per_step)
    runs="$runs ${trip:+$(printf "%.0f" "$trip") ns: }$(f2 "$a") / $(f2 "$(jq '.copy_ms_per_step[0]' <<<"$cj")")+$(f2 "$(jq '.copy_ms_per_step[1]' <<<"$cj")") / $(f2 "$b");"
    one=$(best "$a" "$one"); cop=$(best "$c" "$cop"); two=$(best "$b" "$two")
  done
  ceiling=$(awk -v a="$one" -v c="$cop" 'BEGIN{print 2*a/c}')
  speedup=$(awk -v a="$one" -v b="$two" 'BEGIN{print a/b}')
  # The median of the round trips measured before the alternations (blank on one CPU).
  trip=$({ tr ' ' '\n' <<<"$trips" | grep -v -e '^$' -e nan || true; } | sort -g | awk '{a[NR]=$1} END{if (NR) printf "%.0f", a[int((NR+1)/2)]}')
  fork=$({ tr ' ' '\n' <<<"$forks" | grep -v -e '^$' -e null || true; } | sort -g | awk '{a[NR]=$1} END{if (NR) printf "%.1f", a[int((NR+1)/2)]}')
  echo "| $name | $v / $t | $(f2 "$one") | $(f2 "$cop") | $(f2 "$two") | $(f2 "$ceiling") | $(f2 "$speedup") | $(f2 "$(awk -v s="$speedup" -v c="$ceiling" 'BEGIN{print s/c}')") | $trip | $fork |$runs |"
done
echo

# ---- velocity solvers ----
# Two vorticity fields in the same ball: solenoidal (smooth and divergence-free, as a resolved
# vorticity field is) and random (an independent vector per vorton: not divergence-free, the
# worst case for the treecode's far field). theta 0.5 is the solver's default.
log "velocity solvers at 16384 vortons"
echo "## Velocity solve at 16384 vortons ($THREADS threads)"
echo
echo "| field | theta | method | ms (build + evaluate at every vorton) | build ms | relative L2 error vs direct | speed-up vs direct |"
echo "|---|---:|---|---:|---:|---:|---:|"
for field in solenoidal random; do
  for theta in 0.5 0.6 0.7; do
    VJ=$("$CLI" bench --velocity --vortons 16384 --threads "$THREADS" --field "$field" --theta "$theta" --json)
    methods="treecode"
    [ "$theta" = 0.5 ] && methods="direct treecode poisson"
    for m in $methods; do
      echo "| $field | $theta | $m | $(f2 "$(jq ".velocity.methods.$m.ms" <<<"$VJ")") | $(f2 "$(jq ".velocity.methods.$m.update_ms" <<<"$VJ")") | $(printf "%.2e" "$(jq ".velocity.methods.$m.rel_l2_error" <<<"$VJ")") | $(f2 "$(jq ".velocity.methods.$m.speedup_vs_direct" <<<"$VJ")") |"
    done
  done
done
echo

# ---- scaling ----
echo "## Scaling with tracers (2048 vortons, $THREADS threads)"
echo
echo "Linear cost means a constant time per tracer. The chaotic flow asks for a different number"
echo "of CFL substeps in each run, and advection runs every substep, so the last column divides"
echo "advection by the substeps (the transfer runs once per frame)."
echo
echo "| tracers | ms per step | substeps | ns per tracer (advect + transfer) | ns per tracer (advect per substep + transfer) |"
echo "|---:|---:|---:|---:|---:|"
for t in 65536 131072 262144 524288 1048576; do
  j=$(bench "$CAMPFIRE" 2048 "$t" "$THREADS")
  echo "| $t | $(f2 "$(jq .ms_per_step <<<"$j")") | $(f2 "$(jq .substeps <<<"$j")") | $(f2 "$(jq '.tracer_pass_ms * 1e6 / .tracers' <<<"$j")") | $(f2 "$(jq '(.stages.advect / .substeps + .stages.tracerTransfer) * 1e6 / .tracers' <<<"$j")") |"
done
echo
echo "## Scaling with vortons (65536 tracers, $THREADS threads)"
echo
echo "N log N cost means a constant velocity time per substep / (N log2 N). The velocity grid has"
echo "4 points per vorton up to the preset's cap of 32 points along its longest axis (grid points"
echo "column, last step), so past the cap the fill stops growing with the vortons. The velocity"
echo "time includes the PSE rows (built beside the solve; linear in N at a fixed neighbour count),"
echo "so the last column holds only the diffusion's iterations."
echo
echo "| vortons | ms per step | substeps | grid points | velocity ms per substep | velocity ns / (N log2 N) | diffuse ms per substep |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for v in 1024 2048 4096 8192 16384 32768; do
  j=$(bench "$CAMPFIRE" "$v" 65536 "$THREADS")
  echo "| $v | $(f2 "$(jq .ms_per_step <<<"$j")") | $(f2 "$(jq .substeps <<<"$j")") | $(jq '.grid_points|round' <<<"$j") | $(f2 "$(jq '.stages.velocity / .substeps' <<<"$j")") | $(f3 "$(jq '.stages.velocity / .substeps * 1e6 / (.vortons * (.vortons|log2))' <<<"$j")") | $(f2 "$(jq '.stages.diffuse / .substeps' <<<"$j")") |"
done
echo

# ---- memory ----
echo "## Memory (peak resident set, 300 frames of each preset at its own caps, $THREADS threads)"
echo
echo "| preset | peak RSS MiB | vortons | tracers |"
echo "|---|---:|---:|---:|"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for p in "$ROOT"/presets/*.json; do
  log "memory $(basename "$p")"
  /usr/bin/time -f "%M" -o "$TMP/rss" "$CLI" simulate "$p" --frames 300 --threads "$THREADS" --stats-json "$TMP/stats.json" >/dev/null
  last=$(jq '.frames[-1]' "$TMP/stats.json")
  echo "| $(basename "$p" .json) | $(awk '{printf "%.1f", $1/1024}' "$TMP/rss") | $(jq .vortons <<<"$last") | $(jq .tracers <<<"$last") |"
done
echo
j="${RESULT[campfire]}"
echo "Particle state: $(jq .bytes_per_vorton <<<"$j") bytes per vorton, $(jq .bytes_per_tracer <<<"$j") bytes per tracer"
echo "(sum of the structure-of-arrays fields; the velocity grid and octree come on top)."
echo
echo "Reproduce: \`scripts/bench.sh\` (or \`make bench\`); single rows with"
echo "\`build-release/app/cli/pyrograph-cli bench presets/campfire.json --vortons 4096 --tracers 262144 --threads 2\`."
} > "${OUT:-/dev/stdout}"
