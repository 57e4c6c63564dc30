// Every shipped preset loads, compiles and runs 300 frames with finite values.
#include <cmath>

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
    }
};

QTEST_APPLESS_MAIN(EveryShippedPresetRuns)
#include "shipped_presets_test.moc"
