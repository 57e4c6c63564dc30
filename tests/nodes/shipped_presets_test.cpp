// Every shipped preset loads, compiles and runs 300 frames with finite values, and its
// statistics after 300 frames match the golden ones in tests/data/preset-statistics/.
//
// Golden statistics. The counts, the fuel, flame and smoke volumes, the heat and the hottest
// temperature after 300 frames are compared with values written by this test
// (PYROGRAPH_WRITE_PRESET_STATISTICS=1) from a RelWithDebInfo build, at the test caps of
// presets_list.h (256 vortons, 4096 tracers; other caps skip the comparison). The flow is chaotic:
// rounding differences (an x86-64-v3 build against the generic one, measured 2026-12-14) move
// the plume's centroid by up to 45%, so positions are not compared; the quantities below moved
// by at most 0 (counts), 3.4% (the little fuel left, seed-ball), 0.2% (flame, smoke, heat) and
// 0.8% (hottest temperature, candle). The tolerances are 3-10 times those, so the test catches
// a change of emission, combustion, lifetimes or heat release, not the rounding of a new
// compiler.
#include <cmath>
#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "helpers.h"
#include "presets_list.h"
#include "pyrograph/core/simulation.h"
#include "pyrograph/nodes/preset.h"

using namespace testing;

namespace {

bool finite(pyro::Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool fraction(float f) { return std::isfinite(f) && f >= -1e-6f && f <= 1.0f + 1e-6f; }

// Empty when the state is sane, else what is wrong.
std::string checkState(const pyro::Simulation& sim) {
    const pyro::Vortons& v = sim.vortons();
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (!finite(v.position[i]) || !finite(v.vorticity[i]) || !std::isfinite(v.temperature[i]))
            return "vorton " + std::to_string(i) + " is not finite";
        if (!(v.temperature[i] > 0.0f)) return "vorton " + std::to_string(i) + " has a non-positive temperature";
        if (!fraction(v.fuel[i]) || !fraction(v.flame[i]) || !fraction(v.smoke[i]))
            return "vorton " + std::to_string(i) + " has a mass fraction outside [0, 1]";
    }
    const pyro::Tracers& t = sim.tracers();
    for (std::size_t i = 0; i < t.size(); ++i)
        if (!finite(t.position[i]) || !std::isfinite(t.temperature[i]) || !std::isfinite(t.flame[i]) ||
            !std::isfinite(t.smoke[i]) || !std::isfinite(t.fuel[i]))
            return "tracer " + std::to_string(i) + " is not finite";
    for (const pyro::BodyState& b : sim.bodies())
        if (!finite(b.position) || !finite(b.velocity) || !std::isfinite(b.temperature)) return "a body is not finite";
    return {};
}

std::filesystem::path goldenPath(const std::string& name) {
    return std::filesystem::path(PYROGRAPH_SOURCE_DIR) / "tests" / "data" / "preset-statistics" / (name + ".json");
}

nlohmann::json statisticsOf(const pyro::Diagnostics& d) {
    return {{"frames", 300},           {"vortons", d.vortons},         {"tracers", d.tracers},
            {"fuel_m3", d.totalFuel},  {"flame_m3", d.totalFlame},     {"smoke_m3", d.totalSmoke},
            {"heat_J", d.totalHeat},   {"max_temperature_K", d.maxTemperature}};
}

// Empty when `got` matches `want` within the tolerances above, else what differs.
std::string compareStatistics(const nlohmann::json& want, const nlohmann::json& got) {
    struct Tol {
        const char* key;
        double relative, absolute;
    };
    const Tol tolerances[] = {{"vortons", 0.002, 1.0},     {"tracers", 0.002, 1.0},  {"fuel_m3", 0.10, 1e-4},
                              {"flame_m3", 0.01, 1e-4},    {"smoke_m3", 0.01, 1e-4}, {"heat_J", 0.02, 1.0},
                              {"max_temperature_K", 0.03, 1.0}};
    std::string out;
    for (const Tol& t : tolerances) {
        if (!want.contains(t.key)) {
            out += std::string(" golden file lacks ") + t.key + ";";
            continue;
        }
        const double w = want.at(t.key).get<double>(), g = got.at(t.key).get<double>();
        const double allowed = std::max(t.absolute, t.relative * std::fabs(w));
        if (!(std::fabs(g - w) <= allowed))
            out += " " + std::string(t.key) + " " + std::to_string(g) + " vs golden " + std::to_string(w) +
                   " (allowed +-" + std::to_string(allowed) + ");";
    }
    return out;
}

}  // namespace

class EveryShippedPresetRuns : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void loadsCompilesAndRuns300Frames_data() {
        QTest::addColumn<QString>("name");
        for (const std::string& n : shippedPresetNames()) QTest::newRow(n.c_str()) << QString::fromStdString(n);
    }

    void loadsCompilesAndRuns300Frames() {
        QFETCH(QString, name);
        Graph g = loadPresetFile(presetPath(name.toStdString()));
        CompileResult r = compile(g);
        QVERIFY2(r.scene.has_value(), issuesText(r.issues).c_str());
        for (const Issue& i : r.issues) QVERIFY2(i.severity != Severity::Error, i.toString().c_str());
        CompiledScene scene = *r.scene;
        capForTestBuild(scene);
        pyro::Simulation sim(scene.simulation);
        std::size_t maxTracers = 0;
        for (int frame = 1; frame <= 300; ++frame) {
            sim.step();
            maxTracers = std::max(maxTracers, sim.tracers().size());
            if (frame % 50 == 0 || frame == 300) {
                const std::string problem = checkState(sim);
                QVERIFY2(problem.empty(), (name.toStdString() + ", frame " + std::to_string(frame) + ": " + problem).c_str());
            }
            QVERIFY(sim.vortons().size() <= scene.simulation.solver.maxVortons);
            QVERIFY(sim.tracers().size() <= scene.simulation.solver.maxTracers);
        }
        const pyro::Diagnostics& d = sim.diagnostics();
        QVERIFY(std::isfinite(d.maxTemperature));
        QVERIFY(std::isfinite(d.totalHeat));
        QVERIFY2(maxTracers > 0, "the preset shows nothing");
        qInfo("%s: %zu vortons, %zu tracers, max T %.0f K, fuel %.4g flame %.4g smoke %.4g m^3",
              qPrintable(name), d.vortons, d.tracers, double(d.maxTemperature), d.totalFuel, d.totalFlame,
              d.totalSmoke);

        if (slowBuild() || std::getenv("PYROGRAPH_SLOW_TESTS"))
            QSKIP("other caps than the golden statistics' (256 vortons, 4096 tracers)");
        const std::filesystem::path golden = goldenPath(name.toStdString());
        const nlohmann::json got = statisticsOf(d);
        if (std::getenv("PYROGRAPH_WRITE_PRESET_STATISTICS")) {
            std::filesystem::create_directories(golden.parent_path());
            std::ofstream(golden) << got.dump(2) << "\n";
            qInfo("wrote %s", golden.string().c_str());
            return;
        }
        std::ifstream in(golden);
        QVERIFY2(in.good(), ("missing golden statistics " + golden.string()).c_str());
        const nlohmann::json want = nlohmann::json::parse(in);
        const std::string diff = compareStatistics(want, got);
        QVERIFY2(diff.empty(), (name.toStdString() + " after 300 frames:" + diff).c_str());
    }
};

QTEST_APPLESS_MAIN(EveryShippedPresetRuns)
#include "shipped_presets_test.moc"
