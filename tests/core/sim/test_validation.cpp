// Invalid descriptions are refused naming the field; valid extremes never produce NaN or Inf.
#include <QtTest>

#include <cmath>
#include <functional>
#include <limits>

#include "pyrograph/core/errors.h"
#include "sim_test_util.h"

using namespace pyro;

class Validation : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void invalidDescriptionsAreRefusedNamingTheField() {
        const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
        SimulationDesc base;
        base.emitters.resize(2);
        base.bodies.resize(2);
        base.initialShapes.resize(1);
        base.winds.resize(1);
        QVERIFY_THROWS_NO_EXCEPTION(validateDescription(base));
        struct Case {
            const char* field;
            std::function<void(SimulationDesc&)> spoil;
        };
        const Case cases[] = {
            {"solver.timeStep", [&](SimulationDesc& d) { d.solver.timeStep = nan; }},
            {"solver.timeStep", [&](SimulationDesc& d) { d.solver.timeStep = 0.0f; }},
            {"solver.theta", [&](SimulationDesc& d) { d.solver.theta = -0.1f; }},
            {"solver.gridResolution", [&](SimulationDesc& d) { d.solver.gridResolution = 1; }},
            {"solver.maxSubsteps", [&](SimulationDesc& d) { d.solver.maxSubsteps = 0; }},
            {"solver.viscosity", [&](SimulationDesc& d) { d.solver.viscosity = inf; }},
            {"fluid.ambientTemperature", [&](SimulationDesc& d) { d.fluid.ambientTemperature = 0.0f; }},
            {"fluid.ambientDensity", [&](SimulationDesc& d) { d.fluid.ambientDensity = -1.0f; }},
            {"fluid.gravity", [&](SimulationDesc& d) { d.fluid.gravity.y = nan; }},
            {"fluid.specificHeat", [&](SimulationDesc& d) { d.fluid.specificHeat = 0.0f; }},
            {"fluid.thermalDiffusivity", [&](SimulationDesc& d) { d.fluid.thermalDiffusivity = -1e-3f; }},
            {"combustion.ambientOxygen", [&](SimulationDesc& d) { d.combustion.ambientOxygen = 2.0f; }},
            {"combustion.rateFactor", [&](SimulationDesc& d) { d.combustion.rateFactor = nan; }},
            {"flameToSmoke.smokeTemperature", [&](SimulationDesc& d) { d.flameToSmoke.smokeTemperature = 0.0f; }},
            {"emitters[1].fuel", [&](SimulationDesc& d) { d.emitters[1].fuel = 1.5f; }},
            {"emitters[0].fuel", [&](SimulationDesc& d) { d.emitters[0].fuel = 0.6f; d.emitters[0].smoke = 0.6f; }},
            {"emitters[0].vortonRate", [&](SimulationDesc& d) { d.emitters[0].vortonRate = -5.0f; }},
            {"emitters[1].vortonRadius", [&](SimulationDesc& d) { d.emitters[1].vortonRadius = 0.0f; }},
            {"emitters[0].center", [&](SimulationDesc& d) { d.emitters[0].center.z = inf; }},
            {"initialShapes[0].axis", [&](SimulationDesc& d) { d.initialShapes[0].axis = {}; }},
            {"bodies[1].radius", [&](SimulationDesc& d) { d.bodies[1].radius = -1.0f; }},
            {"bodies[0].density", [&](SimulationDesc& d) { d.bodies[0].density = nan; }},
            {"winds[0].gust", [&](SimulationDesc& d) { d.winds[0].gust = -1.0f; }},
            {"lifetime.tracerMaxAge", [&](SimulationDesc& d) { d.lifetime.tracerMaxAge = nan; }},
            {"stages[0]", [&](SimulationDesc& d) { d.stages[0] = StageId(99); }},
        };
        for (const Case& c : cases) {
            SimulationDesc d = base;
            c.spoil(d);
            try {
                validateDescription(d);
                QFAIL(qPrintable(QString("accepted a bad %1").arg(c.field)));
            } catch (const InvalidDescriptionError& e) {
                QCOMPARE(QString::fromStdString(e.field()), QString(c.field));
            }
            QVERIFY_THROWS_EXCEPTION(InvalidDescriptionError, Simulation{d});
        }
        // A refused live update leaves the running simulation as it was.
        Simulation sim(base);
        SimulationDesc bad = base;
        bad.solver.cfl = nan;
        QVERIFY_THROWS_EXCEPTION(InvalidDescriptionError, sim.updateDescription(bad));
        QCOMPARE(sim.description().solver.cfl, base.solver.cfl);
    }

    void extremeValidParametersKeepEveryParticleFinite() {
        SimulationDesc d;
        d.solver.timeStep = 1.0f;
        d.solver.maxSubsteps = 2;
        d.solver.viscosity = 10.0f;
        d.fluid.thermalDiffusivity = 10.0f;
        d.fluid.radiativeCooling = 1.0f;
        d.fluid.buoyancyScale = 1000.0f;
        d.combustion.enabled = true;
        d.combustion.rateFactor = 1e9f;
        d.combustion.activationTemperature = 0.0f;
        d.combustion.heatRelease = 1e10f;
        d.combustion.oxygenLimited = true;
        d.flameToSmoke.enabled = true;
        d.flameToSmoke.rateFactor = 1e9f;
        EmitterDesc e;
        e.fuel = 1.0f;
        e.temperature = 1e5f;
        e.vorticity = 1e5f;
        e.velocity = {0, 1e3f, 0};
        e.vortonRadius = 1e-3f;
        e.vortonRate = 1000.0f;
        d.emitters = {e};
        SphereBodyDesc body;
        body.free = true;
        body.heatTransfer = 1e8f;
        body.center = {0, 0.2f, 0};
        d.bodies = {body};
        Simulation sim(d);
        for (int i = 0; i < 5; ++i) {
            sim.step();
            QString times;
            for (int st = 0; st < kStageCount; ++st)
                times += QString(" %1=%2ms").arg(stageName(StageId(st))).arg(sim.diagnostics().stageMs[st], 0, 'f', 1);
            qInfo("%zu vortons, %zu tracers:%s", sim.vortons().size(), sim.tracers().size(), qPrintable(times));
            const Vortons& v = sim.vortons();
            for (std::size_t p = 0; p < v.size(); ++p) {
                QVERIFY(isFinite(v.position[p]) && isFinite(v.vorticity[p]));
                QVERIFY(std::isfinite(v.temperature[p]) && v.temperature[p] > 0.0f);
            }
            for (const Vec3& p : sim.tracers().position) QVERIFY(isFinite(p));
            QVERIFY(isFinite(sim.bodies()[0].position) && std::isfinite(sim.bodies()[0].temperature));
        }
    }
};

QTEST_APPLESS_MAIN(Validation)
#include "test_validation.moc"
