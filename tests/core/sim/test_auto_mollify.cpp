// Auto-mollification (SolverSettings::autoMollify, Gourlay part 12): the velocity solve gives
// each vorton a core of at least a fraction of a grid cell.
//
// Laws:
//  - The stage solves with exactly the raised cores, max(sigma, f h), and with f = 0 with the
//    vortons' own (the grid is the direct solver's fill for those radii).
//  - A lone vorton induces no velocity at its own centre; what the grid hands back there is the
//    trilinear interpolation error, bounded by (1/8) sum_i h^2 max|d^2 u / dx_i^2| over the
//    cell. Mollified to half a cell, that bound holds for the sampled self-velocity, and it is
//    below what the unmollified vorton (a sixth of a cell) pushes itself with.
//  - Mollifying changes the flow only inside the wider cores: u_i = K(r / sigma) u_i,singular
//    with K rising monotonically to 1, so at every point |u_mollified - u| is at most
//    sum_i (1 - K(r_i / sigma_eff,i)) |alpha_i| / (4 pi r_i^2), which is 1e-5 of the singular
//    velocity five cores away. The strengths alpha = omega V, hence circulation, are the same.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <random>

#include "pyrograph/core/velocity.h"
#include "sim_test_util.h"

using namespace pyro;

namespace {

constexpr float kFourPi = 12.5663706144f;

// A blob of vortons with random vorticity, core radii from 0.02 to 0.3 m: some below half a
// cell of the grid the stage builds over them, some above.
void addBlob(Vortons& v, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.02f, 0.3f);
    for (int i = 0; i < n; ++i)
        simtest::addVorton(v, {u(rng), 0.5f * u(rng), u(rng)}, 0.004f, r(rng), 300.0f,
                           {5 * u(rng), 5 * u(rng), 5 * u(rng)});
}

// The velocity grid the velocity stage computes for the blob, direct summation, with
// auto-mollification f.
UniformGrid<Vec3> stageGrid(float f, const Vortons& blob, Vortons* out = nullptr) {
    SimulationDesc d = simtest::onlyStages({StageId::Velocity});
    d.solver.velocityMethod = VelocityMethod::Direct;
    d.solver.autoMollify = f;
    Simulation sim(d);
    sim.mutableVortons() = blob;
    sim.step();
    if (out) *out = sim.vortons();
    return sim.velocityGrid();
}

float largestSpacing(const GridShape& s) { return std::max({s.spacing.x, s.spacing.y, s.spacing.z}); }

// The trilinear interpolation error bound over the cell with corner c and spacing h, for the
// velocity of one vorton (alpha, sigma) at x0: per component (1/8) sum_i h^2 max|d_ii u_c|,
// the maxima taken on an 11^3 lattice over the cell by central differences.
float interpolationBound(Vec3 c, float h, Vec3 x0, Vec3 alpha, float sigma) {
    const float delta = h / 64.0f;
    float maxD2[3][3] = {};  // [axis][component]
    for (int a = 0; a <= 10; ++a)
        for (int b = 0; b <= 10; ++b)
            for (int e = 0; e <= 10; ++e) {
                const Vec3 p = c + Vec3{float(a), float(b), float(e)} * (h / 10.0f);
                const Vec3 u0 = kernelVelocity(KernelKind::Gaussian, p - x0, alpha, sigma);
                for (int axis = 0; axis < 3; ++axis) {
                    Vec3 step{};
                    (axis == 0 ? step.x : axis == 1 ? step.y : step.z) = delta;
                    const Vec3 d2 = (kernelVelocity(KernelKind::Gaussian, p + step - x0, alpha, sigma) - u0 * 2.0f +
                                     kernelVelocity(KernelKind::Gaussian, p - step - x0, alpha, sigma)) /
                                    (delta * delta);
                    const float comp[3] = {std::fabs(d2.x), std::fabs(d2.y), std::fabs(d2.z)};
                    for (int k = 0; k < 3; ++k) maxD2[axis][k] = std::max(maxD2[axis][k], comp[k]);
                }
            }
    float sum2 = 0;
    for (int k = 0; k < 3; ++k) {
        const float e = h * h / 8.0f * (maxD2[0][k] + maxD2[1][k] + maxD2[2][k]);
        sum2 += e * e;
    }
    // 10% for the lattice missing the true maxima between its points.
    return 1.1f * std::sqrt(sum2);
}

}  // namespace

