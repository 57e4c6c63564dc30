// bake FILE --frames A-B --out DIR: one OpenVDB file per frame.
#include <charconv>
#include <iostream>
#include <string>

#include "cli.h"
#include "pyrograph/bake/vdb_bake.h"
#include "pyrograph/core/parallel.h"

namespace pyro::cli {

namespace {

// "A-B" or "N" (a single frame).
std::pair<int, int> parseFrameRange(const std::string& text) {
    auto parseInt = [&](std::string_view s) {
        int v = 0;
        auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || ec != std::errc() || p != s.data() + s.size())
            throw UsageError("--frames: expected A-B or N with whole frame numbers, got '" + text + "'");
        return v;
    };
    const auto dash = text.find('-', 1);
    int a, b;
    if (dash == std::string::npos) {
        a = b = parseInt(text);
    } else {
        a = parseInt(std::string_view(text).substr(0, dash));
        b = parseInt(std::string_view(text).substr(dash + 1));
    }
    if (a < 0) throw UsageError("--frames: frames start at 0, got " + std::to_string(a));
    if (b < a) throw UsageError("--frames: the range " + text + " ends before it starts");
    if (b > 1000000) throw UsageError("--frames: last frame " + std::to_string(b) + " is beyond 1000000");
    return {a, b};
}

}  // namespace

int runBake(int argc, char** argv) {
    static const CommandSpec spec{
        "bake",
        "FILE --frames A-B --out DIR [--voxel-size V] [--half] [--threads T]",
        "Simulate a preset and write frames A..B as DIR/<preset name>.<frame, 4 digits>.vdb with\n"
        "FloatGrids density (smoke), flame, fuel, temperature (K above ambient) and Vec3SGrid vel\n"
        "(m/s): the grid names Houdini and Blender read.",
        "Defaults for --frames, --voxel-size, --half and compression come from the preset's Output\n"
        "node. Frame 0 is the initial state; the simulation always starts there, so frames before\n"
        "A are simulated but not written. Every file is written under a temporary name and renamed,\n"
        "so an interrupted bake (Ctrl-C) leaves only whole frames (exit status 130). The bake stops\n"
        "with an error, before the disk fills, once the frames left would not fit in the free space\n"
        "at the size of the last frame written (unless --ignore-disk-space).",
        {{"--frames", "A-B", "frame range, inclusive (or a single frame N)"},
         {"--out", "DIR", "output directory, created if missing (required)"},
         {"--voxel-size", "V", "voxel edge in metres"},
         {"--half", "", "store grids as 16-bit half floats"},
         {"--full", "", "store grids as 32-bit floats (overrides the preset's half setting)"},
         {"--no-compress", "", "write uncompressed files"},
         {"--absolute-temperature", "", "temperature grid in absolute K (background = ambient)"},
         {"--ignore-disk-space", "", "write on even when the frames left would not fit in the free space"},
         {"--threads", "T", "worker threads (default: all cores)"}},
        1,
        1};
    Args args(spec, argc, argv, 2);
    if (args.help()) {
        std::cout << spec.helpText();
        return kExitOk;
    }
    const auto out = args.value("--out");
    if (!out || out->empty()) throw UsageError("--out DIR is required");
    const int threads = int(args.integer("--threads", 1, 1024).value_or(0));
    const auto voxel = args.number("--voxel-size", 1e-5, 1e5);
    const auto framesArg = args.value("--frames");
    std::pair<int, int> range{0, 0};
    if (framesArg) range = parseFrameRange(*framesArg);  // check the command line before loading

    LoadedScene s = loadScene(args.positional()[0]);
    if (!framesArg) {
        range = {s.scene.output.bakeStart, s.scene.output.bakeEnd};
        if (range.first < 0 || range.second < range.first)
            throw Failure(s.file + ": output bake range " + std::to_string(range.first) + "-" +
                          std::to_string(range.second) + " is empty; pass --frames A-B");
    }
    bake::BakeSettings settings = bake::settingsFrom(s.scene.output);
    if (voxel) settings.voxelSize = float(*voxel);
    if (args.has("--half")) settings.halfPrecision = true;
    if (args.has("--full")) settings.halfPrecision = false;
    if (args.has("--no-compress")) settings.compress = false;
    if (args.has("--absolute-temperature")) settings.absoluteTemperature = true;
    if (args.has("--ignore-disk-space")) settings.stopBeforeDiskFills = false;

    ThreadLimit limit(threads);
    ProgressBar bar("bake " + s.scene.simulation.name, 1.0);
    bake::BakeResult result;
    try {
        result = bake::bakeScene(s.scene, range.first, range.second, *out, settings,
                                 [&](const bake::BakeProgress& p) {
                                     std::string line = "frame " + std::to_string(p.frame) + ", " +
                                                        std::to_string(p.framesWritten) + "/" +
                                                        std::to_string(p.framesTotal) + " written";
                                     if (p.framesWritten > 0)
                                         line += ", " + bake::byteSize(p.bytesWritten) + " of about " +
                                                 bake::byteSize(p.projectedBytes);
                                     bar.update(p.fraction, line);
                                     return !gInterrupted.load();
                                 });
    } catch (const bake::BakeError& e) {
        bar.finish();
        throw Failure(e.what());
    }
    bar.finish();
    if (result.staleTemporariesRemoved > 0)
        std::cerr << "pyrograph-cli bake: removed " << result.staleTemporariesRemoved << " temporary file"
                  << (result.staleTemporariesRemoved == 1 ? "" : "s") << " that an interrupted bake left in " << *out
                  << "\n";
    auto listing = [&]() {
        if (result.files.empty()) return std::string("no frames");
        std::string r = std::to_string(result.files.size()) + " frame" + (result.files.size() == 1 ? "" : "s") +
                        " (" + result.files.front().filename().string();
        if (result.files.size() > 1) r += " .. " + result.files.back().filename().string();
        return r + ")";
    };
    if (result.cancelled) {
        std::cerr << "pyrograph-cli bake: interrupted; " << listing() << " written whole to " << *out << "\n";
        return kExitInterrupted;
    }
    std::cout << "baked " << listing() << ", " << bake::byteSize(result.bytesWritten) << ", to " << *out << "\n";
    return kExitOk;
}

}  // namespace pyro::cli
