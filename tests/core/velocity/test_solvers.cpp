// Solver agreement: treecode and Poisson against direct summation, multigrid convergence,
// the velocity gradient.
#include <QtTest/QtTest>

#include <cmath>
#include <cstring>
#include <vector>

#include "pyrograph/core/errors.h"
#include "pyrograph/core/velocity.h"
#include "vorton_sets.h"

using namespace pyro;

namespace {

std::vector<Vec3> evaluate(VelocityMethod m, KernelKind k, float theta, const pyrotest::VortonSet& set,
                           const std::vector<Vec3>& points, int gridResolution = 32) {
    VelocitySettings s;
    s.method = m;
    s.kernel = k;
    s.theta = theta;
    s.gridResolution = gridResolution;
    auto solver = makeVelocitySolver(s);
    solver->update(set.source());
    std::vector<Vec3> u(points.size());
    solver->velocityAt(points, u);
    return u;
}

}  // namespace

class SolverTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // Barnes-Hut with monopole, dipole and quadrupole terms: the truncation error falls as
    // theta^3 or faster, so halving theta must reduce it. Fields: a smooth solenoidal random
    // vorticity blob and a thin vortex ring (coherent fields, as a simulation makes).
    void theTreecodeMatchesDirectSummation_data() {
        QTest::addColumn<int>("kernel");
        QTest::addColumn<int>("field");
        for (int k = 0; k < 3; ++k) {
            const char* kn[] = {"Gaussian", "WL", "top-hat"};
            QTest::newRow(qPrintable(QString("%1 smooth blob").arg(kn[k]))) << k << 0;
            QTest::newRow(qPrintable(QString("%1 ring").arg(kn[k]))) << k << 1;
        }
    }
    void theTreecodeMatchesDirectSummation() {
        QFETCH(int, kernel);
        QFETCH(int, field);
        const int n = pyrotest::smallSizes() ? 1024 : 4096;
        const pyrotest::VortonSet set =
            field == 0 ? pyrotest::smoothBlob(n, 11) : pyrotest::ring(n, 0.5f, 0.5f / 20.0f, 0.2f);
        const KernelKind k = KernelKind(kernel);
        const auto direct = evaluate(VelocityMethod::Direct, k, 0, set, set.position);
        const double e50 = pyrotest::relativeL2(evaluate(VelocityMethod::Treecode, k, 0.5f, set, set.position), direct);
        const double e25 = pyrotest::relativeL2(evaluate(VelocityMethod::Treecode, k, 0.25f, set, set.position), direct);
        qInfo("relative L2 error: theta 0.5 -> %.3g, theta 0.25 -> %.3g", e50, e25);
        QVERIFY2(e50 <= 0.01, qPrintable(QString("theta=0.5: %1").arg(e50)));
        QVERIFY2(e25 < e50, qPrintable(QString("theta=0.25: %1 not below %2").arg(e25).arg(e50)));
        // theta = 0 opens every cluster: the treecode is then direct summation.
        const double e0 = pyrotest::relativeL2(evaluate(VelocityMethod::Treecode, k, 0.0f, set, set.position), direct);
        QVERIFY2(e0 < 1e-5, qPrintable(QString("theta=0: %1").arg(e0)));
    }

    // Away from the vortons (beyond every core) the treecode also matches on a grid of points.
    void theTreecodeFillsAGridLikeDirectSummation() {
        const pyrotest::VortonSet set = pyrotest::smoothBlob(pyrotest::smallSizes() ? 512 : 2048, 5);
        VelocitySettings s;
        auto tree = makeVelocitySolver(s);
        s.method = VelocityMethod::Direct;
        auto direct = makeVelocitySolver(s);
        tree->update(set.source());
        direct->update(set.source());
        Box box;
        for (const Vec3& p : set.position) box.include(p);
        const GridShape shape = GridShape::spanning(box, 16);
        UniformGrid<Vec3> a, b;
        tree->fillGrid(shape, a);
        direct->fillGrid(shape, b);
        QCOMPARE(a.size(), shape.pointCount());
        QVERIFY(pyrotest::relativeL2(a.values(), b.values()) <= 0.01);
        // fillGrid is velocityAt at the grid points.
        std::vector<Vec3> u(1);
        const Vec3 p = shape.position(3, 4, 5);
        direct->velocityAt(std::span<const Vec3>(&p, 1), u);
        QCOMPARE(b.at(3, 4, 5), u[0]);
    }

    // The grid fill samples far nodes that are at least a / (kBlockAngle theta) from a 4x4x4
    // block of half-width a (5a at theta 0.5) at the block's 3x3x3 lattice and interpolates
    // them (tensor quadratic), which by the bound in treecode.cpp errs by at most
    // 4.4 (a/d)^3 <= 3.5% of those nodes' own contribution at theta 0.5, itself a small part of
    // the velocity there, and shrinks as theta^3, as the multipole truncation does.
    // On a grid reaching well beyond the vortons (where most nodes are far and separated),
    // the fill must match direct summation as closely as the treecode's per-point sums
    // (velocityAt, no interpolation) do, to within 10% of their error, at theta 0.5 and 0.25.
    void theGridFillsInterpolatedFarFieldKeepsTheTreecodesAccuracy() {
        const pyrotest::VortonSet set = pyrotest::smoothBlob(pyrotest::smallSizes() ? 1024 : 4096, 17);
        Box box;
        for (const Vec3& p : set.position) box.include(p);
        box.inflate(0.5f);  // m, a ball of radius 1 m: grid points out to 1.5 m from the centre
        const GridShape shape = GridShape::spanning(box, 32);
        std::vector<Vec3> points(shape.pointCount());
        for (int k = 0; k < shape.nz; ++k)
            for (int j = 0; j < shape.ny; ++j)
                for (int i = 0; i < shape.nx; ++i) points[shape.index(i, j, k)] = shape.position(i, j, k);
        VelocitySettings s;
        s.method = VelocityMethod::Direct;
        auto direct = makeVelocitySolver(s);
        direct->update(set.source());
        UniformGrid<Vec3> exact;
        direct->fillGrid(shape, exact);
        for (float theta : {0.5f, 0.25f}) {
            s.method = VelocityMethod::Treecode;
            s.theta = theta;
            auto tree = makeVelocitySolver(s);
            tree->update(set.source());
            UniformGrid<Vec3> filled;
            tree->fillGrid(shape, filled);
            std::vector<Vec3> perPoint(points.size());
            tree->velocityAt(points, perPoint);
            const double eFill = pyrotest::relativeL2(filled.values(), exact.values());
            const double ePoints = pyrotest::relativeL2(perPoint, exact.values());
            qInfo("theta %.2f, relative L2 vs direct: grid fill %.3g, per-point treecode %.3g", theta, eFill, ePoints);
            QVERIFY2(eFill <= 1.1 * ePoints,
                     qPrintable(QString("theta %1: fill %2 vs per-point %3").arg(theta).arg(eFill).arg(ePoints)));
        }
    }

    // Filling only some points computes exactly what a whole fill computes there, for every
    // solver, and leaves the other points as they were; a grid or mask of the wrong size is
    // refused.
    void aPartialFillComputesTheWholeFillsValuesAtTheWantedPoints() {
        const pyrotest::VortonSet set = pyrotest::smoothBlob(pyrotest::smallSizes() ? 512 : 2048, 9);
        Box box;
        for (const Vec3& p : set.position) box.include(p);
        const GridShape shape = GridShape::spanning(box, 18);
        std::vector<std::uint8_t> wanted(shape.pointCount(), 0);
        for (int k = 0; k < shape.nz; ++k)  // a ball of points and a sprinkle of single ones
            for (int j = 0; j < shape.ny; ++j)
                for (int i = 0; i < shape.nx; ++i) {
                    const int di = i - shape.nx / 3, dj = j - shape.ny / 2, dk = k - shape.nz / 2;
                    wanted[shape.index(i, j, k)] = di * di + dj * dj + dk * dk < 16 || (i * 7 + j * 3 + k) % 29 == 0;
                }
        for (VelocityMethod m : {VelocityMethod::Treecode, VelocityMethod::Direct, VelocityMethod::Poisson}) {
            VelocitySettings s;
            s.method = m;
            auto solver = makeVelocitySolver(s);
            solver->update(set.source());
            UniformGrid<Vec3> whole, part;
            solver->fillGrid(shape, whole);
            const Vec3 marker{1e9f, -2e9f, 3e9f};
            part.reset(shape, marker);
            solver->fillGridPoints(shape, wanted, part);
            std::size_t same = 0, untouched = 0, asked = 0;
            for (std::size_t i = 0; i < wanted.size(); ++i) {
                if (wanted[i]) {
                    ++asked;
                    same += std::memcmp(&part.values()[i], &whole.values()[i], sizeof(Vec3)) == 0;
                } else {
                    untouched += part.values()[i] == marker;
                }
            }
            QVERIFY(asked > 0 && asked < wanted.size());
            QVERIFY2(same == asked, qPrintable(QString("%1: %2 of %3 wanted points differ from the whole fill")
                                                   .arg(solver->name()).arg(asked - same).arg(asked)));
            // The Poisson solver may compute more than it was asked for; the others may not.
            if (m != VelocityMethod::Poisson) QCOMPARE(untouched, wanted.size() - asked);
            std::vector<std::uint8_t> shortMask(wanted.size() - 1, 1);
            QVERIFY_THROWS_EXCEPTION(pyro::Error, solver->fillGridPoints(shape, shortMask, part));
            UniformGrid<Vec3> other;
            QVERIFY_THROWS_EXCEPTION(pyro::Error, solver->fillGridPoints(shape, wanted, other));
        }
    }

    // The Poisson route discretises lap(psi) = -omega with second-order differences and
    // splats each vorton with its kernel's smoothing, so it converges to direct summation as
    // h^2: doubling the resolution must cut the error at least threefold (4 in theory), and
    // at 64 cells across it must be within 3%.
    void thePoissonSolverMatchesDirectSummation() {
        const int n = pyrotest::smallSizes() ? 1024 : 4096;
        const pyrotest::VortonSet set = pyrotest::smoothBlob(n, 3, n == 1024 ? 0.12f : 0.08f);
        std::vector<Vec3> interior;  // well inside the blob, away from the grid boundary
        for (const Vec3& p : set.position)
            if (length(p) < 0.7f) interior.push_back(p);
        const auto direct = evaluate(VelocityMethod::Direct, KernelKind::Gaussian, 0, set, interior);
        const double e33 = pyrotest::relativeL2(
            evaluate(VelocityMethod::Poisson, KernelKind::Gaussian, 0.5f, set, interior, 33), direct);
        const double e65 = pyrotest::relativeL2(
            evaluate(VelocityMethod::Poisson, KernelKind::Gaussian, 0.5f, set, interior, 65), direct);
        qInfo("Poisson vs direct, relative L2: 33 points %.3g, 65 points %.3g", e33, e65);
        QVERIFY2(e65 <= 0.03, qPrintable(QString("65 points: %1").arg(e65)));
        QVERIFY2(e33 >= 3.0 * e65, qPrintable(QString("33 -> 65 points: %1 -> %2").arg(e33).arg(e65)));
        // Outside its grid the Poisson solver falls back on the treecode.
        const std::vector<Vec3> far{{5, 0, 0}, {0, -4, 3}};
        const auto pf = evaluate(VelocityMethod::Poisson, KernelKind::Gaussian, 0.5f, set, far, 33);
        const auto df = evaluate(VelocityMethod::Direct, KernelKind::Gaussian, 0, set, far);
        QVERIFY(pyrotest::relativeL2(pf, df) <= 0.01);
    }

    // On the eigenfunction psi = sin(pi x) sin(pi y) sin(pi z) of the unit cube the 7-point
    // Laplacian's exact discrete solution is psi * 3 pi^2 / lambda_h, lambda_h =
    // (12/h^2) sin^2(pi h / 2). Red-black Gauss-Seidel V(2,2) cycles reduce the residual by
    // about 0.1 per cycle by two-grid analysis; each cycle must reduce it at least fivefold.
    void theMultigridResidualFallsByAFactorPerVCycle() {
        const int cells = pyrotest::smallSizes() ? 16 : 32;
        GridShape s;
        s.nx = s.ny = s.nz = cells + 1;
        const float h = 1.0f / float(cells);
        s.spacing = {h, h, h};
        UniformGrid<Vec3> psi(s), omega(s);
        const double pi = M_PI;
        for (int k = 0; k < s.nz; ++k)
            for (int j = 0; j < s.ny; ++j)
                for (int i = 0; i < s.nx; ++i) {
                    const double e = std::sin(pi * i * h) * std::sin(pi * j * h) * std::sin(pi * k * h);
                    omega.at(i, j, k) = Vec3{1.0f, -2.0f, 0.5f} * float(3.0 * pi * pi * e);
                }
        const MultigridReport r = solvePoissonMultigrid(psi, omega, 12, 1e-6);
        QString line;
        for (double v : r.residualNorm) line += QString(" %1").arg(v, 0, 'g', 3);
        qInfo("levels %d, residual per cycle:%s", r.levels, qPrintable(line));
        QVERIFY(r.levels >= 3);
        QVERIFY(r.cycles() >= 3);
        for (int c = 1; c <= r.cycles(); ++c) {
            const double factor = r.residualNorm[std::size_t(c)] / r.residualNorm[std::size_t(c - 1)];
            // Float round-off in the 7-point sum (~1e-7 of 6 psi / h^2 per point) floors the
            // residual near 1e-5 of its start: below 1e-4 it is not expected to fall further.
            if (r.residualNorm[std::size_t(c - 1)] < 1e-4 * r.residualNorm[0]) break;
            QVERIFY2(factor <= 0.2, qPrintable(QString("cycle %1: factor %2").arg(c).arg(factor)));
        }
        const double lambdaH = 12.0 / (double(h) * h) * std::pow(std::sin(pi * h / 2.0), 2);
        const double scale = 3.0 * pi * pi / lambdaH;
        double maxErr = 0.0;
        for (int k = 0; k < s.nz; ++k)
            for (int j = 0; j < s.ny; ++j)
                for (int i = 0; i < s.nx; ++i) {
                    const double e = std::sin(pi * i * h) * std::sin(pi * j * h) * std::sin(pi * k * h) * scale;
                    maxErr = std::max(maxErr, std::abs(psi.at(i, j, k).y - (-2.0 * e)));
                }
        QVERIFY2(maxErr <= 1e-4 * 2.0, qPrintable(QString("max error %1").arg(maxErr)));
    }

    // Central differences (and one-sided ones at the boundary) are exact for a linear field.
    void theVelocityGradientOfALinearFieldIsExact() {
        GridShape s;
        s.nx = 5; s.ny = 4; s.nz = 6;
        s.origin = {-1, 0.5f, 2};
        s.spacing = {0.25f, 0.5f, 0.2f};
        Mat3 a;
        const float vals[3][3] = {{0.5f, -1.0f, 2.0f}, {3.0f, 0.25f, -0.75f}, {-2.0f, 1.5f, 1.0f}};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) a.m[i][j] = vals[i][j];
        UniformGrid<Vec3> u(s);
        for (int k = 0; k < s.nz; ++k)
            for (int j = 0; j < s.ny; ++j)
                for (int i = 0; i < s.nx; ++i) u.at(i, j, k) = a * s.position(i, j, k) + Vec3{1, 2, 3};
        UniformGrid<Mat3> g;
        velocityGradient(u, g);
        QCOMPARE(g.size(), s.pointCount());
        for (const Mat3& m : g.values())
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) QVERIFY(std::abs(m.m[i][j] - a.m[i][j]) <= 1e-4f * 4.0f);
        // The gradient grid can be sampled like any other.
        const Mat3 sm = g.sample(Vec3{-0.6f, 1.1f, 2.5f});
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) QVERIFY(std::abs(sm.m[i][j] - a.m[i][j]) <= 1e-3f);
    }

    void badInputIsRefusedOrIgnored() {
        VelocitySettings s;
        s.theta = -1.0f;
        QVERIFY_THROWS_EXCEPTION(InvalidDescriptionError, makeVelocitySolver(s));
        s.theta = 0.5f;
        s.gridResolution = 3;
        QVERIFY_THROWS_EXCEPTION(InvalidDescriptionError, makeVelocitySolver(s));
        s.gridResolution = 32;
        // Spans of different lengths are misuse.
        pyrotest::VortonSet set = pyrotest::smoothBlob(64, 1);
        set.radius.pop_back();
        for (VelocityMethod m : {VelocityMethod::Direct, VelocityMethod::Treecode, VelocityMethod::Poisson}) {
            s.method = m;
            auto solver = makeVelocitySolver(s);
            QVERIFY_THROWS_EXCEPTION(Error, solver->update(set.source()));
        }
        // Non-finite vortons are ignored; no vortons give zero velocity.
        pyrotest::VortonSet good = pyrotest::smoothBlob(64, 1);
        pyrotest::VortonSet bad = good;
        bad.add(Vec3{NAN, 0, 0}, Vec3{1, 1, 1}, 0.1f, 1e-3f);
        bad.add(Vec3{0, 0, 0}, Vec3{INFINITY, 1, 1}, 0.1f, 1e-3f);
        const std::vector<Vec3> pts{{0.1f, 0.2f, 0.3f}, {2, 0, 0}};
        for (VelocityMethod m : {VelocityMethod::Direct, VelocityMethod::Treecode, VelocityMethod::Poisson}) {
            const auto a = evaluate(m, KernelKind::Gaussian, 0.5f, good, pts);
            const auto b = evaluate(m, KernelKind::Gaussian, 0.5f, bad, pts);
            QCOMPARE(a, b);
            const auto z = evaluate(m, KernelKind::Gaussian, 0.5f, pyrotest::VortonSet{}, pts);
            QCOMPARE(z[0], Vec3{});
        }
        // Many points (the treecode then sorts them into runs sharing a walk): a non-finite
        // point among them is set aside, and every other point keeps the treecode's accuracy.
        std::vector<Vec3> many(good.position.begin(), good.position.end());
        while (many.size() < 400) many.push_back(many[many.size() % 64] * 1.5f);
        many[17] = Vec3{NAN, 0, 0};
        auto tree = evaluate(VelocityMethod::Treecode, KernelKind::Gaussian, 0.5f, good, many);
        auto direct = evaluate(VelocityMethod::Direct, KernelKind::Gaussian, 0.5f, good, many);
        tree.erase(tree.begin() + 17);
        direct.erase(direct.begin() + 17);
        const double err = pyrotest::relativeL2(tree, direct);
        QVERIFY2(err <= 0.01, qPrintable(QString("relative L2 error %1 with a NaN point among them").arg(err)));
    }
};

QTEST_APPLESS_MAIN(SolverTest)
#include "test_solvers.moc"
