// No NaN or Inf at extreme but valid settings. Every Float/Int/Vec3 parameter of every node
// of a full graph is set, one at a time, to its declared minimum and maximum (the "allowed"
// range the editor and validation use); whatever compiles is stepped and must stay finite,
// with mass fractions in [0,1] and counts within their caps. Named extreme cases (maximum
// counts, tiny and huge time steps, zero viscosity, very hot fuel, a body inside an emitter)
// also check that the diagnostics say what was limited.
#include <QtTest>

#include <algorithm>
#include <cctype>

#include "../fuzz/harness.h"
#include "budget.h"
#include "pyrograph/core/parallel.h"
#include "pyrograph/core/simulation.h"
#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/graph.h"

using namespace pyro::reliability;
namespace nodes = pyro::nodes;

namespace {

// A graph using every node type but Merge: a fuel emitter, an initial shape, all physics,
// a free sphere, and the solver feeding the output with two render layers. Small caps keep
// a frame cheap; the sweep raises them when it tests them.
nodes::Graph baseGraph() {
    nodes::Graph g;
    g.name = "extreme";
    const auto add = [&](const std::string& type, const std::string& id) { g.addNode(type, id); };
    add("emitter", "emitter");
    add("initial_shape", "shape");
    add("combustion", "combustion");
    add("flame_to_smoke", "flame_to_smoke");
    add("buoyancy", "buoyancy");
    add("heat", "heat");
    add("wind", "wind");
    add("vortex", "vortex");
    add("turbulence", "turbulence");
    add("lifetime", "lifetime");
    add("sphere_body", "ball");
    add("solver", "solver");
    add("output", "output");
    add("render_layer", "flame_layer");
    add("render_layer", "smoke_layer");
    g.setParam("emitter", "fuel", 0.6);
    g.setParam("emitter", "temperature", 900.0);
    g.setParam("emitter", "vorton_rate", 600.0);
    g.setParam("emitter", "tracer_rate", 6000.0);
    g.setParam("shape", "vortons", 64LL);
    g.setParam("shape", "tracers", 256LL);
    g.setParam("ball", "center", pyro::Vec3{0.0f, 0.6f, 0.0f});
    g.setParam("ball", "motion", std::string("free"));
    g.setParam("heat", "radiative_cooling", 1e-9);
    g.setParam("solver", "max_vortons", 256LL);
    g.setParam("solver", "max_tracers", 4096LL);
    g.setParam("solver", "grid_resolution", 16LL);
    for (const char* from : {"emitter", "shape"}) g.connect({from, "source", "solver", "sources"});
    for (const char* from : {"combustion", "flame_to_smoke", "buoyancy", "heat", "wind", "vortex", "turbulence", "lifetime"})
        g.connect({from, "physics", "solver", "physics"});
    g.connect({"ball", "body", "solver", "bodies"});
    g.connect({"solver", "simulation", "output", "simulation"});
    for (const char* from : {"flame_layer", "smoke_layer"}) g.connect({from, "layer", "output", "layers"});
    return g;
}

struct Run {
    bool compiled = false;
    std::string problem;  // compile issues when refused; the broken invariant when stepping failed
    std::vector<std::string> warnings;  // every diagnostics warning seen
    pyro::Diagnostics last;
};

Run simulate(const nodes::Graph& g, int frames) {
    Run r;
    const nodes::CompileResult c = nodes::compile(g);
    if (!c.scene) {
        for (const auto& i : c.issues) r.problem += i.toString() + "; ";
        return r;
    }
    r.compiled = true;
    try {
        pyro::Simulation sim(c.scene->simulation);
        for (int f = 1; f <= frames; ++f) {
            sim.step();
            for (const auto& w : sim.diagnostics().warnings)
                if (std::find(r.warnings.begin(), r.warnings.end(), w) == r.warnings.end()) r.warnings.push_back(w);
            const std::string bad = pyro::fuzz::checkState(sim);
            if (!bad.empty()) {
                r.problem = "frame " + std::to_string(f) + ": " + bad;
                break;
            }
        }
        r.last = sim.diagnostics();
    } catch (const std::exception& e) {
        r.problem = std::string("threw: ") + e.what();
    }
    return r;
}

bool anyWarningMentions(const Run& r, std::initializer_list<const char*> words) {
    for (std::string w : r.warnings) {
        std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        for (const char* word : words)
            if (w.find(word) != std::string::npos) return true;
    }
    return false;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : " | ") + x;
    return s.empty() ? "(no warnings)" : s;
}

// Parameters whose extreme makes one frame cost minutes at any implementation (they are
// resolutions or counts); the sweep leaves them to the named cases.
bool isCostParam(const std::string& type, const std::string& param) {
    return (type == "solver" && (param == "grid_resolution" || param == "max_substeps" || param == "substeps" ||
                                 param == "max_vortons" || param == "max_tracers")) ||
           (type == "initial_shape" && (param == "vortons" || param == "tracers")) ||
           (type == "emitter" && (param == "vorton_rate" || param == "tracer_rate"));
}

}  // namespace

