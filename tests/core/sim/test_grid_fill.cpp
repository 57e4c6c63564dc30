// Computing only the velocity-grid points particles read changes no result.
//
// Law: every stage reads the velocity grid only at the corners of cells within one cell of a
// vorton, a tracer or a body (trilinear samples, the central-difference gradient, midpoints of
// particles moving less than a cell), and the rest of the grid is computed before anything else
// reads it. So a simulation that computes only those points (VelocityGridFill::AroundParticles)
// must give the same particles, bodies and (whole) velocity grid, bit for bit, as one that
// computes every point every substep (VelocityGridFill::Whole), for every velocity solver; and
// this must hold when particles outrun the CFL limit, whose midpoints leave the computed points.
#include <QtTest>

#include <cstring>

#include "sim_test_util.h"

using namespace pyro;

namespace {

// A plume from an emitter, a noise blob, a free body in its path and a gusting wind.
SimulationDesc plume(VelocityMethod method) {
    SimulationDesc d;
    d.solver.velocityMethod = method;
    d.solver.viscosity = 0.0005f;
    d.solver.subgridConstant = 0.3f;
    d.solver.seed = 3;
    d.fluid.thermalDiffusivity = 0.0005f;
    d.combustion.enabled = true;
    d.flameToSmoke.enabled = true;
    EmitterDesc e;
    e.fuel = 0.6f;
    e.temperature = 900.0f;
    e.vortonRate = 300.0f;
    e.tracerRate = 30000.0f;
    e.jitter = 0.3f;
    e.vorticity = 2.0f;
    d.emitters = {e};
    InitialShapeDesc noise;
    noise.kind = InitialShapeKind::Noise;
    noise.center = {1.5f, 0.5f, 0};
    noise.vortons = simtest::reducedSize() ? 300 : 800;
    noise.tracers = simtest::reducedSize() ? 3000 : 10000;
    d.initialShapes = {noise};
    SphereBodyDesc ball;
    ball.center = {0, 0.8f, 0};
    ball.radius = 0.2f;
    ball.free = true;
    d.bodies = {ball};
    WindDesc w;
    w.velocity = {0.3f, 0, 0};
    w.gust = 0.1f;
    d.winds = {w};
    d.lifetime.tracerMaxAge = 0.5f;
    return d;
}

bool sameBodies(const std::vector<BodyState>& a, const std::vector<BodyState>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!(a[i].position == b[i].position) || !(a[i].velocity == b[i].velocity) ||
            !(a[i].angularVelocity == b[i].angularVelocity) || a[i].temperature != b[i].temperature)
            return false;
    return true;
}

struct Outcome {
    Vortons vortons;
    Tracers tracers;
    std::vector<BodyState> bodies;
    UniformGrid<Vec3> velocity;
    UniformGrid<Vec3> afterNewSolver;  // the grid asked for right after the solver was replaced
    std::size_t leftOut = 0;       // grid points not computed by the velocity stages, summed
    std::size_t farMidpoints = 0;  // particles advected after the rest was computed, summed
};

// With `retune`, the description is updated before every frame as a game moving a force would
// (the vortex's centre moves), and once with another opening angle (a new solver).
Outcome run(SimulationDesc d, VelocityGridFill fill, int frames, int gridEvery, bool retune = false) {
    d.solver.gridFill = fill;
    Simulation sim(d);
    Outcome o;
    for (int f = 1; f <= frames; ++f) {
        if (retune) {
            SimulationDesc next = sim.description();
            if (next.vortexForces.empty()) next.vortexForces.push_back({});
            next.vortexForces[0].center = {0.02f * float(f), 0.5f, 0.0f};
            next.vortexForces[0].radius = 0.3f;
            const bool newSolver = f == frames / 2 + 1;  // not a frame whose grid was asked for
            if (newSolver) next.solver.theta = 0.6f;
            sim.updateDescription(next);
            if (newSolver) o.afterNewSolver = sim.velocityGrid();
        }
        sim.step();
        const Diagnostics& g = sim.diagnostics();
        o.leftOut += g.gridPoints - g.gridPointsComputed;
        o.farMidpoints += g.farMidpoints;
        // Asking for the grid mid-run computes the rest; the run must go on unchanged.
        if (f % gridEvery == 0) o.velocity = sim.velocityGrid();
    }
    o.vortons = sim.vortons();
    o.tracers = sim.tracers();
    o.bodies = sim.bodies();
    o.velocity = sim.velocityGrid();
    return o;
}

