#!/usr/bin/env bash
# Soak: steps every shipped preset for 10,000 frames (or FRAMES), checking after every frame
# that every particle field is finite, mass fractions stay in [0,1] and counts stay within
# their caps. Prints a Markdown table (docs/reliability.md records the last run) and writes
# $BUILD_DIR/soak.json. Exits non-zero if any preset fails.
#
#   scripts/soak.sh [pyrograph-soak flags...] [FILE...]
#   FRAMES=10000 THREADS=2 BUILD_DIR=build
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD_DIR:-build}
if [ ! -f "$BUILD/build.ninja" ]; then cmake --preset default; fi
cmake --build "$BUILD" --target pyrograph-soak -j "${JOBS:-2}"
exec "$BUILD/tests/reliability/pyrograph-soak" --frames "${FRAMES:-10000}" --threads "${THREADS:-2}" \
  --json "$BUILD/soak.json" "$@"
