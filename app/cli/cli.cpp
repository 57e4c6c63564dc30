#include "cli.h"

#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <system_error>

#include <sys/resource.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "pyrograph/core/errors.h"
#include "pyrograph/nodes/json_io.h"
#include "pyrograph/nodes/preset.h"
#include "pyrograph/nodes/runtime.h"

namespace pyro::cli {

namespace fs = std::filesystem;

std::atomic<bool> gInterrupted{false};

namespace {
extern "C" void onSignal(int) { gInterrupted.store(true); }
}  // namespace

void installSignalHandlers() {
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

// ---- options ----------------------------------------------------------------------------

std::string CommandSpec::helpText() const {
    std::ostringstream o;
    o << "usage: pyrograph-cli " << name << ' ' << synopsis << "\n\n" << summary << "\n";
    if (!options.empty()) {
        o << "\noptions:\n";
        std::size_t width = 0;
        auto left = [](const OptionSpec& s) { return s.metavar.empty() ? s.name : s.name + ' ' + s.metavar; };
        for (const auto& s : options) width = std::max(width, left(s).size());
        for (const auto& s : options) {
            const std::string l = left(s);
            o << "  " << l << std::string(width - l.size() + 2, ' ') << s.help << "\n";
        }
        o << "  --help" << std::string(width > 6 ? width - 6 + 2 : 2, ' ') << "show this help\n";
    }
    if (!details.empty()) o << "\n" << details << (details.back() == '\n' ? "" : "\n");
    return o.str();
}

Args::Args(const CommandSpec& spec, int argc, char** argv, int first) : spec_(spec) {
    auto find = [&](const std::string& n) -> const OptionSpec* {
        for (const auto& s : spec.options)
            if (s.name == n) return &s;
        return nullptr;
    };
    bool onlyPositional = false;
    for (int i = first; i < argc; ++i) {
        std::string a = argv[i];
        if (onlyPositional || a.size() < 2 || a[0] != '-' || (a[1] != '-' && a != "-h")) {
            positional_.push_back(a);
            continue;
        }
        if (a == "--") {
            onlyPositional = true;
            continue;
        }
        if (a == "--help" || a == "-h") {
            help_ = true;
            continue;
        }
        std::string name = a, val;
        bool inlineValue = false;
        if (auto eq = a.find('='); eq != std::string::npos) {
            name = a.substr(0, eq);
            val = a.substr(eq + 1);
            inlineValue = true;
        }
        const OptionSpec* s = find(name);
        if (!s) throw UsageError("unknown option '" + name + "' for '" + spec.name + "'");
        if (s->metavar.empty()) {
            if (inlineValue) throw UsageError("option '" + name + "' takes no value");
        } else if (!inlineValue) {
            if (i + 1 >= argc) throw UsageError("option '" + name + "' needs a value " + s->metavar);
            val = argv[++i];
        }
        values_.emplace_back(name, val);
    }
    if (help_) return;
    const int n = int(positional_.size());
    if (n < spec.minPositional)
        throw UsageError("'" + spec.name + "' needs " + (spec.minPositional == 1 ? "a FILE" : "more arguments"));
    if (spec.maxPositional >= 0 && n > spec.maxPositional)
        throw UsageError("unexpected argument '" + positional_[std::size_t(spec.maxPositional)] + "'");
}

bool Args::has(const std::string& name) const {
    for (const auto& [n, v] : values_)
        if (n == name) return true;
    return false;
}

std::optional<std::string> Args::value(const std::string& name) const {
    std::optional<std::string> r;
    for (const auto& [n, v] : values_)
        if (n == name) r = v;  // the last occurrence wins
    return r;
}

std::optional<long long> Args::integer(const std::string& name, long long min, long long max) const {
    auto v = value(name);
    if (!v) return std::nullopt;
    long long x = 0;
    const char* b = v->data();
    const char* e = b + v->size();
    auto [p, ec] = std::from_chars(b, e, x);
    if (ec != std::errc() || p != e || v->empty())
        throw UsageError(name + ": expected an integer, got '" + *v + "'");
    if (x < min || x > max)
        throw UsageError(name + ": " + *v + " is outside " + std::to_string(min) + ".." + std::to_string(max));
    return x;
}

std::optional<double> Args::number(const std::string& name, double min, double max) const {
    auto v = value(name);
    if (!v) return std::nullopt;
    double x = 0;
    const char* b = v->data();
    const char* e = b + v->size();
    auto [p, ec] = std::from_chars(b, e, x);
    if (ec != std::errc() || p != e || v->empty() || !std::isfinite(x))
        throw UsageError(name + ": expected a number, got '" + *v + "'");
    if (x < min || x > max) {
        std::ostringstream o;
        o << name << ": " << *v << " is outside " << min << ".." << max;
        throw UsageError(o.str());
    }
    return x;
}

// ---- files ------------------------------------------------------------------------------

std::string readFile(const fs::path& path) {
    std::string text;
    // Regular files only, of at most nodes::kMaxJsonFileBytes: a device (/dev/zero) or a FIFO
    // is refused before it is opened, where reading it would block or never end.
    if (auto problem = nodes::readTextFile(path, text)) throw Failure(path.string() + ": " + *problem);
    return text;
}

void writeOutput(const std::string& path, const std::string& contents) {
    if (path == "-") {
        std::cout << contents;
        std::cout.flush();
        if (!std::cout) throw Failure("<stdout>: write error");
        return;
    }
    try {
        nodes::writeFileAtomically(path, contents);
    } catch (const std::exception& e) {
        throw Failure(e.what());
    }
}

void checkOutputPath(const std::string& path) {
    if (path == "-") return;
    std::error_code ec;
    const fs::path p(path);
    if (fs::is_directory(fs::status(p, ec))) throw Failure(path + ": is a directory, expected a file name");
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (!fs::is_directory(fs::status(dir, ec))) throw Failure(path + ": cannot save: no directory " + dir.string());
    if (::access(dir.c_str(), W_OK) != 0) throw Failure(path + ": cannot save: " + dir.string() + " is not writable");
}

bool sameOutput(const std::string& a, const std::string& b) {
    if (a == "-" || b == "-") return a == b;
    std::error_code ea, eb;
    const fs::path pa = fs::weakly_canonical(a, ea), pb = fs::weakly_canonical(b, eb);
    return ea || eb ? a == b : pa == pb;
}

// ---- scenes -----------------------------------------------------------------------------

namespace {

std::string issueLine(const std::string& file, const nodes::Issue& i) {
    return file + ": " + (i.severity == nodes::Severity::Error ? "error: " : "warning: ") + i.toString();
}

std::string presetErrorLine(const std::string& file, const nodes::PresetError& e) {
    std::string where = e.jsonPath().empty() ? std::string() : e.jsonPath() + ": ";
    return (e.file().empty() ? file : e.file()) + ": error: " + where + e.problem();
}

// "FILE: error: <problem>" from a message that may already start with "FILE: " (the loaders').
std::string errorLine(const std::string& file, const std::string& message) {
    const std::string prefix = file + ": ";
    const std::string rest = message.compare(0, prefix.size(), prefix) == 0 ? message.substr(prefix.size()) : message;
    return prefix + "error: " + rest;
}

}  // namespace

bool checkScene(const std::string& file, LoadedScene& out, std::vector<std::string>& errors) {
    out = LoadedScene{};
    out.file = file;
    std::string text;
    try {
        text = readFile(file);
    } catch (const Failure& f) {
        errors.push_back(errorLine(file, f.what()));
        return false;
    }
    // The "format" field tells a runtime export from a preset. A document that does not
    // parse is handed to the preset reader, whose error names the line and the problem.
    // Parsed safely: a document nested deeper than nodes::kMaxJsonDepth is refused before the
    // parser descends into it (a plain parse of 50,000 nested arrays overflowed the stack).
    nlohmann::ordered_json doc;
    const bool parsed = !nodes::parseJsonSafely(text, doc);
    if (parsed && doc.is_object() && doc.contains("format") && doc["format"].is_string() &&
        doc["format"].get<std::string>() == nodes::kRuntimeFormat) {
        out.runtime = true;
        nodes::RuntimeLoadResult r = nodes::loadRuntime(text, file);
        if (!r.ok) {
            errors.push_back(errorLine(file, r.error.empty() ? "cannot load the runtime export" : r.error));
            return false;
        }
        out.scene = std::move(r.scene);
    } else {
        nodes::Graph graph;
        try {
            graph = nodes::graphFromString(text, file);
        } catch (const nodes::PresetError& e) {
            errors.push_back(presetErrorLine(file, e));
            return false;
        } catch (const std::exception& e) {
            errors.push_back(errorLine(file, e.what()));
            return false;
        }
        out.nodeCount = graph.nodes().size();
        nodes::CompileResult r = nodes::compile(graph);
        for (const auto& i : r.issues) {
            if (i.severity == nodes::Severity::Error) errors.push_back(issueLine(file, i));
            else out.issues.push_back(i);
        }
        if (!r.scene) {
            if (errors.empty()) errors.push_back(errorLine(file, "the graph does not compile"));
            return false;
        }
        if (!errors.empty()) return false;
        out.scene = std::move(*r.scene);
        if (out.scene.simulation.name.empty()) out.scene.simulation.name = graph.name;
    }
    if (out.scene.simulation.name.empty()) out.scene.simulation.name = fs::path(file).stem().string();
    try {
        pyro::validateDescription(out.scene.simulation);
    } catch (const pyro::InvalidDescriptionError& e) {
        errors.push_back(errorLine(file, std::string("simulation: ") + e.what()));
        return false;
    }
    return true;
}

LoadedScene loadScene(const std::string& file) {
    LoadedScene s;
    std::vector<std::string> errors;
    if (!checkScene(file, s, errors)) {
        std::string msg;
        for (std::size_t i = 0; i < errors.size(); ++i) msg += (i ? "\n" : "") + errors[i];
        throw Failure(msg);
    }
    for (const auto& i : s.issues) std::cerr << issueLine(file, i) << "\n";
    return s;
}

// ---- terminal ---------------------------------------------------------------------------

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, double total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
    if (drawn_) std::fputc('\n', stderr);
}

void ProgressBar::update(double done, const std::string& note) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_ < std::chrono::milliseconds(100) && done < total_) return;
    last_ = now;
    draw(done, note);
}

void ProgressBar::finish() {
    if (!enabled_) return;
    if (drawn_) {
        std::fputc('\n', stderr);
        drawn_ = false;
    }
}

void ProgressBar::draw(double done, const std::string& note) {
    const int width = 30;
    const double f = total_ > 0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
    const int filled = int(f * width + 0.5);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::string bar(std::size_t(filled), '#');
    bar += std::string(std::size_t(width - filled), '.');
    std::fprintf(stderr, "\r\033[K%s [%s] %3d%%  %.1fs  %s", label_.c_str(), bar.c_str(), int(f * 100.0 + 0.5), secs,
                 note.c_str());
    std::fflush(stderr);
    drawn_ = true;
}

// ---- numbers ----------------------------------------------------------------------------

std::string formatFloat(float v) {
    if (!std::isfinite(v)) return "null";
    char buf[64];
    auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, p);
}

std::string formatDouble(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[64];
    auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, p);
}

std::uint64_t peakRssBytes() {
    struct rusage ru {};
    if (getrusage(RUSAGE_SELF, &ru) != 0) return 0;
    return std::uint64_t(ru.ru_maxrss) * 1024u;  // Linux reports KiB
}

}  // namespace pyro::cli