class ExtremeSettingsTest : public QObject {
    Q_OBJECT
private:
    pyro::ThreadLimit threads_{2};

private Q_SLOTS:
    void theBaseGraphSimulates() {
        const Run r = simulate(baseGraph(), 5);
        QVERIFY2(r.compiled, r.problem.c_str());
        QVERIFY2(r.problem.empty(), r.problem.c_str());
        QVERIFY(r.last.vortons > 0);
    }

    void everyParameterAtItsDeclaredMinimumAndMaximumStaysFinite_data() {
        QTest::addColumn<QString>("node");
        QTest::addColumn<QString>("param");
        QTest::addColumn<bool>("atMax");
        const nodes::Graph g = baseGraph();
        for (const nodes::Node& n : g.nodes())
            for (const nodes::ParamDecl& p : n.decl().params) {
                if (p.type != nodes::ParamType::Float && p.type != nodes::ParamType::Int &&
                    p.type != nodes::ParamType::Vec3)
                    continue;
                if (isCostParam(n.type, p.id)) continue;
                for (bool atMax : {false, true})
                    QTest::newRow((n.id + "." + p.id + (atMax ? "=max" : "=min")).c_str())
                        << QString::fromStdString(n.id) << QString::fromStdString(p.id) << atMax;
            }
    }
    void everyParameterAtItsDeclaredMinimumAndMaximumStaysFinite() {
        QFETCH(QString, node);
        QFETCH(QString, param);
        QFETCH(bool, atMax);
        nodes::Graph g = baseGraph();
        const nodes::Node* n = g.findNode(node.toStdString());
        const nodes::ParamDecl* p = n->decl().param(param.toStdString());
        const double v = atMax ? p->max : p->min;
        nodes::ParamValue value;
        if (p->type == nodes::ParamType::Float) value = v;
        else if (p->type == nodes::ParamType::Int) value = static_cast<long long>(v);
        else value = pyro::Vec3{float(v), float(v), float(v)};
        g.setParam(n->id, p->id, value);
        const Run r = simulate(g, budget(2, 4, 20));
        if (!r.compiled) {
            // Refusing a combination is allowed (e.g. fractions summing above 1); it must say why.
            QVERIFY2(!r.problem.empty(), "refused without an issue");
            qInfo("refused: %s", r.problem.c_str());
            return;
        }
        QVERIFY2(r.problem.empty(), (r.problem + "; warnings: " + joined(r.warnings)).c_str());
    }

    void theMaximumCountsStayFiniteAndWithinTheirCaps() {
        nodes::Graph g = baseGraph();
        const nodes::ParamDecl* vc = g.findNode("solver")->decl().param("max_vortons");
        const nodes::ParamDecl* tc = g.findNode("solver")->decl().param("max_tracers");
        g.setParam("solver", "max_vortons", static_cast<long long>(vc->max));
        g.setParam("solver", "max_tracers", static_cast<long long>(tc->max));
        const nodes::ParamDecl* vr = g.findNode("emitter")->decl().param("vorton_rate");
        const nodes::ParamDecl* tr = g.findNode("emitter")->decl().param("tracer_rate");
        g.setParam("emitter", "vorton_rate", vr->max);
        g.setParam("emitter", "tracer_rate", kSanitized ? tr->max / 10 : tr->max);
        const Run r = simulate(g, budget(1, 2, 5));
        QVERIFY2(r.compiled, r.problem.c_str());
        QVERIFY2(r.problem.empty(), r.problem.c_str());
        qInfo("after the frames: %zu vortons, %zu tracers; warnings: %s", r.last.vortons, r.last.tracers,
              joined(r.warnings).c_str());
    }

    void reachingTheCountCapsIsReportedInTheDiagnostics() {
        nodes::Graph g = baseGraph();
        g.setParam("solver", "max_vortons", 32LL);
        g.setParam("solver", "max_tracers", 100LL);
        const Run r = simulate(g, 10);
        QVERIFY2(r.compiled, r.problem.c_str());
        QVERIFY2(r.problem.empty(), r.problem.c_str());
        QVERIFY(r.last.vortons <= 32 && r.last.tracers <= 100);
        QVERIFY2(anyWarningMentions(r, {"cap", "limit", "max"}), joined(r.warnings).c_str());
    }

    void aHugeTimeStepIsSubsteppedOrLimitedAndSaysSo() {
        nodes::Graph g = baseGraph();
        g.setParam("solver", "time_step", g.findNode("solver")->decl().param("time_step")->max);
        g.setParam("emitter", "velocity", pyro::Vec3{0.0f, 20.0f, 0.0f});
        const Run r = simulate(g, 3);
        QVERIFY2(r.compiled, r.problem.c_str());
        QVERIFY2(r.problem.empty(), r.problem.c_str());
        QVERIFY2(r.last.substeps > 1 || !r.warnings.empty(), "neither substepped nor warned");
        QVERIFY2(anyWarningMentions(r, {"cfl", "substep", "clamp", "limit"}), joined(r.warnings).c_str());
    }

