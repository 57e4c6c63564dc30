// The runtime export: a flattened, editor-free JSON a game loads with core + this header.
// Loading never throws past this API and never aborts: errors come back as values.
#pragma once

#include <filesystem>
#include <string>

#include "pyrograph/nodes/scene.h"

namespace pyro::nodes {

inline constexpr const char* kRuntimeFormat = "pyrograph-runtime";
inline constexpr int kRuntimeVersion = 1;

std::string exportRuntime(const CompiledScene& scene);

struct RuntimeLoadResult {
    bool ok = false;
    CompiledScene scene;
    std::string error;  // "file.json: /simulation/emitters/0/rate: expected a number"
};

RuntimeLoadResult loadRuntime(const std::string& text, const std::string& file = "<memory>") noexcept;
RuntimeLoadResult loadRuntimeFile(const std::filesystem::path& path) noexcept;

}  // namespace pyro::nodes
