// The one fuzz harness: load + validate + compile + runtime round trip + a few steps.
// Used by the libFuzzer target (tests/fuzz/fuzz_preset.cpp) and by the corpus replay test
// (tests/reliability/corpus_replay_test.cpp) that every normal build runs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pyro {
class Simulation;
}

namespace pyro::fuzz {

struct HarnessLimits {
    int steps = 2;                   // frames stepped when the input compiles
    std::uint32_t maxVortons = 64;   // caps applied to the compiled scene so one input stays cheap
    std::uint32_t maxTracers = 256;
    int maxGridResolution = 12;
    int maxSubsteps = 2;
    std::size_t maxSceneItems = 16;  // emitters + shapes + bodies + winds simulated
};

// What one input did, for statistics.
enum class Outcome { RefusedAtLoad, RefusedByValidation, Simulated, SimulationSkipped };

struct RunResult {
    Outcome outcome = Outcome::RefusedAtLoad;
    std::string violation;  // empty when every invariant held; else what broke
};

// Feeds the bytes through the nodes API as a preset and as a runtime export, and checks:
//  - loading throws only PresetError, whose message names the file and the problem;
//  - validate/compile never throw; compile yields a scene exactly when validation has no errors;
//  - a valid graph saves, reloads equal, and saves again to the same bytes;
//  - a compiled scene is accepted by core, exports, reloads through loadRuntime and re-exports
//    to the same bytes;
//  - loadRuntime on the raw bytes returns a value and only ok scenes that core accepts;
//  - a few simulation steps keep every particle field finite, fractions in [0,1], counts capped.
// "" when every particle field is finite, temperatures are positive, mass fractions are in
// [0,1] and counts are within their caps; else the first thing that is not.
std::string checkState(const Simulation& sim);

RunResult runOne(const std::uint8_t* data, std::size_t size, const HarnessLimits& limits = {});

}  // namespace pyro::fuzz
