// pyrograph-soak: steps every shipped preset (or the files given) for many frames and checks,
// after every frame, that every particle field is finite, mass fractions stay in [0,1] and the
// counts stay within their caps. Run by scripts/soak.sh, outside ctest.
//
//   pyrograph-soak [--frames N] [--threads T] [--check-every K] [--json OUT] [FILE...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../fuzz/harness.h"
#include "corpus.h"
#include "pyrograph/core/parallel.h"
#include "pyrograph/core/simulation.h"
#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/preset.h"

namespace fs = std::filesystem;

namespace {

struct SoakResult {
    std::string preset;
    bool ok = false;
    std::string failure;
    long frames = 0;
    std::size_t maxVortons = 0, maxTracers = 0, capVortons = 0, capTracers = 0;
    float maxTemperature = 0;
    int maxSubsteps = 0;
    double seconds = 0;
    std::set<std::string> warnings;
};

SoakResult soak(const fs::path& file, long frames, long checkEvery) {
    SoakResult r;
    r.preset = file.filename().string();
    const auto t0 = std::chrono::steady_clock::now();
    try {
        const pyro::nodes::CompileResult c = pyro::nodes::compile(pyro::nodes::loadPresetFile(file));
        if (!c.scene) {
            r.failure = "does not compile";
            for (const auto& i : c.issues) r.failure += "; " + i.toString();
            return r;
        }
        pyro::Simulation sim(c.scene->simulation);
        r.capVortons = c.scene->simulation.solver.maxVortons;
        r.capTracers = c.scene->simulation.solver.maxTracers;
        for (long f = 1; f <= frames; ++f) {
            sim.step();
            const pyro::Diagnostics& d = sim.diagnostics();
            r.frames = f;
            r.maxVortons = std::max(r.maxVortons, d.vortons);
            r.maxTracers = std::max(r.maxTracers, d.tracers);
            r.maxTemperature = std::max(r.maxTemperature, d.maxTemperature);
            r.maxSubsteps = std::max(r.maxSubsteps, d.substeps);
            for (const auto& w : d.warnings) r.warnings.insert(w);
            if (f % checkEvery == 0 || f == frames) {
                const std::string bad = pyro::fuzz::checkState(sim);
                if (!bad.empty()) {
                    r.failure = "frame " + std::to_string(f) + ": " + bad;
                    return r;
                }
            }
            if (f % 500 == 0)
                std::fprintf(stderr, "  %s: frame %ld, %zu vortons, %zu tracers\n", r.preset.c_str(), f,
                             d.vortons, d.tracers);
        }
        r.ok = true;
    } catch (const std::exception& e) {
        r.failure = std::string("threw: ") + e.what();
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    long frames = 10000, checkEvery = 1;
    int threads = 0;
    std::string jsonOut;
    std::vector<fs::path> files;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "pyrograph-soak: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--frames") frames = std::strtol(next().c_str(), nullptr, 10);
        else if (a == "--threads") threads = int(std::strtol(next().c_str(), nullptr, 10));
        else if (a == "--check-every") checkEvery = std::strtol(next().c_str(), nullptr, 10);
        else if (a == "--json") jsonOut = next();
        else if (a == "--help" || a == "-h") {
            std::printf("usage: pyrograph-soak [--frames N] [--threads T] [--check-every K] [--json OUT] [FILE...]\n"
                        "Steps each preset (default: every presets/*.json) N frames (default 10000), checking\n"
                        "finiteness, mass fractions in [0,1] and count caps every K frames (default 1).\n");
            return 0;
        } else files.emplace_back(a);
    }
    if (frames < 1 || checkEvery < 1) {
        std::fprintf(stderr, "pyrograph-soak: --frames and --check-every must be positive\n");
        return 2;
    }
    if (files.empty()) files = pyro::reliability::presetFiles();
    if (files.empty()) {
        std::fprintf(stderr, "pyrograph-soak: no presets found\n");
        return 2;
    }
    pyro::ThreadLimit limit(threads);

    nlohmann::ordered_json report = nlohmann::ordered_json::array();
    bool allOk = true;
    std::printf("| preset | frames | result | max vortons (cap) | max tracers (cap) | max T (K) | max substeps | wall s | warnings |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& f : files) {
        const SoakResult r = soak(f, frames, checkEvery);
        allOk = allOk && r.ok;
        std::string warnings;
        for (const auto& w : r.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
        std::printf("| %s | %ld | %s | %zu (%zu) | %zu (%zu) | %.0f | %d | %.1f | %s |\n", r.preset.c_str(), r.frames,
                    r.ok ? "pass" : ("FAIL: " + r.failure).c_str(), r.maxVortons, r.capVortons, r.maxTracers,
                    r.capTracers, double(r.maxTemperature), r.maxSubsteps, r.seconds,
                    warnings.empty() ? "-" : warnings.c_str());
        std::fflush(stdout);
        report.push_back({{"preset", r.preset}, {"frames", r.frames}, {"ok", r.ok}, {"failure", r.failure},
                          {"max_vortons", r.maxVortons}, {"cap_vortons", r.capVortons},
                          {"max_tracers", r.maxTracers}, {"cap_tracers", r.capTracers},
                          {"max_temperature", r.maxTemperature}, {"max_substeps", r.maxSubsteps},
                          {"seconds", r.seconds}, {"warnings", std::vector<std::string>(r.warnings.begin(), r.warnings.end())}});
    }
    if (!jsonOut.empty()) std::ofstream(jsonOut) << report.dump(2) << "\n";
    return allOk ? 0 : 1;
}
