// Combustion, flame-to-smoke and radiative cooling follow their rate laws exactly.
#include <QtTest>

#include <cmath>

#include "sim_test_util.h"

using namespace pyro;

namespace {

SimulationDesc burning(std::vector<StageId> stages) {
    SimulationDesc d = simtest::onlyStages(std::move(stages));
    d.combustion.enabled = true;
    d.combustion.rateFactor = 5.0f;
    d.combustion.activationTemperature = 600.0f;
    d.flameToSmoke.enabled = true;
    d.flameToSmoke.rateFactor = 3.0f;
    d.flameToSmoke.smokeTemperature = 1000.0f;
    return d;
}

// Exact time (s) for dT/dt = -k (T^4 - a^4) to take T from T0 to T1 (both > a).
double coolingTime(double T0, double T1, double a, double k) {
    auto F = [a](double T) { return (std::log((T - a) / (T + a)) - 2.0 * std::atan(T / a)) / (4.0 * a * a * a); };
    return (F(T1) - F(T0)) / (-k);
}

}  // namespace

class Combustion : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void combustionAtConstantTemperatureFollowsExpMinusKT() {
        SimulationDesc d = burning({StageId::Combust});
        d.combustion.heatRelease = 0.0f;  // keeps T constant
        d.solver.timeStep = 0.1f;         // k dt up to ~2: the update is exact at any step
        Simulation sim(d);
        Vortons& v = sim.mutableVortons();
        for (int i = 0; i < 20; ++i) simtest::addVorton(v, {float(i), 0, 0}, 1e-3f, 0.1f, 400.0f + 80.0f * i, {}, 0.8f);
        for (int step = 1; step <= 30; ++step) {
            sim.step();
            const double t = sim.diagnostics().time;
            for (std::size_t p = 0; p < sim.vortons().size(); ++p) {
                const double T = sim.vortons().temperature[p];
                const double k = 5.0 * std::exp(-600.0 / T);
                const double expected = 0.8 * std::exp(-k * t);
                QVERIFY2(std::fabs(sim.vortons().fuel[p] - expected) <= 2e-6 + 1e-5 * expected,
                         qPrintable(QString("T=%1 t=%2 fuel %3 expected %4").arg(T).arg(t).arg(sim.vortons().fuel[p]).arg(expected)));
                QVERIFY(std::fabs(sim.vortons().flame[p] - (0.8 - expected)) <= 2e-6 + 1e-5);
            }
        }
    }

    void withDiffusionOffTemperaturePlusHeatOfFuelStaysConstantPerParticle() {
        SimulationDesc d = burning({StageId::Combust, StageId::FlameToSmoke, StageId::Heat});
        d.combustion.heatRelease = 5.0e5f;
        d.fluid.specificHeat = 1005.0f;
        d.fluid.thermalDiffusivity = 0.0f;
        d.solver.timeStep = 0.05f;
        Simulation sim(d);
        Vortons& v = sim.mutableVortons();
        for (int i = 0; i < 16; ++i)
            simtest::addVorton(v, {0.1f * i, 0, 0}, 1e-3f, 0.05f, 500.0f + 60.0f * i, {}, 0.05f * i);
        const double g = 5.0e5 / 1005.0;
        std::vector<double> invariant;
        for (std::size_t p = 0; p < v.size(); ++p) invariant.push_back(v.temperature[p] + g * v.fuel[p]);
        for (int step = 0; step < 60; ++step) {
            sim.step();
            for (std::size_t p = 0; p < sim.vortons().size(); ++p) {
                const double now = sim.vortons().temperature[p] + g * sim.vortons().fuel[p];
                QVERIFY2(std::fabs(now - invariant[p]) <= 1e-5 * invariant[p],
                         qPrintable(QString("particle %1: %2 vs %3").arg(p).arg(now).arg(invariant[p])));
            }
        }
        QVERIFY(sim.vortons().fuel[15] < 0.5f * 0.75f);  // it did burn
    }

    void flameDecaysToSmokeAtRateBTimesExpMinusTOverTsSquared() {
        SimulationDesc d = burning({StageId::FlameToSmoke});
        d.solver.timeStep = 0.1f;
        Simulation sim(d);
        Vortons& v = sim.mutableVortons();
        for (int i = 0; i < 12; ++i)
            simtest::addVorton(v, {float(i), 0, 0}, 1e-3f, 0.1f, 300.0f + 150.0f * i, {}, 0.0f, 0.7f, 0.1f);
        for (int step = 1; step <= 40; ++step) {
            sim.step();
            const double t = sim.diagnostics().time;
            for (std::size_t p = 0; p < sim.vortons().size(); ++p) {
                const double a = sim.vortons().temperature[p] / 1000.0;
                const double k = 3.0 * std::exp(-a * a);
                const double flame = 0.7 * std::exp(-k * t);
                QVERIFY(std::fabs(sim.vortons().flame[p] - flame) <= 2e-6 + 1e-5 * flame);
                QVERIFY(std::fabs(sim.vortons().smoke[p] - (0.1 + 0.7 - flame)) <= 1e-5);
            }
        }
    }

    void fractionsStayInZeroOneAtAnyTimeStep() {
        SimulationDesc d = burning(defaultStages());
        d.combustion.rateFactor = 1.0e6f;     // absurdly fast reactions...
        d.flameToSmoke.rateFactor = 1.0e5f;
        d.combustion.heatRelease = 2.0e6f;
        d.solver.timeStep = 0.25f;            // ...and a huge step
        d.solver.maxSubsteps = 2;
        d.fluid.thermalDiffusivity = 0.002f;
        EmitterDesc e;
        e.center = {0, 0, 0};
        e.fuel = 0.7f;
        e.flame = 0.2f;
        e.smoke = 0.1f;
        e.temperature = 900.0f;
        e.vortonRate = 200.0f;
        e.tracerRate = 2000.0f;
        d.emitters = {e};
        Simulation sim(d);
        for (int step = 0; step < 12; ++step) {
            sim.step();
            const Vortons& v = sim.vortons();
            for (std::size_t p = 0; p < v.size(); ++p) {
                for (float y : {v.fuel[p], v.flame[p], v.smoke[p], v.oxygen[p]}) QVERIFY(y >= 0.0f && y <= 1.0f);
                QVERIFY(double(v.fuel[p]) + v.flame[p] + v.smoke[p] <= 1.0 + 1e-5);
                QVERIFY(std::isfinite(v.temperature[p]) && isFinite(v.position[p]));
            }
            const Tracers& t = sim.tracers();
            for (std::size_t p = 0; p < t.size(); ++p) {
                for (float y : {t.fuel[p], t.flame[p], t.smoke[p]}) QVERIFY(y >= 0.0f && y <= 1.0f);
                QVERIFY(double(t.fuel[p]) + t.flame[p] + t.smoke[p] <= 1.0 + 1e-5);
            }
        }
        QVERIFY(sim.vortons().size() > 0 && sim.tracers().size() > 0);
    }

    void oxygenLimitedFireInAClosedRegionDies() {
        SimulationDesc d = burning({StageId::Combust});
        d.combustion.oxygenLimited = true;
        d.combustion.ambientOxygen = 0.23f;
        d.combustion.oxygenPerFuel = 3.5f;
        d.combustion.heatRelease = 0.0f;  // constant T: the only brake is oxygen
        InitialShapeDesc ball;
        ball.kind = InitialShapeKind::HotBall;
        ball.temperature = 1200.0f;
        ball.fuel = 0.5f;
        ball.vortons = 64;
        ball.tracers = 0;
        d.initialShapes = {ball};
        Simulation sim(d);
        const float o0 = sim.vortons().oxygen[0];
        QCOMPARE(o0, 0.23f * 0.5f);  // emitted fluid's air carries ambient oxygen
        for (int i = 0; i < 600; ++i) sim.step();  // 10 s, k = 5 e^{-0.5} ~ 3/s
        const double fuelLate = sim.diagnostics().totalFuel;
        for (int i = 0; i < 60; ++i) sim.step();
        const double fuelEnd = sim.diagnostics().totalFuel;
        const double expectedLeft = 0.5 - o0 / 3.5;  // all oxygen used, fuel left unburnt
        for (std::size_t p = 0; p < sim.vortons().size(); ++p) {
            QVERIFY(std::fabs(sim.vortons().fuel[p] - expectedLeft) <= 1e-3 * expectedLeft);
            QVERIFY(sim.vortons().oxygen[p] <= 1e-3f * o0);
        }
        QVERIFY2(std::fabs(fuelEnd - fuelLate) <= 1e-4 * fuelEnd, "the fire is still burning");
        // The same region with unlimited oxygen burns all its fuel.
        d.combustion.oxygenLimited = false;
        Simulation open(d);
        for (int i = 0; i < 600; ++i) open.step();
        QVERIFY(open.diagnostics().totalFuel < 1e-3 * fuelEnd);
    }

    void radiativeCoolingNeverUndershootsAmbient() {
        SimulationDesc d = simtest::onlyStages({StageId::Heat});
        d.fluid.ambientTemperature = 300.0f;
        d.fluid.radiativeCooling = 1.0e-6f;  // k T^4 at 3000 K is 8e7 K/s: stiff at 1/60 s
        Simulation sim(d);
        Vortons& v = sim.mutableVortons();
        for (float T : {3000.0f, 1500.0f, 600.0f, 301.0f, 299.0f, 100.0f, 2.0f})
            simtest::addVorton(v, {}, 1e-3f, 0.1f, T);
        std::vector<float> prev(v.temperature);
        for (int step = 0; step < 200; ++step) {
            sim.step();
            for (std::size_t p = 0; p < sim.vortons().size(); ++p) {
                const float T = sim.vortons().temperature[p];
                if (prev[p] >= 300.0f) QVERIFY(T >= 300.0f && T <= prev[p]);
                else QVERIFY(T <= 300.0f && T >= prev[p]);
                prev[p] = T;
            }
        }
        for (float T : prev) QVERIFY(std::fabs(T - 300.0f) < 1.0f);
    }

    void radiativeCoolingFollowsTheT4LawAtSmallSteps() {
        SimulationDesc d = simtest::onlyStages({StageId::Heat});
        d.fluid.ambientTemperature = 300.0f;
        d.fluid.radiativeCooling = 1.0e-12f;
        d.solver.timeStep = 1.0f / 60.0f;
        Simulation sim(d);
        simtest::addVorton(sim.mutableVortons(), {}, 1e-3f, 0.1f, 1500.0f);
        for (int step = 0; step < 1800; ++step) sim.step();  // 30 s
        const double T = sim.vortons().temperature[0];
        const double exact = coolingTime(1500.0, T, 300.0, 1.0e-12);
        qInfo("T(30 s) = %.3f K; the exact law reaches it at %.4f s", T, exact);
        // Backward Euler's error is O(k T^3 dt) ~ 1e-4 relative here; 1% is generous.
        QVERIFY(std::fabs(exact - sim.diagnostics().time) <= 0.01 * sim.diagnostics().time);
    }
};

QTEST_APPLESS_MAIN(Combustion)
#include "test_combustion.moc"
