// The same description and seed give bitwise-identical particles on 1 and 2 threads.
#include <QtTest>

#include <cstring>

#include "pyrograph/core/parallel.h"
#include "sim_test_util.h"

using namespace pyro;

namespace {

SimulationDesc everything(VelocityMethod method) {
    SimulationDesc d;
    d.solver.velocityMethod = method;
    d.solver.viscosity = 0.0005f;
    d.solver.seed = 7;
    d.fluid.thermalDiffusivity = 0.0005f;
    d.fluid.radiativeCooling = 1e-12f;
    d.combustion.enabled = true;
    d.combustion.oxygenLimited = true;
    d.flameToSmoke.enabled = true;
    EmitterDesc e;
    e.fuel = 0.6f;
    e.temperature = 900.0f;
    e.vortonRate = 600.0f;
    e.tracerRate = 60000.0f;
    e.jitter = 0.3f;
    e.vorticity = 2.0f;
    d.emitters = {e};
    InitialShapeDesc noise;
    noise.kind = InitialShapeKind::Noise;
    noise.center = {0, 0.5f, 0};
    noise.vortons = simtest::reducedSize() ? 2100 : 2500;  // > 2048 vortons: more than one chunk
    noise.tracers = simtest::reducedSize() ? 5000 : 20000;
    d.initialShapes = {noise};
    SphereBodyDesc ball;
    ball.center = {0, 1.0f, 0};
    ball.free = true;
    d.bodies = {ball};
    WindDesc w;
    w.velocity = {0.2f, 0, 0};
    w.gust = 0.1f;
    d.winds = {w};
    d.lifetime.tracerMaxAge = 0.2f;
    return d;
}

}  // namespace

class Threads : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void resultsAtOneAndTwoThreadsAreBitwiseIdentical() {
        for (VelocityMethod m : {VelocityMethod::Treecode, VelocityMethod::Poisson}) {
            const SimulationDesc d = everything(m);
            std::vector<Vortons> v;
            std::vector<Tracers> t;
            std::vector<std::vector<BodyState>> b;
            for (int threads : {1, 2}) {
                ThreadLimit limit(threads);
                Simulation sim(d);
                for (int i = 0; i < 15; ++i) sim.step();
                v.push_back(sim.vortons());
                t.push_back(sim.tracers());
                b.push_back(sim.bodies());
            }
            QVERIFY(v[0].size() > 2048);  // more than one chunk
            QVERIFY2(simtest::sameBits(v[0], v[1]), "vortons differ between 1 and 2 threads");
            QVERIFY2(simtest::sameBits(t[0], t[1]), "tracers differ between 1 and 2 threads");
            QCOMPARE(b[0].size(), b[1].size());
            QVERIFY(std::memcmp(&b[0][0].position, &b[1][0].position, sizeof(Vec3)) == 0);
            QVERIFY(std::memcmp(&b[0][0].velocity, &b[1][0].velocity, sizeof(Vec3)) == 0);
            QVERIFY(std::memcmp(&b[0][0].temperature, &b[1][0].temperature, sizeof(float)) == 0);
        }
    }
};

QTEST_APPLESS_MAIN(Threads)
#include "test_threads.moc"
