// simulate FILE --frames N: step a scene, write per-frame statistics and the final state.
#include <chrono>
#include <iostream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "pyrograph/core/parallel.h"
#include "pyrograph/core/simulation.h"

namespace pyro::cli {

namespace {

void appendVec(std::string& o, Vec3 v) {
    o += '[';
    o += formatFloat(v.x);
    o += ',';
    o += formatFloat(v.y);
    o += ',';
    o += formatFloat(v.z);
    o += ']';
}

void appendKey(std::string& o, const char* key, float v) {
    o += ",\"";
    o += key;
    o += "\":";
    o += formatFloat(v);
}

}  // namespace

// The final state as JSON, one particle per line. Floats are printed in their shortest form
// that reads back to the same float, so equal dumps mean bitwise-equal particles.
std::string dumpState(const Simulation& sim) {
    const Vortons& v = sim.vortons();
    const Tracers& t = sim.tracers();
    const auto& bodies = sim.bodies();
    std::string o;
    o.reserve(v.size() * 160 + t.size() * 110 + 64);
    o += "{\"vortons\":[";
    for (std::size_t i = 0; i < v.size(); ++i) {
        o += i ? ",\n{\"p\":" : "\n{\"p\":";
        appendVec(o, v.position[i]);
        o += ",\"w\":";
        appendVec(o, v.vorticity[i]);
        appendKey(o, "r", v.radius[i]);
        appendKey(o, "T", v.temperature[i]);
        appendKey(o, "fuel", v.fuel[i]);
        appendKey(o, "flame", v.flame[i]);
        appendKey(o, "smoke", v.smoke[i]);
        o += '}';
    }
    o += "],\n\"tracers\":[";
    for (std::size_t i = 0; i < t.size(); ++i) {
        o += i ? ",\n{\"p\":" : "\n{\"p\":";
        appendVec(o, t.position[i]);
        appendKey(o, "T", t.temperature[i]);
        appendKey(o, "fuel", t.fuel[i]);
        appendKey(o, "flame", t.flame[i]);
        appendKey(o, "smoke", t.smoke[i]);
        o += '}';
    }
    o += "],\n\"bodies\":[";
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        o += i ? ",\n{\"p\":" : "\n{\"p\":";
        appendVec(o, bodies[i].position);
        o += ",\"v\":";
        appendVec(o, bodies[i].velocity);
        appendKey(o, "T", bodies[i].temperature);
        o += '}';
    }
    o += "]}\n";
    return o;
}

int runSimulate(int argc, char** argv) {
    static const CommandSpec spec{
        "simulate",
        "FILE --frames N [--threads T] [--seed S] [--stats-json OUT] [--dump OUT]",
        "Run N frames of a preset or runtime export.",
        "--stats-json writes {\"frames\":[{\"frame\":1,\"vortons\":..,\"tracers\":..,\"ms\":..,\"fuel\":..,\n"
        "\"flame\":..,\"smoke\":..,\"max_temperature\":..},...]} (fuel, flame, smoke: sums of mass\n"
        "fraction times volume over vortons, m^3; ms: wall time of the frame).\n"
        "--dump writes the final state {\"vortons\":[{\"p\",\"w\",\"r\",\"T\",\"fuel\",\"flame\",\"smoke\"}],\n"
        "\"tracers\":[{\"p\",\"T\",\"fuel\",\"flame\",\"smoke\"}],\"bodies\":[{\"p\",\"v\",\"T\"}]}: simulation\n"
        "data only, floats printed to round-trip exactly, so two runs compare with cmp.\n"
        "OUT '-' writes to stdout. Without --stats-json a summary line is printed.",
        {{"--frames", "N", "frames to simulate (required)"},
         {"--threads", "T", "worker threads (default: all cores)"},
         {"--seed", "S", "override the scene's random seed"},
         {"--stats-json", "OUT", "write per-frame statistics"},
         {"--dump", "OUT", "write the final particle and body state"}},
        1,
        1};
    Args args(spec, argc, argv, 2);
    if (args.help()) {
        std::cout << spec.helpText();
        return kExitOk;
    }
    const auto frames = args.integer("--frames", 0, 100000000);
    if (!frames) throw UsageError("--frames N is required");
    const int threads = int(args.integer("--threads", 1, 1024).value_or(0));
    const auto seed = args.integer("--seed", 0, std::numeric_limits<long long>::max());
    const auto statsOut = args.value("--stats-json");
    const auto dumpOut = args.value("--dump");

    if (statsOut && dumpOut && sameOutput(*statsOut, *dumpOut))
        throw UsageError("--stats-json and --dump name the same file, " + *dumpOut + ": one would overwrite the other");
    for (const auto& out : {statsOut, dumpOut})
        if (out) checkOutputPath(*out);

    LoadedScene s = loadScene(args.positional()[0]);
    if (seed) s.scene.simulation.solver.seed = std::uint64_t(*seed);

    ThreadLimit limit(threads);
    Simulation sim(s.scene.simulation);

    nlohmann::ordered_json stats;
    stats["frames"] = nlohmann::ordered_json::array();
    ProgressBar bar("simulate " + s.scene.simulation.name, double(*frames));
    double totalMs = 0;
    for (long long f = 1; f <= *frames; ++f) {
        const auto t0 = std::chrono::steady_clock::now();
        sim.step();
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        totalMs += ms;
        const Diagnostics& d = sim.diagnostics();
        if (statsOut) {
            nlohmann::ordered_json fr;
            fr["frame"] = f;
            fr["vortons"] = d.vortons;
            fr["tracers"] = d.tracers;
            fr["ms"] = ms;
            fr["fuel"] = d.totalFuel;
            fr["flame"] = d.totalFlame;
            fr["smoke"] = d.totalSmoke;
            fr["max_temperature"] = d.maxTemperature;
            stats["frames"].push_back(std::move(fr));
        }
        bar.update(double(f), std::to_string(d.vortons) + " vortons, " + std::to_string(d.tracers) + " tracers");
        if (gInterrupted) {
            bar.finish();
            std::cerr << "pyrograph-cli simulate: interrupted at frame " << f << "; nothing written\n";
            return kExitInterrupted;
        }
    }
    bar.finish();
    if (statsOut) writeOutput(*statsOut, stats.dump(1) + "\n");
    if (dumpOut) writeOutput(*dumpOut, dumpState(sim));
    if (!statsOut || *statsOut != "-") {
        if (!dumpOut || *dumpOut != "-") {
            const Diagnostics& d = sim.diagnostics();
            std::cout << s.scene.simulation.name << ": " << *frames << " frames, " << d.vortons << " vortons, "
                      << d.tracers << " tracers, max " << d.maxTemperature << " K, "
                      << (*frames ? totalMs / double(*frames) : 0.0) << " ms/frame\n";
        }
    }
    return kExitOk;
}

}  // namespace pyro::cli
