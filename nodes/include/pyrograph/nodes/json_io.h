// Safe reading of untrusted JSON text and files, shared by presets and the runtime loader.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace pyro::nodes {

inline constexpr std::size_t kMaxJsonFileBytes = 16u * 1024u * 1024u;  // 16 MiB
inline constexpr int kMaxJsonDepth = 64;  // presets nest 5 deep; anything deeper is refused

struct JsonProblem {
    std::string pointer;  // JSON pointer where the problem is, "" for the document
    std::string message;
};

// Checks syntax, nesting depth (refused before the parser descends further) and duplicate
// keys in one streaming pass, then parses. Never throws.
std::optional<JsonProblem> parseJsonSafely(const std::string& text, nlohmann::ordered_json& out);

// Reads a whole regular file of at most kMaxJsonFileBytes. Returns the problem, or nothing.
std::optional<std::string> readTextFile(const std::filesystem::path& path, std::string& out);

// Canonical pretty text: objects one key per line (2-space indent), arrays of scalars on one
// line ("[0.0, 1.0, 0.0]"), keys in insertion order, numbers as nlohmann writes them (shortest
// round-trip form). Invalid UTF-8 in strings is replaced rather than thrown on.
std::string prettyJson(const nlohmann::ordered_json& j);

// "/nodes/3/params/rate" from tokens, escaping '~' and '/' as JSON pointers require.
std::string pointerToken(const std::string& token);

}  // namespace pyro::nodes
