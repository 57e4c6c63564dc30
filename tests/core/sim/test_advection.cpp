// Tracers moved by Adams-Bashforth 2 converge at second order, with steps of changing length.
//
// Law: a scheme of order p leaves a position error C h^p at a fixed end time, so halving every
// step divides the error by 2^p: 4 for Adams-Bashforth 2 (and the midpoint rule), 2 for Euler.
// The ratio of successive errors tends to 2^p as h -> 0, with a relative deviation of order h;
// at the steps below it is accepted within 20% (3.2 to 4.8 for p = 2), which Euler's 2 misses.
// Where no closed form is at hand the errors are differences of successive refinements
// (Richardson): x_h - x_(h/2) = C h^p (1 - 2^-p) + ..., whose ratios tend to 2^p as well.
// The frames alternate between two lengths (ratio 3/2), so the variable-step weights are used.
#include <QtTest>

#include <cmath>
#include <memory>
#include <vector>

#include "sim_test_util.h"

using namespace pyro;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Runs `sim` to time `end` (s) in frames alternating between `h` and 1.5 `h`; the last frame
// is shortened to land on `end`.
void runTo(Simulation& sim, double end, double h) {
    double t = 0.0;
    for (int i = 0; t < end - 1e-12; ++i) {
        const double dt = std::min(i % 2 ? 1.5 * h : h, end - t);
        sim.advance(float(dt));
        t += dt;
    }
}

// Only the stages that move tracers through a velocity field (and the field, from vortons).
SimulationDesc moving(TracerAdvection scheme, AdvectionScheme vortons = AdvectionScheme::Midpoint) {
    SimulationDesc d = simtest::onlyStages({StageId::Velocity, StageId::Advect});
    d.solver.tracerAdvection = scheme;
    d.solver.advection = vortons;
    d.solver.maxSubsteps = 1;  // one substep per frame: the frame lengths are the steps
    d.solver.cfl = 100.0f;
    return d;
}

// A gusting wind (WindDesc, the law State::windAt applies) and the exact displacement it gives
// over [0, T]: V T + dir g (0.7 (1 - cos(a T)) / a + 0.3 (cos 1 - cos(b T + 1)) / b),
// a = 2 pi f, b = 2.618 a.
struct Gust {
    Vec3 velocity{0.8f, 0.3f, 0.0f};
    float gust = 0.6f, frequency = 1.2f;

    Vec3 displacement(double T) const {
        const double a = 2.0 * kPi * frequency, b = 2.618 * a;
        const double s = 0.7 * (1.0 - std::cos(a * T)) / a + 0.3 * (std::cos(1.0) - std::cos(b * T + 1.0)) / b;
        const double v = std::sqrt(double(velocity.x) * velocity.x + double(velocity.y) * velocity.y);
        const double g = gust * s / v;
        return {float(velocity.x * (T + g)), float(velocity.y * (T + g)), 0.0f};
    }
};

// Tracers at `start`, carried by the wind alone for `end` seconds in steps around h; returns
// the first tracer's error against the closed form (m).
double windError(TracerAdvection scheme, AdvectionScheme vortons, double h, double end) {
    const Gust gust;
    SimulationDesc d = moving(scheme, vortons);
    d.winds = {WindDesc{gust.velocity, gust.gust, gust.frequency}};
    Simulation sim(d);
    Tracers& t = sim.mutableTracers();
    t.position = {Vec3{0.1f, -0.2f, 0.3f}};
    runTo(sim, end, h);
    const Vec3 want = Vec3{0.1f, -0.2f, 0.3f} + gust.displacement(end);
    return double(length(sim.tracers().position[0] - want));
}

