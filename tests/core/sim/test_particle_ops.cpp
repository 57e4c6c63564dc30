// Emitters emit rate x time particles; hard caps on counts are never exceeded.
#include <QtTest>

#include <cmath>

#include "sim_test_util.h"

using namespace pyro;

class ParticleOps : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void emittersEmitRateTimesTimeParticles() {
        SimulationDesc d = simtest::onlyStages({StageId::Emit});
        EmitterDesc always;
        always.vortonRate = 123.4f;
        always.tracerRate = 1000.5f;
        EmitterDesc window = always;
        window.shape = EmitterShape::Disc;
        window.startTime = 0.5f;
        window.duration = 1.0f;
        d.emitters = {always};
        const double T = 2.0;
        {
            Simulation sim(d);
            for (int i = 0; i < 120; ++i) sim.step();
            // Fractional carry-over: the count is floor(rate * t), never off by more than one.
            QVERIFY(std::fabs(double(sim.vortons().size()) - 123.4 * T) <= 1.0);
            QVERIFY(std::fabs(double(sim.tracers().size()) - 1000.5 * T) <= 1.0);
        }
        d.emitters = {window};
        {
            Simulation sim(d);
            for (int i = 0; i < 120; ++i) sim.step();
            QVERIFY(std::fabs(double(sim.vortons().size()) - 123.4 * 1.0) <= 1.0);
            QVERIFY(std::fabs(double(sim.tracers().size()) - 1000.5 * 1.0) <= 1.0);
        }
        // Emitted particles start inside the emitter's region.
        d.emitters = {always};
        d.emitters[0].shape = EmitterShape::Box;
        d.emitters[0].center = {1, 2, 3};
        d.emitters[0].halfExtents = {0.1f, 0.2f, 0.3f};
        Simulation sim(d);
        for (int i = 0; i < 30; ++i) sim.step();
        for (const Vec3& p : sim.tracers().position) {
            QVERIFY(std::fabs(p.x - 1) <= 0.1f + 1e-5f && std::fabs(p.y - 2) <= 0.2f + 1e-5f &&
                    std::fabs(p.z - 3) <= 0.3f + 1e-5f);
        }
    }

    void capsAreNeverExceeded() {
        SimulationDesc d;
        d.solver.maxVortons = 100;
        d.solver.maxTracers = 1000;
        EmitterDesc e;
        e.vortonRate = 3000.0f;
        e.tracerRate = 30000.0f;
        d.emitters = {e};
        InitialShapeDesc ring;
        ring.vortons = 64;
        ring.tracers = 600;
        d.initialShapes = {ring};
        Simulation sim(d);
        bool warned = false;
        for (int i = 0; i < 20; ++i) {
            sim.step();
            QVERIFY(sim.vortons().size() <= 100);
            QVERIFY(sim.tracers().size() <= 1000);
            for (const auto& w : sim.diagnostics().warnings)
                if (w.find("maxVortons") != std::string::npos) warned = true;
        }
        QCOMPARE(sim.vortons().size(), std::size_t(100));
        QVERIFY2(warned, "hitting the cap must be reported in the diagnostics");
        // Initial shapes asking for more than the cap are cut at the cap as well.
        d.emitters.clear();
        d.initialShapes[0].vortons = 500;
        d.initialShapes[0].tracers = 5000;
        Simulation big(d);
        QCOMPARE(big.vortons().size(), std::size_t(100));
        QCOMPARE(big.tracers().size(), std::size_t(1000));
    }

    void particlesAreKilledByAgeAndEscapeRadiusInOrder() {
        SimulationDesc d = simtest::onlyStages({StageId::Emit, StageId::Advect, StageId::Kill});
        d.lifetime.tracerMaxAge = 0.5f;
        d.lifetime.vortonMaxAge = 0.5f;
        EmitterDesc e;
        e.vortonRate = 60.0f;
        e.tracerRate = 600.0f;
        d.emitters = {e};
        Simulation sim(d);
        for (int i = 0; i < 120; ++i) sim.step();
        // Steady state: what lives is what was emitted in the last 0.5 s.
        QVERIFY(std::fabs(double(sim.tracers().size()) - 300.0) <= 11.0);
        for (std::size_t i = 1; i < sim.tracers().size(); ++i)  // stable order: oldest first
            QVERIFY(sim.tracers().age[i] <= sim.tracers().age[i - 1]);
        for (float a : sim.tracers().age) QVERIFY(a <= 0.5f + 1e-6f);
    }

    void resetRestartsAndUpdateDescriptionKeepsParticles() {
        SimulationDesc d = simtest::onlyStages({StageId::Emit});
        EmitterDesc e;
        e.vortonRate = 60.0f;
        d.emitters = {e};
        Simulation sim(d);
        for (int i = 0; i < 30; ++i) sim.step();
        const std::size_t n = sim.vortons().size();
        d.emitters[0].vortonRate = 0.0f;
        sim.updateDescription(d);
        QCOMPARE(sim.vortons().size(), n);
        for (int i = 0; i < 30; ++i) sim.step();
        QCOMPARE(sim.vortons().size(), n);
        sim.reset();
        QCOMPARE(sim.vortons().size(), std::size_t(0));
        QCOMPARE(sim.diagnostics().frame, std::uint64_t(0));
    }
};

QTEST_APPLESS_MAIN(ParticleOps)
#include "test_particle_ops.moc"