void compare(const Outcome& whole, const Outcome& part, const char* what) {
    QVERIFY2(whole.vortons.size() > 100 && whole.tracers.size() > 1000, what);
    QVERIFY2(simtest::sameBits(whole.vortons, part.vortons), qPrintable(QString("%1: vortons differ").arg(what)));
    QVERIFY2(simtest::sameBits(whole.tracers, part.tracers), qPrintable(QString("%1: tracers differ").arg(what)));
    QVERIFY2(sameBodies(whole.bodies, part.bodies), qPrintable(QString("%1: bodies differ").arg(what)));
    QCOMPARE(part.velocity.size(), whole.velocity.size());
    QVERIFY2(std::memcmp(part.velocity.data(), whole.velocity.data(), whole.velocity.size() * sizeof(Vec3)) == 0,
             qPrintable(QString("%1: the velocity grid differs").arg(what)));
    QCOMPARE(part.afterNewSolver.size(), whole.afterNewSolver.size());
    if (whole.afterNewSolver.size() > 0)  // only runs that replaced their solver have one (memcmp of no data is UB)
        QVERIFY2(std::memcmp(part.afterNewSolver.data(), whole.afterNewSolver.data(),
                             whole.afterNewSolver.size() * sizeof(Vec3)) == 0,
                 qPrintable(QString("%1: the grid asked for after a new solver differs").arg(what)));
    QCOMPARE(whole.leftOut, std::size_t(0));
}

}  // namespace

class GridFill : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void computingOnlyThePointsParticlesReadChangesNoResult() {
        for (VelocityMethod m : {VelocityMethod::Treecode, VelocityMethod::Direct, VelocityMethod::Poisson}) {
            if (m == VelocityMethod::Direct && simtest::reducedSize()) continue;  // O(N M): slow under ASan
            const SimulationDesc d = plume(m);
            const int frames = simtest::reducedSize() ? 12 : 30;
            const Outcome whole = run(d, VelocityGridFill::Whole, frames, 7);
            const Outcome part = run(d, VelocityGridFill::AroundParticles, frames, 7);
            compare(whole, part, m == VelocityMethod::Treecode ? "treecode" : m == VelocityMethod::Direct ? "direct" : "poisson");
            // The plume leaves part of its box empty: the partial fill must have left points out,
            // or this test compared two whole fills.
            QVERIFY2(part.leftOut > 0, "no grid point was left out");
        }
        // Tracers by Adams-Bashforth 2 read only their own cell, except in their first substep.
        SimulationDesc d = plume(VelocityMethod::Treecode);
        d.solver.tracerAdvection = TracerAdvection::AdamsBashforth2;
        const int frames = simtest::reducedSize() ? 12 : 30;
        compare(run(d, VelocityGridFill::Whole, frames, 7), run(d, VelocityGridFill::AroundParticles, frames, 7),
                "treecode, Adams-Bashforth tracers");
        // A description updated before every frame, and once with a new solver: the points left
        // out are computed when asked for, or before the solver they belong to is replaced.
        compare(run(d, VelocityGridFill::Whole, frames, 7, true), run(d, VelocityGridFill::AroundParticles, frames, 7, true),
                "treecode, the description updated every frame");
    }

    // With one substep allowed and fast flow the particles move several cells per substep, so
    // the midpoints of many lie beyond the computed points: they are advected after the rest
    // of the grid is computed, with the same result as from the whole grid.
    // Under Adams-Bashforth 2 the late pass holds the vortons and the tracers in their first
    // substep.
    void particlesOutrunningTheComputedPointsMoveAsWithTheWholeGrid() {
        for (TracerAdvection scheme : {TracerAdvection::AsVortons, TracerAdvection::AdamsBashforth2}) {
            SimulationDesc d = plume(VelocityMethod::Treecode);
            d.solver.maxSubsteps = 1;
            d.solver.tracerAdvection = scheme;
            d.winds[0].velocity = {25.0f, 0, 0};  // m/s: several cells per 1/60 s step
            d.solver.escapeRadius = 1000.0f;
            const int frames = simtest::reducedSize() ? 8 : 20;
            const Outcome whole = run(d, VelocityGridFill::Whole, frames, 1000);
            const Outcome part = run(d, VelocityGridFill::AroundParticles, frames, 1000);
            compare(whole, part, scheme == TracerAdvection::AsVortons ? "fast flow" : "fast flow, Adams-Bashforth tracers");
            QVERIFY2(part.farMidpoints > 0, "no midpoint left the computed points: the late pass was not exercised");
            QCOMPARE(whole.farMidpoints, std::size_t(0));
        }
    }
};

QTEST_APPLESS_MAIN(GridFill)
#include "test_grid_fill.moc"