// Three rings of tracers (radii 0.5-0.9 m, heights -0.3, 0, 0.3 m) around one vorton spinning
// about z at the origin, moved by the velocity it induces on the grid for `end` seconds.
std::vector<Vec3> swirl(TracerAdvection scheme, AdvectionScheme vortons, double h, double end) {
    SimulationDesc d = moving(scheme, vortons);
    d.solver.gridSizing = GridSizing::Fixed;
    d.solver.gridResolution = 32;
    Simulation sim(d);
    simtest::addVorton(sim.mutableVortons(), {0, 0, 0}, 1.0f, 0.4f, 300.0f, {0, 0, 7.0f});
    Tracers& t = sim.mutableTracers();
    for (int ring = 0; ring < 3; ++ring)
        for (int k = 0; k < 24; ++k) {
            const double phi = 2.0 * kPi * (k + 0.5 * ring) / 24.0, r = 0.5 + 0.2 * ring;
            t.position.push_back(Vec3{float(r * std::cos(phi)), float(r * std::sin(phi)), 0.3f * float(ring - 1)});
        }
    runTo(sim, end, h);
    return sim.tracers().position;
}

// Root-mean-square distance between two sets of positions (m).
double rmsDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += double(lengthSquared(a[i] - b[i]));
    return std::sqrt(sum / double(a.size()));
}

}  // namespace

