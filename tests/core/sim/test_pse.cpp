// Particle strength exchange diffuses at the rate the parameter says, at any resolution.
//
// Law: for dT/dt = kappa lap T, the heat-weighted variance of the temperature excess grows by
// exactly 2 kappa t along each axis, and total heat is conserved. PSE with the Degond-Mas-Gallic
// normalisation reproduces this on a lattice to the quadrature error of the kernel's second
// moment (~1e-3 at eps = h), so 2% is a strict tolerance; without the normalisation the
// effective diffusivity is off by a resolution-dependent factor.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "common/lanes_exp.h"
#include "pyrograph/core/parallel.h"
#include "sim/neighbors.h"  // core-internal: the neighbour search PSE and SPH sums stand on
#include "sim/state.h"      // core-internal: the stored PSE rows
#include "sim_test_util.h"

using namespace pyro;

namespace {

struct Moments {
    double heat = 0;
    double var[3] = {0, 0, 0};
};

Moments moments(const Vortons& v, float ambient) {
    Moments m;
    double mean[3] = {0, 0, 0};
    for (std::size_t i = 0; i < v.size(); ++i) {
        const double q = double(v.volume[i]) * (double(v.temperature[i]) - ambient);
        m.heat += q;
        for (int a = 0; a < 3; ++a) mean[a] += q * v.position[i][a];
    }
    for (int a = 0; a < 3; ++a) mean[a] /= m.heat;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const double q = double(v.volume[i]) * (double(v.temperature[i]) - ambient);
        for (int a = 0; a < 3; ++a) {
            const double d = v.position[i][a] - mean[a];
            m.var[a] += q * d * d;
        }
    }
    for (int a = 0; a < 3; ++a) m.var[a] /= m.heat;
    return m;
}

struct Run {
    Moments before, after;
    double time = 0;
};

// A Gaussian hot spot of width s0 on a cubic lattice of spacing h, diffused until its variance
// has doubled (2 kappa t = s0^2).
Run diffuseHotSpot(float h, float s0, float kappa, float halfWidth) {
    SimulationDesc d = simtest::onlyStages({StageId::Heat});
    d.fluid.thermalDiffusivity = kappa;
    d.fluid.ambientTemperature = 300.0f;
    d.solver.maxVortons = 1000000;
    Simulation sim(d);
    Vortons& v = sim.mutableVortons();
    const int m = int(std::ceil(halfWidth / h));
    for (int k = -m; k <= m; ++k)
        for (int j = -m; j <= m; ++j)
            for (int i = -m; i <= m; ++i) {
                const Vec3 x{h * i, h * j, h * k};
                const float T = 300.0f + 50.0f * std::exp(-lengthSquared(x) / (2 * s0 * s0));
                simtest::addVorton(v, x, h * h * h, h, T);
            }
    Run r;
    r.before = moments(sim.vortons(), 300.0f);
    const double total = double(s0) * s0 / (2.0 * kappa);
    const int steps = 20;
    for (int s = 0; s < steps; ++s) sim.advance(float(total / steps));
    r.time = sim.diagnostics().time;
    r.after = moments(sim.vortons(), 300.0f);
    return r;
}

// The two layouts the neighbour-search tests run on, as a bool column "spread": a compact
// cloud (dense cell table) and one with far-flung `what` (sparse table).
void addLayoutRows(const char* what) {
    QTest::addColumn<bool>("spread");
    QTest::newRow("compact cloud (dense table)") << false;
    QTest::newRow(qPrintable(QString("far-flung %1 (sparse table)").arg(what))) << true;
}

}  // namespace

