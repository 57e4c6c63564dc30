// Body forces: an incompressible fluid feels only a force's curl, so the forces stage adds
// dt * curl f to every vorton's vorticity. These laws check the closed-form curls against the
// forces themselves, the field statistics the descriptions promise, and the flow they make.
#include <QtTest>

#include <cmath>
#include <random>

#include "common/lanes_sincos.h"
#include "pyrograph/core/forces.h"
#include "sim_test_util.h"

using namespace pyro;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The curl of `f` by central differences of step h (double precision on float samples).
template <class F>
Vec3 numericalCurl(F&& f, Vec3 x, float h) {
    auto d = [&](int axis, int comp) {
        Vec3 a = x, b = x;
        a[axis] += h;
        b[axis] -= h;
        return (double(f(a)[comp]) - double(f(b)[comp])) / (2.0 * double(h));
    };
    return {float(d(1, 2) - d(2, 1)), float(d(2, 0) - d(0, 2)), float(d(0, 1) - d(1, 0))};
}

template <class F>
double numericalDivergence(F&& f, Vec3 x, float h, double& gradientScale) {
    double div = 0.0;
    gradientScale = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            Vec3 a = x, b = x;
            a[j] += h;
            b[j] -= h;
            const double g = (double(f(a)[i]) - double(f(b)[i])) / (2.0 * double(h));
            gradientScale += std::fabs(g);
            if (i == j) div += g;
        }
    return div;
}

TurbulenceDesc stir() {
    TurbulenceDesc t;
    t.center = {0.2f, 0.5f, -0.1f};
    t.radius = 1.5f;
    t.amplitude = 4.0f;
    t.scale = 0.6f;
    t.speed = 2.0f;
    t.seed = 7;
    return t;
}

VortexForceDesc whirl() {
    VortexForceDesc v;
    v.center = {0.1f, 1.0f, 0.0f};
    v.axis = {0.2f, 1.0f, 0.1f};  // normalised by the field
    v.radius = 0.4f;
    v.height = 2.0f;
    v.strength = 3.0f;
    return v;
}

}  // namespace

