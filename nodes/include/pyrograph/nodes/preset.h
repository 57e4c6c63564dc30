// JSON presets: a versioned, stable-id format with migration. See docs/preset-format.md.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "pyrograph/nodes/graph.h"

namespace pyro::nodes {

inline constexpr const char* kPresetFormat = "pyrograph-preset";
inline constexpr int kPresetVersion = 5;
// Size limits of a preset, far above any hand-built graph: larger documents are refused at
// load with a PresetError at "/nodes" or "/connections" (validation is not linear in them).
inline constexpr std::size_t kMaxPresetNodes = 10000;
inline constexpr std::size_t kMaxPresetConnections = 50000;

// A preset could not be read. Names the file, the JSON pointer and the problem.
class PresetError : public std::runtime_error {
public:
    PresetError(std::string file, std::string jsonPath, std::string problem);
    const std::string& file() const { return file_; }
    const std::string& jsonPath() const { return path_; }  // JSON pointer, e.g. "/nodes/3/params/rate"
    const std::string& problem() const { return problem_; }

private:
    std::string file_, path_, problem_;
};

// One parameter's value as a preset (or the editor's clipboard) holds it, checked as the
// preset reader checks it: its JSON type, an enum's declared options, a float triple's range.
// Throws PresetError naming `file` and the JSON pointer `path`.
ParamValue paramFromJson(const ParamDecl& decl, const nlohmann::ordered_json& j, const std::string& file,
                         const std::string& path);

// Parse a preset document (any supported version; older ones are migrated).
// `file` is only used in error messages. Throws PresetError.
Graph graphFromJson(const nlohmann::ordered_json& doc, const std::string& file = "<memory>");
Graph graphFromString(const std::string& text, const std::string& file = "<memory>");
nlohmann::ordered_json graphToJson(const Graph& graph);
std::string graphToString(const Graph& graph);  // canonical text; save->load->save identical

// Migrates a document of an older version to kPresetVersion in place. Throws PresetError.
void migratePreset(nlohmann::ordered_json& doc, const std::string& file = "<memory>");

// Files. loadPresetFile throws PresetError (missing file, directory, too large, bad JSON...).
Graph loadPresetFile(const std::filesystem::path& path);
// Atomic: writes a temporary file next to `path`, flushes it, then renames over `path`.
// Throws std::runtime_error naming the file on failure; the old file stays intact.
void savePresetFile(const Graph& graph, const std::filesystem::path& path);
// After a successful save it also removes the temporaries a killed save left beside `path`.
// A symbolic link is kept (the file it points at is replaced), and a device or a pipe
// (/dev/null) is written in place, not replaced by a regular file.
void writeFileAtomically(const std::filesystem::path& path, const std::string& contents);
// A new temporary file name beside `path`, ".NAME.tmp-PID-N" (N counts this process's
// temporaries; a NAME over 230 bytes keeps its first 230, so that the temporary fits the file
// system's 255 whenever the name does), for a writer that renames it over `path` when it is whole. Every atomic writer
// (the saves here, the bake's frames) names its temporaries so, and removeStaleTemporaries
// recognises them.
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);
// Removes ".NAME.tmp-PID-N" files beside `path` whose process no longer exists (a save killed
// before its rename); returns how many. Temporaries of running processes are left alone.
std::size_t removeStaleTemporaries(const std::filesystem::path& path);

}  // namespace pyro::nodes