    void aTinyTimeStepAdvancesTimeByItAndStaysFinite() {
        nodes::Graph g = baseGraph();
        const double dt = g.findNode("solver")->decl().param("time_step")->min;
        g.setParam("solver", "time_step", dt);
        const Run r = simulate(g, 10);
        QVERIFY2(r.compiled, r.problem.c_str());
        QVERIFY2(r.problem.empty(), r.problem.c_str());
        QVERIFY(std::abs(r.last.time - 10 * dt) <= 10 * dt * 1e-3);
    }

    void zeroViscosityWithStrongVorticityStaysFinite() {
        nodes::Graph g = baseGraph();
        g.setParam("solver", "viscosity", 0.0);
        g.setParam("emitter", "vorticity", g.findNode("emitter")->decl().param("vorticity")->max);
        g.setParam("shape", "strength", g.findNode("shape")->decl().param("strength")->max);
        const Run r = simulate(g, budget(10, 30, 120));
        QVERIFY2(r.compiled, r.problem.c_str());
        QVERIFY2(r.problem.empty(), (r.problem + "; warnings: " + joined(r.warnings)).c_str());
    }

    void aVeryHotFuelStaysFinite() {
        nodes::Graph g = baseGraph();
        const auto maxOf = [&](const char* node, const char* param) {
            return g.findNode(node)->decl().param(param)->max;
        };
        g.setParam("emitter", "temperature", maxOf("emitter", "temperature"));
        g.setParam("emitter", "fuel", 1.0);
        g.setParam("combustion", "heat_release", maxOf("combustion", "heat_release"));
        g.setParam("combustion", "rate_factor", maxOf("combustion", "rate_factor"));
        g.setParam("combustion", "specific_heat", g.findNode("combustion")->decl().param("specific_heat")->min);
        g.setParam("heat", "radiative_cooling", maxOf("heat", "radiative_cooling"));
        g.setParam("heat", "diffusivity", maxOf("heat", "diffusivity"));
        const Run r = simulate(g, budget(5, 20, 100));
        QVERIFY2(r.compiled, r.problem.c_str());
        QVERIFY2(r.problem.empty(), (r.problem + "; warnings: " + joined(r.warnings)).c_str());
        qInfo("max temperature %g K; warnings: %s", double(r.last.maxTemperature), joined(r.warnings).c_str());
    }

    void aBodyInsideAnEmitterStaysFinite() {
        nodes::Graph g = baseGraph();
        g.setParam("ball", "center", pyro::Vec3{0.0f, 0.0f, 0.0f});  // the emitter's centre
        g.setParam("ball", "radius", 0.5);                           // larger than the emitter
        g.setParam("emitter", "size", pyro::Vec3{0.2f, 0.2f, 0.2f});
        for (const char* motion : {"fixed", "free"}) {
            g.setParam("ball", "motion", std::string(motion));
            const Run r = simulate(g, budget(10, 30, 120));
            QVERIFY2(r.compiled, r.problem.c_str());
            QVERIFY2(r.problem.empty(), (std::string(motion) + ": " + r.problem).c_str());
            qInfo("%s body inside the emitter: warnings: %s", motion, joined(r.warnings).c_str());
        }
    }

    // Resolution and substep limits at their declared maxima: they must either be limited by
    // the solver (with a warning) or run; this case documents which (see docs/reliability.md).
    // Sized per vorton, grid_resolution 512 is only a cap. A fixed 512^3 grid is lowered to the
    // 128^3 budget with a warning (finding #4); at 64 substeps that is minutes per frame, so the
    // fixed case runs only with PYROGRAPH_SLOW_TESTS (core's own test checks the budget quickly).
    void theGridResolutionAndSubstepMaximaStayFinite() {
        QFETCH(QString, sizing);
        if (sizing == "fixed" && !slowTests()) QSKIP("a fixed 128^3 grid at 64 substeps: runs only with PYROGRAPH_SLOW_TESTS");
        nodes::Graph g = baseGraph();
        const nodes::NodeDecl& s = g.findNode("solver")->decl();
        g.setParam("solver", "grid_sizing", sizing.toStdString());
        g.setParam("solver", "grid_resolution", static_cast<long long>(s.param("grid_resolution")->max));
        g.setParam("solver", "substeps", static_cast<long long>(s.param("substeps")->max));
        g.setParam("solver", "max_substeps", static_cast<long long>(s.param("max_substeps")->max));
        const Run r = simulate(g, 1);
        QVERIFY2(r.compiled, r.problem.c_str());
        QVERIFY2(r.problem.empty(), r.problem.c_str());
        qInfo("substeps %d; warnings: %s", r.last.substeps, joined(r.warnings).c_str());
    }
    void theGridResolutionAndSubstepMaximaStayFinite_data() {
        QTest::addColumn<QString>("sizing");
        QTest::newRow("per_vorton") << QString("per_vorton");
        QTest::newRow("fixed") << QString("fixed");
    }
};

QTEST_GUILESS_MAIN(ExtremeSettingsTest)
#include "extreme_settings_test.moc"
