# Pyrograph: the two commands of the quick start are `make run` and `make test`.
# Both install missing Debian packages, configure and build first.

PRESET ?= default
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
PRESET_FILE ?= presets/campfire.json

.PHONY: all deps configure build test test-asan tsan run bench tracer-instructions thread-profile soak fuzz fuzz-smoke clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@if [ ! -f $(BUILD_DIR)/build.ninja ]; then cmake --preset $(PRESET); fi

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	ctest --preset $(PRESET)

# ASan + UBSan build of core and nodes, and their tests.
test-asan: deps
	@if [ ! -f build-asan/build.ninja ]; then cmake --preset asan; fi
	cmake --build build-asan -j $(JOBS)
	ctest --preset asan

# ThreadSanitizer run of the threaded tests, against a TSan-built oneTBB (scripts/tsan.sh).
tsan: deps
	bash scripts/tsan.sh

# Opens the editor on the default preset; without a display, bakes it headlessly instead.
run: build
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then \
	  $(BUILD_DIR)/app/editor/pyrograph $(PRESET_FILE); \
	else \
	  echo "make run: no display (DISPLAY and WAYLAND_DISPLAY are unset), so baking $(PRESET_FILE) headlessly to bake/ instead."; \
	  $(BUILD_DIR)/app/cli/pyrograph-cli bake $(PRESET_FILE) --frames 1-48 --out bake; \
	fi

bench: deps
	@if [ ! -f build-release/build.ninja ]; then cmake --preset release; fi
	cmake --build build-release -j $(JOBS)
	bash scripts/bench.sh

# Instructions per tracer of the tracer passes and their instructions per cycle (callgrind).
tracer-instructions: deps
	@if [ ! -f build-release/build.ninja ]; then cmake --preset release; fi
	cmake --build build-release -j $(JOBS)
	bash scripts/tracer-instructions.sh

# Where a second thread's time goes: CPU time per function on one thread and on two (perf).
thread-profile: deps
	@if [ ! -f build-release/build.ninja ]; then cmake --preset release; fi
	cmake --build build-release -j $(JOBS)
	bash scripts/thread-profile.sh

soak: build
	bash scripts/soak.sh

fuzz: deps
	bash scripts/fuzz.sh

# CI's short run of the same: builds core and nodes with clang (a second compiler catches code
# that only GCC happens to accept) and runs 20,000 inputs from the seed corpus.
fuzz-smoke: deps
	bash scripts/fuzz.sh 20000

clean:
	rm -rf build build-asan build-tsan build-tsan-tbb build-release build-fuzz
