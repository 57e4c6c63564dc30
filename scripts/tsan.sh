#!/usr/bin/env bash
# ThreadSanitizer run of the threaded tests (ctest label "threads"): core's 1-vs-2-thread
# determinism tests of the velocity solvers and of the whole simulation.
#
# Debian's libtbb is not built with TSan, so every task hand-off inside it would look like a
# race. This script therefore builds oneTBB itself with -fsanitize=thread, from Debian 12's
# own source package (apt-get source onetbb; it adds a deb-src entry if there is none), into
# build-tsan-tbb/, and points the tsan preset at it.
#
#   scripts/tsan.sh          (or: make tsan)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
TBB=$ROOT/build-tsan-tbb
if [ ! -f "$TBB/install/lib/cmake/TBB/TBBConfig.cmake" ]; then
  mkdir -p "$TBB/src"
  if ! ls "$TBB"/src/onetbb_*.orig.tar.* >/dev/null 2>&1; then
    if ! grep -rqs "deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/ 2>/dev/null; then
      printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
        > /etc/apt/sources.list.d/pyrograph-deb-src.sources
      apt-get update -qq
    fi
    (cd "$TBB/src" && apt-get source -qq --download-only onetbb)
  fi
  (cd "$TBB/src" && rm -rf oneTBB-* && tar xf onetbb_*.orig.tar.*)
  SRC=$(ls -d "$TBB"/src/oneTBB-*/ | head -1)
  cmake -S "$SRC" -B "$TBB/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_TEST=OFF \
    -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF -DTBB_SANITIZE=thread \
    -DCMAKE_INSTALL_PREFIX="$TBB/install"
  cmake --build "$TBB/build" -j "${JOBS:-2}"
  cmake --install "$TBB/build"
fi
if [ ! -f build-tsan/build.ninja ]; then cmake --preset tsan; fi
# Only the executables of the "threads" label (ctest -N -L threads lists them).
cmake --build build-tsan -j "${JOBS:-2}" --target velocity_determinism \
  sim_results_at_1_and_2_threads_are_bitwise_identical
ldd build-tsan/tests/core/velocity_determinism | grep -q "$TBB/install" ||
  { echo "tsan.sh: the tests do not link the TSan-built libtbb" >&2; exit 1; }
# TSan runs 5-15x slower: give QtTest's per-function watchdog 30 minutes instead of 5.
export QTEST_FUNCTION_TIMEOUT=${QTEST_FUNCTION_TIMEOUT:-1800000}
TSAN_OPTIONS="halt_on_error=0 second_deadlock_stack=1 suppressions=$ROOT/tests/tsan.supp ${TSAN_OPTIONS:-}" \
  ctest --preset tsan