class AutoMollify : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void theVelocityStageSolvesWithTheCoresRaisedToTheFractionOfACell() {
        Vortons blob;
        addBlob(blob, 40, 7);
        for (float f : {0.0f, 0.5f, 1.5f}) {
            Vortons v;
            const UniformGrid<Vec3> grid = stageGrid(f, blob, &v);
            const float floor = f * largestSpacing(grid.shape());
            std::vector<float> radius(v.radius);
            int raised = 0;
            for (float& r : radius)
                if (r < floor) {
                    r = floor;
                    ++raised;
                }
            if (f == 0.5f) QVERIFY2(raised > 0 && raised < int(radius.size()), "the blob should straddle the floor");
            if (f == 0.0f) QCOMPARE(raised, 0);
            VelocitySettings s;
            s.method = VelocityMethod::Direct;
            auto direct = makeVelocitySolver(s);
            direct->update({v.position, v.vorticity, radius, v.volume});
            UniformGrid<Vec3> expected;
            direct->fillGrid(grid.shape(), expected);
            double worst = 0, scale = 0;
            for (std::size_t i = 0; i < grid.size(); ++i) {
                worst = std::max(worst, double(length(grid.data()[i] - expected.data()[i])));
                scale = std::max(scale, double(length(expected.data()[i])));
            }
            QVERIFY2(worst <= 1e-6 * scale, qPrintable(QString("f = %1: grid differs by %2 of %3").arg(f).arg(worst).arg(scale)));
        }
        // The strengths the flow carries are the vortons' own: the stage changed no vorton.
        Vortons after;
        stageGrid(0.5f, blob, &after);
        QVERIFY(after.vorticity == blob.vorticity && after.volume == blob.volume && after.radius == blob.radius);
    }

    void aMollifiedLoneVortonPushesItselfOnlyByTheInterpolationError() {
        // A vorton of core h/6 (the campfire's at 4096 vortons: 0.034 m in 0.2 m cells) at 20
        // random places in a cell, velocity computed on the grid and sampled back at it.
        const float h = 0.2f, sigma = h / 6.0f, f = 0.5f;
        VelocitySettings s;
        s.method = VelocityMethod::Direct;
        auto solver = makeVelocitySolver(s);
        GridShape shape;
        shape.origin = {-3 * h, -3 * h, -3 * h};
        shape.spacing = {h, h, h};
        shape.nx = shape.ny = shape.nz = 8;
        std::mt19937 rng(11);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        auto selfVelocity = [&](Vec3 x, Vec3 omega, float radius) {
            const float volume = 1e-3f;
            solver->update({std::span<const Vec3>(&x, 1), std::span<const Vec3>(&omega, 1),
                            std::span<const float>(&radius, 1), std::span<const float>(&volume, 1)});
            UniformGrid<Vec3> g;
            solver->fillGrid(shape, g);
            return length(g.sample(x));
        };
        double mollified2 = 0, bound2 = 0, own2 = 0;
        for (int t = 0; t < 20; ++t) {
            const Vec3 x{u(rng) * h, u(rng) * h, u(rng) * h};
            Vec3 omega{u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f};
            omega = omega / length(omega);
            const float sEff = std::max(sigma, f * h);
            const float self = selfVelocity(x, omega, sEff);
            const float bound = interpolationBound({0, 0, 0}, h, x, omega * 1e-3f, sEff);
            QVERIFY2(self <= bound, qPrintable(QString("placement %1: self-velocity %2 above the bound %3").arg(t).arg(self).arg(bound)));
            const float own = selfVelocity(x, omega, sigma);
            mollified2 += double(self) * self;
            bound2 += double(bound) * bound;
            own2 += double(own) * own;
        }
        qInfo("rms self-velocity: own core %.3g, mollified %.3g (interpolation bound %.3g) m/s", std::sqrt(own2 / 20),
              std::sqrt(mollified2 / 20), std::sqrt(bound2 / 20));
        // The bound is a real constraint: without mollification the vorton pushes itself harder.
        QVERIFY2(own2 > bound2, "the unmollified vorton should exceed the mollified bound");
    }

    void mollifyingChangesTheFlowOnlyInsideTheWiderCores() {
        Vortons blob;
        addBlob(blob, 40, 23);
        Vortons v;
        const UniformGrid<Vec3> own = stageGrid(0.0f, blob, &v);
        const UniformGrid<Vec3> wide = stageGrid(1.0f, blob);
        QVERIFY(own.shape().nx == wide.shape().nx && own.shape().ny == wide.shape().ny && own.shape().nz == wide.shape().nz);
        const float floor = 1.0f * largestSpacing(own.shape());
        const GridShape& sh = own.shape();
        int checked = 0, changed = 0;
        for (int k = 0; k < sh.nz; ++k)
            for (int j = 0; j < sh.ny; ++j)
                for (int i = 0; i < sh.nx; ++i) {
                    const Vec3 x = sh.position(i, j, k);
                    double bound = 0, singular = 0;
                    for (std::size_t p = 0; p < v.size(); ++p) {
                        const Vec3 r = x - v.position[p];
                        const double r2 = double(lengthSquared(r));
                        const float sEff = std::max(v.radius[p], floor);
                        const double law = double(length(v.vorticity[p])) * v.volume[p] / (kFourPi * r2);
                        bound += (1.0 - double(kernelFactor(KernelKind::Gaussian, float(std::sqrt(r2)) / sEff))) * law;
                        singular += law;
                    }
                    const double diff = double(length(wide.at(i, j, k) - own.at(i, j, k)));
                    // Float round-off of the two sums: a few ulps of the singular magnitudes.
                    const double slack = 1e-5 * singular;
                    QVERIFY2(diff <= bound + slack,
                             qPrintable(QString("point (%1,%2,%3): |du| %4 above the bound %5").arg(i).arg(j).arg(k).arg(diff).arg(bound)));
                    ++checked;
                    if (diff > slack) ++changed;
                }
        QVERIFY(checked > 100);
        QVERIFY2(changed > 0, "mollifying to a cell should change the flow inside the cores");
    }
};

QTEST_APPLESS_MAIN(AutoMollify)
#include "test_auto_mollify.moc"
