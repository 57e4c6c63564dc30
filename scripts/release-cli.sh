# Sourced by the scripts that time the release build's pyrograph-cli (bench.sh,
# tracer-instructions.sh): configures build-release with `cmake --preset release` when it is
# missing (or $BUILD when set), builds the CLI, and sets ROOT, BUILD and CLI.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build-release}"
if [[ ! -f "$BUILD/build.ninja" ]]; then
  (cd "$ROOT" && cmake --preset release >&2)
fi
cmake --build "$BUILD" --target pyrograph-cli >&2
CLI="$BUILD/app/cli/pyrograph-cli"