class Advection : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void aGustingWindCarriesAdamsBashforthTracersAtSecondOrder() {
        const double end = 2.0, h = 1.0 / 20.0;
        for (const auto& [scheme, vortons, order] :
             {std::tuple{TracerAdvection::AdamsBashforth2, AdvectionScheme::Midpoint, 2},
              std::tuple{TracerAdvection::AsVortons, AdvectionScheme::Euler, 1}}) {
            const double e1 = windError(scheme, vortons, h, end), e2 = windError(scheme, vortons, h / 2, end),
                         e3 = windError(scheme, vortons, h / 4, end);
            const double want = std::pow(2.0, order);
            qInfo("order %d: errors %.3e %.3e %.3e m, ratios %.2f %.2f (theory %.0f)", order, e1, e2, e3, e1 / e2,
                  e2 / e3, want);
            QVERIFY2(e3 > 1e-5, "the errors must stay well above float rounding for the ratios to mean anything");
            QVERIFY(e1 / e2 > 0.8 * want && e1 / e2 < 1.2 * want);
            QVERIFY(e2 / e3 > 0.8 * want && e2 / e3 < 1.2 * want);
        }
    }

    void tracersCirclingAVortonConvergeAtSecondOrder() {
        // Steps from 1/30 s down: at 1/15 s the velocity of the tracers nearest the vorton turns by
        // more between substeps than the extrapolation guard allows, so they take midpoint steps
        // and the coarsest run mixes the two schemes (the guard's own test is below).
        const double end = 1.5, h = 1.0 / 30.0;
        for (const auto& [scheme, vortons, order] :
             {std::tuple{TracerAdvection::AdamsBashforth2, AdvectionScheme::Midpoint, 2},
              std::tuple{TracerAdvection::AsVortons, AdvectionScheme::Euler, 1}}) {
            const std::vector<Vec3> x1 = swirl(scheme, vortons, h, end), x2 = swirl(scheme, vortons, h / 2, end),
                                    x3 = swirl(scheme, vortons, h / 4, end), x4 = swirl(scheme, vortons, h / 8, end);
            const double d1 = rmsDistance(x1, x2), d2 = rmsDistance(x2, x3), d3 = rmsDistance(x3, x4);
            const double want = std::pow(2.0, order);
            qInfo("order %d: differences %.3e %.3e %.3e m, ratios %.2f %.2f (theory %.0f)", order, d1, d2, d3,
                  d1 / d2, d2 / d3, want);
            QVERIFY2(d3 > 1e-5, "the differences must stay well above float rounding");
            QVERIFY(d1 / d2 > 0.8 * want && d1 / d2 < 1.2 * want);
            QVERIFY(d2 / d3 > 0.8 * want && d2 / d3 < 1.2 * want);
        }
    }

    void aTracerTakesTheMidpointRuleInItsFirstSubstepAndAfterARestart() {
        // Without a last velocity there is nothing to extrapolate from: a new tracer (age 0)
        // takes the midpoint rule's step, and after a restart so does every tracer, even one
        // placed with an age and a velocity, so one step moves it exactly as a midpoint tracer.
        const Gust gust;
        for (int round = 0; round < 2; ++round) {
            Simulation ab(moving(TracerAdvection::AdamsBashforth2)), mid(moving(TracerAdvection::AsVortons));
            for (Simulation* s : {&ab, &mid}) {
                SimulationDesc d = s->description();
                d.winds = {WindDesc{gust.velocity, gust.gust, gust.frequency}};
                s->updateDescription(d);
                Tracers& t = s->mutableTracers();
                t.position = {Vec3{0.1f, 0.2f, 0.3f}};
                if (round == 1) {  // a run, then a restart, then a tracer with a past
                    s->advance(0.05f);
                    s->advance(0.05f);
                    s->reset();
                    s->mutableTracers().position = {Vec3{0.1f, 0.2f, 0.3f}};
                    s->mutableTracers().velocity = {Vec3{100.0f, 0.0f, 0.0f}};
                    s->mutableTracers().age = {0.5f};
                }
                s->advance(0.05f);
            }
            QCOMPARE(ab.tracers().position[0].x, mid.tracers().position[0].x);
            QCOMPARE(ab.tracers().position[0].y, mid.tracers().position[0].y);
            QCOMPARE(ab.tracers().position[0].z, mid.tracers().position[0].z);
        }
    }

    void aTracerWhoseVelocityJumpedTakesAMidpointStepAndTheRestExtrapolate() {
        // The guard: a tracer extrapolates only when dt (r/2) |u_n - u_(n-1)| <= kMaxExtrapolationCells
        // cells of the velocity grid; otherwise it moves exactly as a midpoint tracer would. Two
        // tracers get a stored velocity u_(n-1) beside their flow: one 5x the guard's speed away,
        // one 0.2x (each checked against the guard after the step, from the stored u_n).
        const float dt = 0.05f;
        auto build = [](TracerAdvection scheme) {
            auto sim = std::make_unique<Simulation>(moving(scheme));
            simtest::addVorton(sim->mutableVortons(), {0, 0, 0}, 1.0f, 0.4f, 300.0f, {0, 0, 7.0f});
            sim->mutableTracers().position = {Vec3{0.6f, 0.0f, 0.1f}, Vec3{-0.7f, 0.2f, -0.1f}};
            return sim;
        };
        auto ab = build(TracerAdvection::AdamsBashforth2), mid = build(TracerAdvection::AsVortons);
        ab->advance(dt);  // every tracer now has a past: an age and a stored velocity
        mid->advance(dt);
        const float h = ab->velocityGrid().shape().spacing.x;
        const float r = 1.0f;                                       // equal substeps
        const float limit = kMaxExtrapolationCells * h / (dt * 0.5f * r);  // m/s
        Tracers& t = ab->mutableTracers();
        const Vec3 x1 = t.position[1];
        const Vec3 prev0 = t.velocity[0] + Vec3{5.0f * limit, 0.0f, 0.0f};
        const Vec3 prev1 = t.velocity[1] + Vec3{0.0f, 0.2f * limit, 0.0f};
        t.velocity = {prev0, prev1};
        mid->mutableTracers() = ab->tracers();
        mid->mutableVortons() = ab->vortons();
        ab->advance(dt);
        mid->advance(dt);
        const Vec3 un0 = ab->tracers().velocity[0], un1 = ab->tracers().velocity[1];
        QVERIFY2(length(un0 - prev0) > limit, "tracer 0 must lie beyond the guard");
        QVERIFY2(length(un1 - prev1) < limit, "tracer 1 must lie within the guard");
        // Tracer 0: the midpoint step, bit for bit.
        QCOMPARE(ab->tracers().position[0].x, mid->tracers().position[0].x);
        QCOMPARE(ab->tracers().position[0].y, mid->tracers().position[0].y);
        QCOMPARE(ab->tracers().position[0].z, mid->tracers().position[0].z);
        // Tracer 1: x + dt ((1 + r/2) u_n - (r/2) u_(n-1)), to float rounding of the terms.
        const Vec3 want = x1 + (un1 * (1.0f + 0.5f * r) - prev1 * (0.5f * r)) * dt;
        QVERIFY2(length(ab->tracers().position[1] - want) < 1e-6f * (1.0f + length(x1)), "tracer 1 must extrapolate");
        QVERIFY2(length(mid->tracers().position[1] - want) > 1e-5f, "the two schemes must differ for tracer 1");
    }
};

QTEST_APPLESS_MAIN(Advection)
#include "test_advection.moc"
