// Shared pieces of pyrograph-cli: errors, option parsing, scene loading, progress bar.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/scene.h"

namespace pyro::cli {

// Bad input (file, JSON, graph) or a failed operation: exit code 1.
class Failure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};
// Bad command line: exit code 2, with a pointer to --help.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInterrupted = 130;

// Set by SIGINT / SIGTERM; long loops poll it and stop cleanly.
extern std::atomic<bool> gInterrupted;
void installSignalHandlers();

// ---- options ----------------------------------------------------------------------------

struct OptionSpec {
    std::string name;     // "--frames"
    std::string metavar;  // "N" (empty: a flag without a value)
    std::string help;
};

struct CommandSpec {
    std::string name;      // "simulate"
    std::string synopsis;  // "FILE --frames N [options]"
    std::string summary;   // one line
    std::string details;   // paragraphs after the option list (may be empty)
    std::vector<OptionSpec> options;
    int minPositional = 0, maxPositional = 0;  // -1 = unlimited
    std::string helpText() const;
};

class Args {
public:
    // Parses argv[first..argc) against spec. Throws UsageError. `--help` sets help().
    Args(const CommandSpec& spec, int argc, char** argv, int first);
    bool help() const { return help_; }
    const std::vector<std::string>& positional() const { return positional_; }
    bool has(const std::string& name) const;
    std::optional<std::string> value(const std::string& name) const;

    std::optional<long long> integer(const std::string& name, long long min, long long max) const;
    std::optional<double> number(const std::string& name, double min, double max) const;

private:
    const CommandSpec& spec_;
    bool help_ = false;
    std::vector<std::string> positional_;
    std::vector<std::pair<std::string, std::string>> values_;
};

// ---- scenes -----------------------------------------------------------------------------

struct LoadedScene {
    std::string file;
    bool runtime = false;  // a runtime export (else a preset graph)
    nodes::CompiledScene scene;
    std::vector<nodes::Issue> issues;  // warnings (errors make loadScene throw)
    std::size_t nodeCount = 0;         // presets only
};

// Reads FILE, detects preset or runtime export by its "format" field, validates and
// compiles. Throws Failure with "FILE: <JSON path or node>: <problem>" lines.
LoadedScene loadScene(const std::string& file);
// Like loadScene but reports every problem instead of throwing on the first: returns false
// and fills `errors` when the file is unusable.
bool checkScene(const std::string& file, LoadedScene& out, std::vector<std::string>& errors);

// Reads a whole scene file as the preset loader does (nodes::readTextFile: a regular file of at
// most 16 MiB). Throws Failure naming the file.
std::string readFile(const std::filesystem::path& path);
// Writes atomically (temp + rename); "-" writes to stdout. Throws Failure.
void writeOutput(const std::string& path, const std::string& contents);
// Throws Failure when writeOutput(path, ...) cannot succeed for want of a directory or of the
// right to write in it ("-", stdout, always can): checked before a long run, not after it.
void checkOutputPath(const std::string& path);
// True when the two output paths name the same file (or both stdout).
bool sameOutput(const std::string& a, const std::string& b);

// ---- terminal ---------------------------------------------------------------------------

bool stderrIsTerminal();

// A one-line progress bar on stderr, drawn only when stderr is a terminal.
class ProgressBar {
public:
    ProgressBar(std::string label, double total, bool enabled = stderrIsTerminal());
    ~ProgressBar();
    void update(double done, const std::string& note = {});
    void finish();

private:
    void draw(double done, const std::string& note);
    std::string label_;
    double total_;
    bool enabled_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_, last_;
};

// ---- numbers ----------------------------------------------------------------------------

// Shortest decimal text that reads back to exactly the same float / double.
std::string formatFloat(float v);
std::string formatDouble(double v);

// Peak resident set size of this process, bytes (0 when unknown).
std::uint64_t peakRssBytes();

// ---- commands ---------------------------------------------------------------------------

int runValidate(int argc, char** argv);
int runSimulate(int argc, char** argv);
int runBake(int argc, char** argv);
int runExport(int argc, char** argv);
int runBench(int argc, char** argv);

}  // namespace pyro::cli
