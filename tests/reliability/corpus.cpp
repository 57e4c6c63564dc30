#include "corpus.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <unistd.h>

namespace pyro::reliability {

fs::path sourceDir() { return fs::path(PYROGRAPH_SOURCE_DIR); }
fs::path binaryDir() { return fs::path(PYROGRAPH_BINARY_DIR); }
fs::path badDir() { return sourceDir() / "tests" / "data" / "bad"; }

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

// Writes `path` only when it is missing or its size differs, so repeated runs stay cheap.
// ctest runs several corpus tests at once over the same build directory, so each process
// writes its own temporary (named by pid) and renames it over the target: rename(2) is
// atomic, the last writer wins and every writer's content is the same.
void writeGenerated(const fs::path& path, const std::string& text) {
    std::error_code ec;
    if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == text.size()) return;
    const fs::path tmp = path.string() + ".part-" + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(text.data(), std::streamsize(text.size()));
        if (!out) throw std::runtime_error("cannot write " + tmp.string());
    }
    fs::rename(tmp, path);
}

std::string substitute(const std::string& unit, std::size_t n) {
    std::string out;
    out.reserve(unit.size() + 8);
    for (std::size_t i = 0; i < unit.size();) {
        if (unit.compare(i, 3, "{n}") == 0) {
            out += std::to_string(n);
            i += 3;
        } else if (unit.compare(i, 5, "{n+1}") == 0) {
            out += std::to_string(n + 1);
            i += 5;
        } else {
            out += unit[i++];
        }
    }
    return out;
}

// Kinds (the parts come from the manifest, so the format knowledge lives in one place):
//   template:  concatenation of parts: {"text": t}, {"nested": depth} ("[" * depth + "]" * depth),
//              {"unit": u, "count": c, "separator": s} (u with {n} and {n+1} replaced by 0..c-1)
//   directory: a directory named `file`
//   missing:   a path that does not exist
void generate(const nlohmann::json& spec, BadCase& c, const fs::path& outDir) {
    c.path = outDir / c.name;
    if (c.generate == "missing") {
        std::error_code ec;
        fs::remove_all(c.path, ec);
        return;
    }
    if (c.generate == "directory") {
        fs::create_directories(c.path / "inside");
        return;
    }
    if (c.generate != "template") throw std::runtime_error("manifest: unknown generator kind '" + c.generate + "'");
    std::string text;
    for (const auto& part : spec.at("parts")) {
        if (part.contains("text")) {
            text += part.at("text").get<std::string>();
        } else if (part.contains("nested")) {
            const std::size_t depth = part.at("nested").get<std::size_t>();
            text.append(depth, '[');
            text.append(depth, ']');
        } else {
            const std::string unit = part.at("unit").get<std::string>();
            const std::string sep = part.value("separator", std::string(","));
            const std::size_t count = part.at("count").get<std::size_t>();
            for (std::size_t n = 0; n < count; ++n) {
                if (n) text += sep;
                text += substitute(unit, n);
            }
        }
    }
    writeGenerated(c.path, text);
}

}  // namespace

std::vector<BadCase> badCases() {
    static const std::vector<BadCase> cached = [] {
    const fs::path manifestPath = badDir() / "manifest.json";
    const nlohmann::json manifest = nlohmann::json::parse(readFile(manifestPath));
    const fs::path outDir = binaryDir() / "reliability-corpus";
    fs::create_directories(outDir);
    std::vector<BadCase> cases;
    for (const auto& item : manifest.at("cases")) {
        BadCase c;
        c.name = item.at("file").get<std::string>();
        c.covers = item.value("covers", std::string());
        c.openFinding = item.value("open_finding", std::string());
        c.openFindingCli = item.value("open_finding_cli", std::string());
        for (const auto& part : item.at("expect")) {
            Alternatives alts;
            if (part.is_array())
                for (const auto& a : part) alts.push_back(a.get<std::string>());
            else
                alts.push_back(part.get<std::string>());
            c.expect.push_back(std::move(alts));
        }
        if (item.contains("generate")) {
            const auto& spec = item.at("generate");
            c.generate = spec.at("kind").get<std::string>();
            generate(spec, c, outDir);
        } else {
            c.path = badDir() / c.name;
        }
        cases.push_back(std::move(c));
    }
    return cases;
    }();
    return cached;
}

std::vector<fs::path> filesUnder(const fs::path& dir) {
    std::vector<fs::path> out;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<fs::path> presetFiles() {
    std::vector<fs::path> out;
    for (const auto& p : filesUnder(sourceDir() / "presets"))
        if (p.extension() == ".json") out.push_back(p);
    return out;
}

std::string missingPart(const std::string& message, const std::vector<Alternatives>& expect) {
    const std::string msg = lower(message);
    for (const auto& alts : expect) {
        bool found = false;
        for (const auto& a : alts)
            if (msg.find(lower(a)) != std::string::npos) found = true;
        if (!found) {
            std::string list;
            for (const auto& a : alts) list += (list.empty() ? "'" : " or '") + a + "'";
            return "the message lacks " + list;
        }
    }
    return {};
}

}  // namespace pyro::reliability
