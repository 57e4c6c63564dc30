#!/usr/bin/env bash
# Builds the libFuzzer target with clang-14 (ASan + UBSan, coverage on core and nodes) in
# build-fuzz/ and runs it, seeded from presets/, tests/data/bad/ and tests/fuzz/corpus/.
#
#   scripts/fuzz.sh [RUNS] [extra libFuzzer flags...]      (RUNS default 100000; -1 = forever)
#   FUZZ_BUILD_DIR=... to build elsewhere.
# New interesting inputs go to $FUZZ_BUILD_DIR/fuzz-corpus; crashes to $FUZZ_BUILD_DIR/fuzz-artifacts.
# Copy a crash into tests/fuzz/corpus/ once it is fixed, so the replay test keeps it fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
RUNS=${1:-100000}
shift || true
BUILD=${FUZZ_BUILD_DIR:-build-fuzz}

if [ ! -f "$BUILD/build.ninja" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DPYROGRAPH_FUZZ=ON -DBUILD_TESTING=OFF -DPYROGRAPH_BUILD_APP=OFF -DPYROGRAPH_BUILD_BAKE=OFF
fi
cmake --build "$BUILD" --target pyrograph-fuzz-preset -j "${JOBS:-2}"

mkdir -p "$BUILD/fuzz-corpus" "$BUILD/fuzz-artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$BUILD"
exec ./tests/fuzz/pyrograph-fuzz-preset \
  -runs="$RUNS" -jobs=1 -workers=1 -max_len=65536 -timeout=30 -rss_limit_mb=4096 \
  -dict="$ROOT/tests/fuzz/preset.dict" -artifact_prefix=fuzz-artifacts/ -print_final_stats=1 \
  "$@" \
  fuzz-corpus "$ROOT/presets" "$ROOT/tests/data/bad" "$ROOT/tests/fuzz/corpus"