class Forces : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // curl f by central differences (step h, truncation error O(h^2 |f'''|)) must match the
    // closed form within 0.5% of the field's typical curl, inside and outside the regions,
    // across the envelopes' easing (the vortex's curl jumps at its core radius: points within
    // 2h of it are left out).
    void theStagesCurlsAreTheCurlsOfTheForces() {
        const VortexForceField vortex(whirl());
        const TurbulenceField turbulence(stir(), 42);
        const double t = 0.37;
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> u(-2.0f, 2.0f);
        const float h = 1.0e-3f;
        const Vec3 axis = normalized(whirl().axis);
        double worstVortex = 0.0, worstTurbulence = 0.0;
        int checked = 0;
        for (int i = 0; i < 4000; ++i) {
            const Vec3 x{u(rng), u(rng) + 1.0f, u(rng)};
            const Vec3 d = x - whirl().center;
            const float rho = length(d - axis * dot(d, axis));
            if (std::fabs(rho - whirl().radius) > 2.0f * h) {
                const Vec3 e = vortex.curl(x) - numericalCurl([&](Vec3 p) { return vortex.force(p); }, x, h);
                worstVortex = std::max(worstVortex, double(length(e)));
                ++checked;
            }
            const Vec3 e = turbulence.curl(x, t) - numericalCurl([&](Vec3 p) { return turbulence.force(p, t); }, x, h);
            worstTurbulence = std::max(worstTurbulence, double(length(e)));
        }
        const double vortexScale = 2.0 * whirl().strength;                    // the core's curl
        const double turbulenceScale = stir().amplitude * 2.0 * kPi / stir().scale;  // the RMS curl
        qInfo("worst |closed form - differences|: vortex %.2e (of %.1f), turbulence %.2e (of %.1f), %d vortex points",
              worstVortex, vortexScale, worstTurbulence, turbulenceScale, checked);
        QVERIFY(checked > 3000);
        QVERIFY2(worstVortex < 5e-3 * vortexScale, "the vortex's curl is not the curl of its force");
        QVERIFY2(worstTurbulence < 5e-3 * turbulenceScale, "the turbulence's curl is not the curl of its force");
    }

    // The turbulence's eight waves take their sines and cosines eight at a time from polynomials
    // (lanes8::sinCos): within 2e-7 of the library's (in double precision) over +-1e4 rad, the
    // range it clamps phases to (1,600 wavelengths from the turbulence's centre).
    void theWavesSinesAndCosinesMatchTheLibrarys() {
        std::mt19937 rng(3);
        double worst = 0.0;
        for (double range : {4.0, 100.0, 1.0e3, 1.0e4}) {
            std::uniform_real_distribution<float> u(-float(range), float(range));
            for (int i = 0; i < 20000; ++i) {
                lanes8::F8 x;
                for (int l = 0; l < 8; ++l) x[l] = u(rng);
                lanes8::F8 s, c;
                lanes8::sinCos(x, s, c);
                for (int l = 0; l < 8; ++l) {
                    worst = std::max(worst, std::fabs(double(s[l]) - std::sin(double(x[l]))));
                    worst = std::max(worst, std::fabs(double(c[l]) - std::cos(double(x[l]))));
                }
            }
        }
        qInfo("worst |error| of sin and cos over +-1e4 rad: %.2e", worst);
        QVERIFY2(worst < 2e-7, "the polynomial sine or cosine is off");
    }

    // The divergence of a curl is zero: the vorticity the forces add has no sources, so vortex
    // lines neither start nor end in the fluid. Checked by differences (step 1 mm) against the
    // largest gradient of each field's curl over the same points (0.5%).
    void theVorticityTheForcesAddHasNoDivergence() {
        const VortexForceField vortex(whirl());
        const TurbulenceField turbulence(stir(), 42);
        std::mt19937 rng(9);
        std::uniform_real_distribution<float> u(-1.5f, 1.5f);
        const Vec3 axis = normalized(whirl().axis);
        double worstT = 0.0, scaleT = 0.0, worstV = 0.0, scaleV = 0.0;
        for (int i = 0; i < 2000; ++i) {
            const Vec3 x{u(rng), u(rng) + 1.0f, u(rng)};
            double scale = 0.0;
            const double div = numericalDivergence([&](Vec3 p) { return turbulence.curl(p, 1.1); }, x, 1.0e-3f, scale);
            worstT = std::max(worstT, std::fabs(div));
            scaleT = std::max(scaleT, scale);
            // The vortex's curl is smooth away from the core's edge, where it jumps.
            const Vec3 d = x - whirl().center;
            if (std::fabs(length(d - axis * dot(d, axis)) - whirl().radius) < 0.01f) continue;
            const double vdiv = numericalDivergence([&](Vec3 p) { return vortex.curl(p); }, x, 1.0e-3f, scale);
            worstV = std::max(worstV, std::fabs(vdiv));
            scaleV = std::max(scaleV, scale);
        }
        qInfo("worst |div|: turbulence %.2e of gradients up to %.3g, vortex %.2e of %.3g", worstT, scaleT, worstV, scaleV);
        QVERIFY2(scaleT > 0.0 && scaleV > 0.0, "no gradient was sampled");
        QVERIFY2(worstT < 5e-3 * scaleT, "the turbulence's vorticity has sources");
        QVERIFY2(worstV < 5e-3 * scaleV, "the vortex's vorticity has sources");
    }

    // Over a box many wavelengths wide, the squares of distinct travelling waves average out
    // and each wave's sin^2 averages 1/2, so RMS |f| = amplitude and RMS |curl f| =
    // amplitude * 2 pi / scale (|k x a| = |k| for a across k). 40,000 random points in a box 20
    // wavelengths wide: the sampling error is about 0.7%, the cross terms' residue about
    // 1 / (2 pi 20) each, so 5%.
    void turbulenceHasTheStatedRmsForceAndCurl() {
        for (std::uint32_t seed : {1u, 2u, 3u}) {
            TurbulenceDesc d = stir();
            d.radius = 0.0f;  // everywhere
            d.seed = seed;
            const TurbulenceField field(d, 0);
            std::mt19937 rng(seed);
            std::uniform_real_distribution<float> u(-10.0f * d.scale, 10.0f * d.scale);
            double f2 = 0.0, c2 = 0.0;
            const int n = 40000;
            for (int i = 0; i < n; ++i) {
                const Vec3 x{u(rng), u(rng), u(rng)};
                f2 += double(lengthSquared(field.force(x, 0.8)));
                c2 += double(lengthSquared(field.curl(x, 0.8)));
            }
            const double fr = std::sqrt(f2 / n) / d.amplitude;
            const double cr = std::sqrt(c2 / n) / (d.amplitude * 2.0 * kPi / d.scale);
            qInfo("seed %u: RMS force %.4f x amplitude, RMS curl %.4f x amplitude 2 pi / scale", seed, fr, cr);
            QVERIFY2(std::fabs(fr - 1.0) < 0.05, "the RMS force is not the amplitude");
            QVERIFY2(std::fabs(cr - 1.0) < 0.05, "the RMS curl is not amplitude 2 pi / scale");
        }
    }

    // The stage itself: in one substep of dt, a vorton in the vortex's core at mid-height gains
    // 2 alpha dt along the axis (the curl of a solid-body swirl), one outside the core gains
    // nothing (the line-vortex profile there is irrotational), and one beyond the column's
    // height gains nothing; a turbulence region leaves a vorton outside its radius alone.
    void aVortonInAVortexCoreGainsTwiceTheAngularAccelerationAsVorticity() {
        SimulationDesc d = simtest::onlyStages({StageId::Forces});
        VortexForceDesc v;
        v.center = {0, 0, 0};
        v.axis = {0, 0, 2};
        v.radius = 0.5f;
        v.height = 4.0f;
        v.strength = 6.0f;
        d.vortexForces = {v};
        TurbulenceDesc t = stir();
        t.center = {10, 0, 0};
        t.radius = 1.0f;
        d.turbulences = {t};
        Simulation sim(d);
        Vortons& vs = sim.mutableVortons();
        const std::vector<Vec3> at = {{0.1f, 0.2f, 0.3f}, {0.0f, 0.0f, -0.9f}, {0.9f, 0.3f, 0.0f}, {0.1f, 0.1f, 2.5f}};
        vs.resize(at.size());
        for (std::size_t i = 0; i < at.size(); ++i) {
            vs.position[i] = at[i];
            vs.vorticity[i] = {0.5f, -0.25f, 1.0f};
            vs.radius[i] = 0.05f;
            vs.volume[i] = 1e-3f;
            vs.temperature[i] = d.fluid.ambientTemperature;
        }
        sim.step();
        const float dt = d.solver.timeStep;  // one substep: nothing moves
        const Vec3 w0{0.5f, -0.25f, 1.0f};
        const Vec3 gain{0, 0, 2.0f * v.strength * dt};
        auto near = [](Vec3 a, Vec3 b) { return length(a - b) < 1e-5f; };
        QVERIFY2(near(sim.vortons().vorticity[0], w0 + gain), "the core did not gain 2 alpha dt");
        QVERIFY2(near(sim.vortons().vorticity[1], w0 + gain), "the core did not gain 2 alpha dt (below the centre)");
        QVERIFY2(near(sim.vortons().vorticity[2], w0), "the irrotational outside gained vorticity");
        QVERIFY2(near(sim.vortons().vorticity[3], w0), "the fluid beyond the column's height gained vorticity");
    }

    // Biot-Savart over a ball of uniform vorticity omega gives u = omega x x / 3 inside it (the
    // ball's Newtonian potential is (3a^2 - r^2)/6), a solid-body spin at omega/3. A ball of
    // still fluid inside a vortex force's core gains omega = 2 alpha t, so the solver's own
    // velocities must spin the ball's inner half at a third of the vorticity the vortons hold
    // (within 10%: the vortons sample the ball, and their cores blur its surface).
    void aBallOfStillFluidInAVortexCoreSpinsAtAThirdOfItsVorticity() {
        SimulationDesc d;
        d.fluid.gravity = {0, 0, 0};
        InitialShapeDesc ball;
        ball.kind = InitialShapeKind::Noise;
        ball.strength = 0.0f;  // still fluid
        ball.radius = 0.4f;
        ball.vortons = simtest::reducedSize() ? 1500 : 3000;
        ball.tracers = 0;
        d.initialShapes = {ball};
        VortexForceDesc v;  // about the vertical (y) axis through the origin
        v.radius = 1.0f;    // the whole ball is in the core
        v.strength = 3.0f;
        d.vortexForces = {v};
        d.solver.maxVortons = 10000;
        d.stages = {StageId::Velocity, StageId::Stretch, StageId::Forces, StageId::Advect};
        Simulation sim(d);
        for (int i = 0; i < 20; ++i) sim.step();
        const Vortons& vs = sim.vortons();
        const float dt = d.solver.timeStep;
        double wz = 0.0, spin = 0.0, rho2 = 0.0;
        int inner = 0;
        for (std::size_t p = 0; p < vs.size(); ++p) {
            wz += vs.vorticity[p].y;
            const Vec3 x = vs.position[p];
            if (length(x) > 0.5f * ball.radius) continue;
            spin += double(x.z) * vs.velocity[p].x - double(x.x) * vs.velocity[p].z;  // (x cross u).y
            rho2 += double(x.x) * x.x + double(x.z) * x.z;
            ++inner;
        }
        wz /= double(vs.size());
        // The velocities were computed before the last substep's force: a step's increment less.
        const double wAtVelocity = wz - 2.0 * v.strength * dt;
        const double omega = spin / rho2;
        qInfo("vorticity %.4f (2 alpha t = %.4f), spin of the inner %d vortons %.4f rad/s, a third of the vorticity %.4f",
              wz, 2.0 * v.strength * 20 * dt, inner, omega, wAtVelocity / 3.0);
        QVERIFY(inner > 50);
        QVERIFY2(std::fabs(wz - 2.0 * v.strength * 20 * dt) < 0.02 * wz, "the vortons did not gain 2 alpha t");
        QVERIFY2(std::fabs(omega - wAtVelocity / 3.0) < 0.1 * wAtVelocity / 3.0, "the ball does not spin at omega/3");
    }
};

QTEST_GUILESS_MAIN(Forces)
#include "test_forces.moc"
