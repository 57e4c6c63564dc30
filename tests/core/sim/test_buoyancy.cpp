// Buoyancy: light (hot) fluid rises, heavy (cold) fluid sinks, and a free sphere heated by a
// fire below it becomes lighter than the air it displaces and floats away (the seed's scene).
#include <QtTest>

#include <cmath>

#include "sim_test_util.h"

using namespace pyro;

namespace {

Vec3d centroid(const Vortons& v) {
    Vec3d c;
    double w = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        c += Vec3d{double(v.position[i].x) * v.volume[i], double(v.position[i].y) * v.volume[i],
                   double(v.position[i].z) * v.volume[i]};
        w += v.volume[i];
    }
    return {c.x / w, c.y / w, c.z / w};
}

// Centroid displacement of a ball of fluid at temperature T after `seconds`.
Vec3d blobDisplacement(float T, float seconds) {
    SimulationDesc d;
    d.fluid.ambientTemperature = 300.0f;
    InitialShapeDesc ball;
    ball.kind = T > 300.0f ? InitialShapeKind::HotBall : InitialShapeKind::HeavyBall;
    ball.radius = 0.3f;
    ball.temperature = T;
    ball.vortons = simtest::reducedSize() ? 250 : 500;
    ball.tracers = 500;
    d.initialShapes = {ball};
    Simulation sim(d);
    const Vec3d c0 = centroid(sim.vortons());
    const int steps = int(std::lround(seconds / d.solver.timeStep));
    for (int i = 0; i < steps; ++i) sim.step();
    const Vec3d c1 = centroid(sim.vortons());
    return {c1.x - c0.x, c1.y - c0.y, c1.z - c0.z};
}

}  // namespace

class Buoyancy : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void aHotBlobRisesAndAColdOneSinks() {
        // Reduced gravity g' = g |rho - rho0| / rho0 = g |1 - T0/T|. A blob starting from rest
        // cannot outrun free fall under g' (drag and added mass only slow it), and baroclinic
        // spin-up makes it move a clear fraction of that distance within a second.
        const float t = 1.0f;
        for (float T : {450.0f, 200.0f}) {
            const Vec3d d = blobDisplacement(T, t);
            const double gPrime = 9.81 * std::fabs(1.0 - 300.0 / T);
            const double freeFall = 0.5 * gPrime * t * t;
            qInfo("T = %.0f K: centroid moved (%.4f, %.4f, %.4f) m; free fall under g' = %.3f m", T, d.x, d.y, d.z,
                  freeFall);
            const double up = T > 300.0f ? d.y : -d.y;
            QVERIFY2(up > 0.05 * freeFall, "the blob did not move the way buoyancy pushes it");
            QVERIFY2(up < freeFall, "the blob moved faster than free fall under reduced gravity");
            QVERIFY(std::fabs(d.x) < 0.2 * up && std::fabs(d.z) < 0.2 * up);
        }
    }

    void aHeatedFreeSphereRises() {
        // The seed's scene: fuel-laden fluid from a lower region ignites, burns and heats a
        // free, initially neutrally buoyant ball above it, which then floats away.
        auto scene = [](bool fire, bool expands) {
            SimulationDesc d;
            d.fluid.ambientTemperature = 300.0f;
            d.fluid.thermalDiffusivity = 0.0005f;
            d.combustion.enabled = fire;  // without fire the emitted fuel is also cold
            d.combustion.rateFactor = 20.0f;
            d.combustion.activationTemperature = 600.0f;
            d.combustion.heatRelease = 5.0e5f;
            d.flameToSmoke.enabled = true;
            EmitterDesc e;
            e.shape = EmitterShape::Box;
            e.center = {0, 0, 0};
            e.halfExtents = {0.25f, 0.05f, 0.25f};
            e.velocity = {0, 0.5f, 0};
            e.fuel = 0.6f;
            e.temperature = fire ? 900.0f : 300.0f;  // the fire is lit by hot fuel
            e.vortonRate = 300.0f;
            e.tracerRate = 2000.0f;
            e.vortonRadius = 0.05f;
            d.emitters = {e};
            SphereBodyDesc ball;
            ball.center = {0, 0.9f, 0};
            ball.radius = 0.25f;
            ball.density = 1.2f;  // neutral at ambient temperature
            ball.temperature = 300.0f;
            ball.heatCapacity = 1000.0f;
            ball.heatTransfer = 200.0f;
            ball.free = true;
            ball.thermalExpansion = expands;
            d.bodies = {ball};
            d.lifetime.vortonMaxAge = 4.0f;
            d.lifetime.tracerMaxAge = 4.0f;
            d.solver.maxVortons = 3000;
            return d;
        };
        const float seconds = 2.0f;
        struct Case {
            const char* what;
            bool fire, expands;
            double rise = 0, heat = 0;
        } cases[] = {{"fire, expanding ball", true, true}, {"no fire", false, true}, {"fire, rigid ball", true, false}};
        for (Case& c : cases) {
            Simulation sim(scene(c.fire, c.expands));
            const int steps = int(seconds * 60);
            for (int i = 0; i < steps; ++i) sim.step();
            const BodyState& b = sim.bodies()[0];
            c.rise = b.position.y - 0.9;
            c.heat = b.temperature - 300.0;
            qInfo("%s: ball rose %.3f m, warmed %.1f K, density %.3f kg/m^3, max fluid T %.0f K", c.what, c.rise, c.heat,
                  b.density, sim.diagnostics().maxTemperature);
        }
        QVERIFY2(cases[0].heat > 50.0, "the fire did not heat the ball");
        QVERIFY2(cases[0].rise > 1.0, "the heated ball did not float away");
        // Without the fire the jet alone barely lifts it; a ball that does not expand is only
        // pushed by the plume: buoyancy from its own heating is what carries it away.
        QVERIFY2(cases[0].rise > cases[1].rise + 1.0, "the ball rose about as much without the fire");
        QVERIFY2(cases[0].rise > 2.0 * cases[2].rise, "the ball rose as much without thermal expansion");
    }
};

QTEST_APPLESS_MAIN(Buoyancy)
#include "test_buoyancy.moc"
