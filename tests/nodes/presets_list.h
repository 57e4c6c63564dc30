// The shipped presets, and test-size caps for slow (Debug or sanitizer) builds.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "pyrograph/nodes/scene.h"

namespace testing {

inline std::vector<std::string> shippedPresetNames() {
    return {"seed-ball", "candle", "campfire", "torch", "fireball", "smoke-plume", "blue-magic", "fire-whirl"};
}

inline std::filesystem::path presetPath(const std::string& name) {
    return std::filesystem::path(PYROGRAPH_SOURCE_DIR) / "presets" / (name + ".json");
}

inline bool slowBuild() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
    return true;
#endif
#endif
#ifndef NDEBUG
    return true;
#else
    return false;
#endif
}

// Smaller particle caps for ctest (the shipped caps run under PYROGRAPH_SLOW_TESTS=1):
// 256 vortons / 4096 tracers, and 128 / 1024 in Debug and sanitizer builds. The presets'
// own caps are exercised by the CLI tests and the soak.
inline void capForTestBuild(pyro::nodes::CompiledScene& scene) {
    if (std::getenv("PYROGRAPH_SLOW_TESTS")) return;
    auto& s = scene.simulation.solver;
    s.maxVortons = std::min<std::uint32_t>(s.maxVortons, slowBuild() ? 128 : 256);
    s.maxTracers = std::min<std::uint32_t>(s.maxTracers, slowBuild() ? 1024 : 4096);
}

}  // namespace testing