class PseDiffusion : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void heatDiffusionGrowsTheVarianceBy2KappaTPerAxis() {
        const float h = 0.05f, s0 = 2 * h, kappa = 0.01f;
        const Run r = diffuseHotSpot(h, s0, kappa, simtest::reducedSize() ? 5.0f * s0 : 6.0f * s0);
        const double expected = 2.0 * kappa * r.time;
        for (int a = 0; a < 3; ++a) {
            const double grown = r.after.var[a] - r.before.var[a];
            qInfo("axis %d: variance grew %.6g m^2, 2 kappa t = %.6g m^2", a, grown, expected);
            QVERIFY2(std::fabs(grown - expected) <= 0.02 * expected, "variance growth differs from 2 kappa t by > 2%");
        }
    }

    void theKernelsExponentialIsWithinOneAndAHalfUlpOfExpOverTheCutoff() {
        // The neighbour rows evaluate exp(-r^2/eps^2) with lanesExpNeg (a loop of them becomes
        // SIMD code). Error bound, in ulps u of the result: e^x = 2^n (1 + r q(r)), and scaling by
        // 2^n is exact. For 1 + r q in [0.71, 1) (u = 2^-24) the last addition rounds by u/2, the
        // product r q (|r q| < 0.5) by at most u/4, the reduced argument r (|r| < 0.35) by u/4,
        // the inner Horner steps, each scaled by |r|, by about u/8 more, and the truncated series
        // (|r|^8/8! < 5e-9) by 0.08 u: 1.2 u in all (less above 1, where u is twice as coarse
        // relative to those roundings). So 1.5 ulp of e^x over the kernel's range [-kPseCutoff^2, 0].
        const float lo = -sim::kPseCutoff * sim::kPseCutoff;
        double worst = 0.0;
        float worstAt = 0.0f;
        auto check = [&](float x) {
            const double exact = std::exp(double(x));
            const float nearest = float(exact);
            const double ulp = double(std::nextafter(nearest, 2.0f)) - double(nearest);
            const double err = std::fabs(double(lanesExpNeg(x)) - exact) / ulp;
            if (err > worst) {
                worst = err;
                worstAt = x;
            }
        };
        const int samples = 2000000;
        for (int i = 0; i <= samples; ++i) check(lo * float(i) / float(samples));
        // Around each switch of the range reduction's integer, x = (k + 1/2) ln 2.
        for (int k = 0; k < 13; ++k) {
            float x = -float((k + 0.5) * 0.69314718055994531);
            for (int step = 0; step < 64; ++step, x = std::nextafter(x, 0.0f))
                if (x >= lo) check(x);
        }
        qInfo("largest error %.3f ulp, at x = %.7g", worst, double(worstAt));
        QVERIFY2(worst <= 1.5, "lanesExpNeg is more than 1.5 ulp from exp");
        QCOMPARE(lanesExpNeg(0.0f), 1.0f);
        QCOMPARE(lanesExpNeg(-0.0f), 1.0f);
        QVERIFY(lanesExpNeg(-200.0f) >= 0.0f && lanesExpNeg(-200.0f) < 1e-37f);  // clamped, not wrapped
    }

    void heatDiffusionConservesTotalHeat() {
        const float h = 0.05f, s0 = 2 * h;
        const Run r = diffuseHotSpot(h, s0, 0.01f, 5.0f * s0);
        const double rel = std::fabs(r.after.heat - r.before.heat) / r.before.heat;
        qInfo("relative change of total heat: %.3g", rel);
        // Float temperatures round each update at ~1e-7 T; the pair exchange itself is antisymmetric.
        QVERIFY(rel <= 1e-4);
    }

    void effectiveDiffusivityDoesNotDependOnResolution() {
        const float s0 = 0.1f, kappa = 0.01f;
        const float width = simtest::reducedSize() ? 4.5f * s0 : 5.5f * s0;
        double D[2];
        const float spacings[2] = {s0 / 2.0f, s0 / 3.0f};
        for (int i = 0; i < 2; ++i) {
            const Run r = diffuseHotSpot(spacings[i], s0, kappa, width);
            D[i] = (r.after.var[0] + r.after.var[1] + r.after.var[2] - r.before.var[0] - r.before.var[1] -
                    r.before.var[2]) / (6.0 * r.time);
            qInfo("h = %.4f m: effective diffusivity %.6g m^2/s (kappa = %.6g)", spacings[i], D[i], kappa);
            QVERIFY(std::fabs(D[i] - kappa) <= 0.02 * kappa);
        }
        QVERIFY(std::fabs(D[0] - D[1]) <= 0.02 * kappa);
    }

    // The PSE and SPH sums are only as right as the neighbour search under them: every point
    // within the cutoff must be a candidate, exactly once, for a compact cloud (dense cell
    // table) and for a few far-flung points (sparse table), non-finite points included.
    void theCellListReportsEveryPointWithinTheCutoffOnce_data() { addLayoutRows("points"); }
    void theCellListReportsEveryPointWithinTheCutoffOnce() {
        QFETCH(bool, spread);
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        std::vector<Vec3> pts(3000);
        for (auto& p : pts) p = Vec3{u(rng), u(rng), 0.5f * u(rng)};
        if (spread)
            for (std::size_t i = 0; i < pts.size(); i += 50) pts[i] = pts[i] * 1000.0f;
        pts[7] = Vec3{std::nanf(""), 0.0f, 0.0f};
        pts[8] = Vec3{0.0f, INFINITY, 0.0f};
        const float cutoff = 0.13f;
        sim::CellList cells;
        cells.build(pts, cutoff);
        QCOMPARE(cells.dense(), !spread);
        std::vector<int> seen(pts.size());
        std::size_t checked = 0;
        for (std::size_t p = 0; p < pts.size(); p += 3) {
            if (!isFinite(pts[p])) continue;
            std::fill(seen.begin(), seen.end(), 0);
            cells.forEachCandidate(pts[p], [&](std::uint32_t q) { ++seen[q]; });
            for (std::size_t q = 0; q < pts.size(); ++q) {
                QVERIFY2(seen[q] <= 1, "a point was reported twice");
                if (isFinite(pts[q]) && length(pts[q] - pts[p]) < cutoff) {
                    QVERIFY2(seen[q] == 1, "a point within the cutoff was missed");
                    ++checked;
                }
            }
        }
        qInfo("%zu pairs within the cutoff found", checked);
        QVERIFY(checked > pts.size());
    }

    // The stored PSE rows are built from half the pairs (each met once, from its lower slot,
    // then transposed). They must be exactly the rows of the full walk around each vorton, the
    // definition forEachPseNeighbour implements: the same neighbours, in the same order, with
    // the same weights (to rounding), for a compact cloud of unequal vortons (dense table)
    // and with far-flung ones (sparse table), a non-finite vorton among them.
    void thePseRowsBuiltFromHalfThePairsAreTheFullWalksRows_data() { addLayoutRows("vortons"); }
    void thePseRowsBuiltFromHalfThePairsAreTheFullWalksRows() {
        QFETCH(bool, spread);
        std::mt19937 rng(11);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        sim::State s;
        for (int i = 0; i < 2500; ++i) {
            Vec3 x{u(rng), u(rng), 0.5f * u(rng)};
            if (spread && i % 40 == 0) x = x * 1000.0f;
            const float h = 0.07f * (1.0f + 0.5f * u(rng));  // unequal spacings: eps_pq varies per pair
            simtest::addVorton(s.vortons, x, h * h * h, h, 300.0f);
        }
        s.vortons.position[17] = Vec3{std::nanf(""), 0.0f, 0.0f};
        s.ensurePseWeights();
        QCOMPARE(s.cells.dense(), !spread);
        QCOMPARE(s.pseRows(), s.vortons.size());
        std::size_t entries = 0;
        std::vector<int> rowsOf(s.vortons.size(), 0);
        s.forEachPseRow(0, s.pseRows(), [&](std::uint32_t p, std::uint32_t k0, std::uint32_t k1) {
            ++rowsOf[p];
            std::vector<std::pair<std::uint32_t, float>> walk;
            s.forEachPseNeighbour(p, [&](std::uint32_t q, float w) { walk.push_back({q, w}); });
            QCOMPARE(std::size_t(k1 - k0), walk.size());
            for (std::size_t i = 0; i < walk.size(); ++i) {
                const std::uint32_t k = k0 + std::uint32_t(i);
                QCOMPARE(s.pseIndex[k], walk[i].first);
                QVERIFY2(std::fabs(s.pseWeight[k] - walk[i].second) <= 1e-6f * walk[i].second, "weight");
            }
            entries += walk.size();
        });
        // Every vorton has exactly one row.
        QCOMPARE(std::count(rowsOf.begin(), rowsOf.end(), 1), std::ptrdiff_t(rowsOf.size()));
        qInfo("%zu row entries compared", entries);
        QVERIFY(entries > 10 * s.vortons.size());
    }

    // The rows are built from pairs found in parallel chunks of slots and transposed in parallel
    // blocks of chunks: the determinism rule asks for the same rows, bit for bit, on any number
    // of threads (here up to more than the machine has, and with fewer chunks than threads).
    void thePseRowsAreTheSameOnAnyNumberOfThreads_data() {
        QTest::addColumn<int>("vortons");
        QTest::addColumn<float>("extent");
        QTest::newRow("2,500 vortons") << 2500 << 1.0f;
        QTest::newRow("300 vortons (3 chunks)") << 300 << 0.4f;
    }
    void thePseRowsAreTheSameOnAnyNumberOfThreads() {
        QFETCH(int, vortons);
        QFETCH(float, extent);
        auto build = [&](int threads) {
            ThreadLimit limit(threads);
            std::mt19937 rng(5);
            std::uniform_real_distribution<float> u(-1.0f, 1.0f);
            sim::State s;
            for (int i = 0; i < vortons; ++i) {
                const float h = 0.07f * (1.0f + 0.5f * u(rng));
                simtest::addVorton(s.vortons, Vec3{u(rng), 0.5f * u(rng), u(rng)} * extent, h * h * h, h, 300.0f);
            }
            s.ensurePseWeights();
            return std::tuple{s.pseStart, s.pseIndex, s.pseWeight};
        };
        const auto one = build(1);
        QVERIFY(std::get<1>(one).size() > 10 * std::size_t(vortons));
        for (int threads : {2, 3, 7}) {
            const auto many = build(threads);
            QVERIFY2(std::get<0>(many) == std::get<0>(one), qPrintable(QString("row starts on %1 threads").arg(threads)));
            QVERIFY2(std::get<1>(many) == std::get<1>(one), qPrintable(QString("neighbours on %1 threads").arg(threads)));
            QVERIFY2(std::get<2>(many) == std::get<2>(one), qPrintable(QString("weights on %1 threads").arg(threads)));
        }
    }
};

QTEST_APPLESS_MAIN(PseDiffusion)
#include "test_pse.moc"
