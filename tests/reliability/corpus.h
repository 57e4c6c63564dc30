// Shared by the reliability tests: the bad-preset corpus (tests/data/bad/manifest.json),
// the files generated at test time (60 MB, 100,000-deep nesting, a directory, a missing
// file), the shipped presets, and message matching.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pyro::reliability {

namespace fs = std::filesystem;

fs::path sourceDir();  // the repository root
fs::path binaryDir();  // the build directory
fs::path badDir();     // tests/data/bad

// One expected message part: any of these substrings, compared case-insensitively.
using Alternatives = std::vector<std::string>;

struct BadCase {
    std::string name;        // file name inside tests/data/bad, or of the generated file
    std::string covers;      // what it exercises, e.g. "truncated JSON"
    std::string generate;    // "" for committed files; else the generator kind
    std::vector<Alternatives> expect;  // every part must appear in the message
    fs::path path;           // where it is (generated files live in the build directory)
    std::string openFindingCli;  // the same, for the CLI test only
    std::string openFinding; // non-empty: a known, reported defect makes this case fail; the tests skip it, saying so
};

// Reads the manifest and creates the generated cases (once per build directory).
// Throws std::runtime_error when the manifest is unreadable.
std::vector<BadCase> badCases();

// Every *.json in presets/, sorted.
std::vector<fs::path> presetFiles();
// Every regular file under dir (recursively), sorted.
std::vector<fs::path> filesUnder(const fs::path& dir);

// "" when every part of `expect` is in `message`; else a description of the first part missing.
std::string missingPart(const std::string& message, const std::vector<Alternatives>& expect);

std::string readFile(const fs::path& path);

}  // namespace pyro::reliability
