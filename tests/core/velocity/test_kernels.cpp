// Kernel laws: far field equals the singular Biot-Savart law; a thin ring moves at Kelvin's
// speed with the kernel's own constant C; the treecode's nodes hold their vortons' moments.
#include <QtTest/QtTest>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pyrograph/core/velocity.h"
#include "velocity/kernels.h"  // internal: the lane (SIMD-friendly) kernel forms
#include "velocity/solvers.h"  // internal: the treecode's nodes
#include "vorton_sets.h"

using namespace pyro;

namespace {

const KernelKind kAllKernels[] = {KernelKind::Gaussian, KernelKind::WinckelmansLeonard, KernelKind::TopHat};

const char* kernelName(KernelKind k) {
    switch (k) {
        case KernelKind::Gaussian: return "Gaussian";
        case KernelKind::WinckelmansLeonard: return "Winckelmans-Leonard";
        case KernelKind::TopHat: return "top-hat";
    }
    return "?";
}

// Singular Biot-Savart velocity of a point vortex, in double: alpha x r / (4 pi |r|^3).
Vec3 singular(Vec3 r, Vec3 alpha) {
    const double r2 = double(r.x) * r.x + double(r.y) * r.y + double(r.z) * r.z;
    const double f = 1.0 / (4.0 * M_PI * r2 * std::sqrt(r2));
    const Vec3 c = cross(alpha, r);
    return {float(c.x * f), float(c.y * f), float(c.z * f)};
}

// Theory bound on |1 - K(rho)| far from the core (leading asymptotic term of each kernel).
double farFieldBound(KernelKind k, double rho) {
    switch (k) {
        case KernelKind::Gaussian:
            // 1 - K = erfc(rho/sqrt2) + sqrt(2/pi) rho exp(-rho^2/2)
            return std::erfc(rho / std::sqrt(2.0)) + std::sqrt(2.0 / M_PI) * rho * std::exp(-0.5 * rho * rho);
        case KernelKind::WinckelmansLeonard: return 15.0 / (8.0 * rho * rho * rho * rho);
        case KernelKind::TopHat: return 0.0;  // exactly singular outside the core
    }
    return 0.0;
}

}  // namespace

class KernelTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // The treecode's branch-free Gaussian (series below rho^2 = 2, erfc form of Abramowitz &
    // Stegun 7.1.26 above, |error in K| <= 1.5e-7 with K > 0.42 there) against the closed form
    // K = erf(rho/sqrt2) - sqrt(2/pi) rho e^(-rho^2/2) in double. q must hold to 1.5e-7/0.42
    // plus float round-off (2e-6); dq and d2q (used only in far-field correction terms, whose
    // own truncation error is ~1e-3) to 1e-4.
    void theBranchFreeGaussianKernelMatchesTheClosedForm() {
        const double c = std::sqrt(2.0 / M_PI);
        double worst0 = 0, worst1 = 0, worst2 = 0;
        for (double y = 0.01; y < 400.0; y *= 1.01) {
            const double rho = std::sqrt(y), E = std::exp(-0.5 * y);
            const double q = (std::erf(rho / std::sqrt(2.0)) - c * rho * E) / (y * rho);
            const double dq = (c * E - 3.0 * q) / (2.0 * y);
            const double d2q = (-0.5 * c * E - 5.0 * dq) / (2.0 * y);
            float q0, q1, q2;
            pyro::velocity_detail::lanesGaussianQd(float(y), q0, q1, q2);
            worst0 = std::max(worst0, std::abs(q0 - q) / q);
            worst1 = std::max(worst1, std::abs(q1 - dq) / std::abs(dq));
            worst2 = std::max(worst2, std::abs(q2 - d2q) / std::abs(d2q));
        }
        QVERIFY2(worst0 < 2e-6, qPrintable(QString("q relative error %1").arg(worst0)));
        QVERIFY2(worst1 < 1e-4, qPrintable(QString("dq relative error %1").arg(worst1)));
        QVERIFY2(worst2 < 1e-4, qPrintable(QString("d2q relative error %1").arg(worst2)));
    }

    // The near vortons' lane q (lanesGaussianQ): a degree-15 polynomial below rho^2 = 25, whose
    // Chebyshev fit is within 7.6e-8 relative and whose float Horner evaluation (|u| <= 1, sum of
    // |coefficients| 0.27, 15 steps of 6e-8) adds at most 2.4e-7 absolute, i.e. 3e-5 relative
    // where q is smallest (0.008); from rho^2 = 25 on the singular law, 1 - K(rho) <= 1.55e-5
    // relative off (K(5)). So q holds to 5e-5 relative everywhere, against the treecode's own
    // error of about 1e-3.
    void theNearLanesGaussianMatchesTheClosedForm() {
        const double c = std::sqrt(2.0 / M_PI);
        double worst = 0, worstAt = 0;
        for (double y = 1e-4; y < 400.0; y *= 1.002) {
            const double rho = std::sqrt(y);
            const double q = (std::erf(rho / std::sqrt(2.0)) - c * rho * std::exp(-0.5 * y)) / (y * rho);
            const double err = std::abs(pyro::velocity_detail::lanesGaussianQ(float(y)) - q) / q;
            if (err > worst) {
                worst = err;
                worstAt = y;
            }
        }
        const double q0 = c / 3.0;  // q(0), the series' first term
        worst = std::max(worst, std::abs(pyro::velocity_detail::lanesGaussianQ(0.0f) - q0) / q0);
        qInfo("largest relative error %.3g at rho^2 = %.4g", worst, worstAt);
        QVERIFY2(worst < 5e-5, qPrintable(QString("q relative error %1").arg(worst)));
    }

    void theKernelFarFieldEqualsTheSingularBiotSavartLaw() {
        const float sigma = 0.05f;
        const Vec3 alpha{0.3f, -1.2f, 0.7f};
        // Float round-off of the evaluation, relative.
        const double roundOff = 2e-6;
        for (KernelKind k : kAllKernels) {
            for (double rho : {8.0, 20.0, 60.0}) {
                const Vec3 dir = normalized(Vec3{0.48f, -0.6f, 0.64f});
                const Vec3 r = dir * float(rho * sigma);
                const Vec3 u = kernelVelocity(k, r, alpha, sigma);
                const Vec3 s = singular(r, alpha);
                const double rel = length(u - s) / length(s);
                const double bound = farFieldBound(k, rho) + roundOff;
                QVERIFY2(rel <= bound, qPrintable(QString("%1 at rho=%2: relative difference %3 > %4")
                                                      .arg(kernelName(k)).arg(rho).arg(rel).arg(bound)));
                QVERIFY(std::abs(kernelFactor(k, float(rho)) - 1.0) <= bound);
            }
        }
        // The top-hat is exactly the singular law anywhere outside its core.
        for (double rho : {1.0001, 1.5, 3.0}) {
            const Vec3 r = Vec3{0.0f, 0.6f, 0.8f} * float(rho * sigma);
            const double rel = length(kernelVelocity(KernelKind::TopHat, r, alpha, sigma) - singular(r, alpha)) /
                               length(singular(r, alpha));
            QVERIFY2(rel <= roundOff, qPrintable(QString("top-hat at rho=%1: %2").arg(rho).arg(rel)));
        }
        // ...and solid-body rotation inside it: u = alpha x r / (4 pi sigma^3).
        const Vec3 rin{0.01f, -0.02f, 0.015f};
        const Vec3 solid = cross(alpha, rin) * float(1.0 / (4.0 * M_PI * sigma * sigma * sigma));
        QVERIFY(length(kernelVelocity(KernelKind::TopHat, rin, alpha, sigma) - solid) <= 1e-5 * length(solid));
    }

    // K(rho) is the fraction of strength within rho, so dK/drho = 4 pi rho^2 zeta >= 0; the
    // closed-form derivative must match a centred difference of K (error O(d^2) ~ 1e-6).
    void theKernelFactorDerivativeIsTheSlopeOfTheFactor() {
        for (KernelKind k : {KernelKind::Gaussian, KernelKind::WinckelmansLeonard}) {
            for (float rho : {0.3f, 0.9f, 1.7f, 3.0f}) {
                const float d = 1e-2f;
                const double slope = (double(kernelFactor(k, rho + d)) - kernelFactor(k, rho - d)) / (2.0 * d);
                QVERIFY2(std::abs(kernelFactorDerivative(k, rho) - slope) <= 2e-4,
                         qPrintable(QString("%1 at rho=%2").arg(kernelName(k)).arg(rho)));
                QVERIFY(kernelFactorDerivative(k, rho) >= 0.0f);
            }
        }
        QCOMPARE(kernelFactorDerivative(KernelKind::TopHat, 0.5f), 0.75f);
        QCOMPARE(kernelFactorDerivative(KernelKind::TopHat, 1.5f), 0.0f);
    }

    void theSmoothKernelsAreFiniteAndVanishAtTheCentre() {
        const Vec3 alpha{1, 2, 3};
        for (KernelKind k : kAllKernels) {
            QCOMPARE(kernelVelocity(k, Vec3{}, alpha, 0.1f), Vec3{});
            // Near the centre the velocity grows linearly (solid-body), so it stays bounded.
            const Vec3 u = kernelVelocity(k, Vec3{1e-6f, 0, 0}, alpha, 0.1f);
            QVERIFY(isFinite(u));
            QVERIFY(length(u) < 1e-2f);
        }
    }

    void aThinVortexRingMovesAtKelvinsSpeed_data() {
        QTest::addColumn<int>("kernel");
        QTest::addColumn<double>("radiusOverSigma");
        QTest::newRow("Gaussian R/sigma=10") << int(KernelKind::Gaussian) << 10.0;
        QTest::newRow("Gaussian R/sigma=40") << int(KernelKind::Gaussian) << 40.0;
        QTest::newRow("WL R/sigma=10") << int(KernelKind::WinckelmansLeonard) << 10.0;
        QTest::newRow("WL R/sigma=40") << int(KernelKind::WinckelmansLeonard) << 40.0;
        QTest::newRow("top-hat R/sigma=10") << int(KernelKind::TopHat) << 10.0;
        QTest::newRow("top-hat R/sigma=40") << int(KernelKind::TopHat) << 40.0;
    }
    void aThinVortexRingMovesAtKelvinsSpeed() {
        QFETCH(int, kernel);
        QFETCH(double, radiusOverSigma);
        const KernelKind k = KernelKind(kernel);
        const float R = 0.5f, gamma = 0.2f;
        const float sigma = float(R / radiusOverSigma);
        // Eight particles per core radius along the ring: the discrete ring's speed differs
        // from the continuous line's by far less than the tolerance for these smooth kernels.
        const int n = int(std::ceil(2.0 * M_PI * R / (sigma / 8.0)));
        const pyrotest::VortonSet ring = pyrotest::ring(n, R, sigma, gamma);
        for (VelocityMethod m : {VelocityMethod::Direct, VelocityMethod::Treecode}) {
            VelocitySettings s;
            s.method = m;
            s.kernel = k;
            s.theta = 0.25f;
            auto solver = makeVelocitySolver(s);
            solver->update(ring.source());
            std::vector<Vec3> u(ring.size());
            solver->velocityAt(ring.position, u);
            double uz = 0, ur = 0;
            for (std::size_t i = 0; i < u.size(); ++i) {
                uz += u[i].z;
                ur += dot(u[i], normalized(ring.position[i]));
            }
            uz /= double(u.size());
            ur /= double(u.size());
            const double kelvin = gamma / (4.0 * M_PI * R) * (std::log(8.0 * R / sigma) - kernelRingConstant(k));
            const double rel = std::abs(uz - kelvin) / kelvin;
            QVERIFY2(rel <= 0.02, qPrintable(QString("%1 (%2): U = %3 m/s, Kelvin %4 m/s, off by %5%")
                                                 .arg(kernelName(k)).arg(solver->name()).arg(uz).arg(kelvin)
                                                 .arg(100 * rel)));
            // A ring neither grows nor shrinks by its self-induced velocity.
            QVERIFY(std::abs(ur) <= 0.02 * kelvin);
        }
    }

    // Every node of the treecode holds the moments of exactly its own vortons about its own
    // centre (the |alpha|-weighted centroid, or the plain centroid where every strength is zero):
    // A = sum alpha, M_jk = sum d_j alpha_k, Q_jlk = sum d_j d_l alpha_k, d = x - c, summed here
    // directly in double. The tree builds internal nodes from their children's moments, so this
    // checks the shift of the moments to the parent's centre. Tolerance: float rounding of the
    // stored values, 1e-6 of each moment's scale (sum |d| |alpha|, sum |d|^2 |alpha|).
    void everyTreeNodeHoldsTheDirectMomentsOfItsVortons() {
        pyrotest::VortonSet set = pyrotest::smoothBlob(3000, 21);
        for (std::size_t i = 0; i < 40; ++i) set.vorticity[i * 7] = Vec3{};  // some leaves' strengths vanish
        for (std::size_t i = 2000; i < 2040; ++i) set.vorticity[i] = Vec3{};
        velocity_detail::Treecode tree;
        tree.build(set.source(), KernelKind::Gaussian, 0.5f);
        const velocity_detail::PackedVortons& v = tree.vortons();
        QVERIFY(tree.nodes().size() > 100);
        std::size_t internal = 0;
        for (const velocity_detail::Treecode::Node& nd : tree.nodes()) {
            internal += nd.leaf == 0;
            double w = 0, wc[3] = {0, 0, 0}, g[3] = {0, 0, 0}, A[3] = {0, 0, 0};
            for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
                const double p[3] = {v.px[i], v.py[i], v.pz[i]}, a[3] = {v.ax[i], v.ay[i], v.az[i]};
                const double m = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
                w += m;
                for (int j = 0; j < 3; ++j) {
                    wc[j] += m * p[j];
                    g[j] += p[j];
                    A[j] += a[j];
                }
            }
            double c[3];
            for (int j = 0; j < 3; ++j) c[j] = w > 0 ? wc[j] / w : g[j] / double(nd.end - nd.begin);
            double M[9] = {}, Q[18] = {}, scaleM = 0, scaleQ = 0, scaleA = 0, extent = 0;
            static constexpr int kPair[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
            for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
                const double d[3] = {v.px[i] - c[0], v.py[i] - c[1], v.pz[i] - c[2]};
                const double a[3] = {v.ax[i], v.ay[i], v.az[i]};
                const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                const double an = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
                scaleA += an;
                scaleM += dn * an;
                scaleQ += dn * dn * an;
                extent = std::max(extent, dn);
                for (int j = 0; j < 3; ++j)
                    for (int k = 0; k < 3; ++k) M[3 * j + k] += d[j] * a[k];
                for (int q = 0; q < 6; ++q)
                    for (int k = 0; k < 3; ++k) Q[3 * q + k] += d[kPair[q][0]] * d[kPair[q][1]] * a[k];
            }
            const float cn[3] = {nd.cx, nd.cy, nd.cz}, An[3] = {nd.ax, nd.ay, nd.az};
            for (int j = 0; j < 3; ++j) {
                QVERIFY2(std::abs(cn[j] - c[j]) <= 1e-6 * (std::abs(c[j]) + extent) + 1e-12, "centre");
                QVERIFY2(std::abs(An[j] - A[j]) <= 1e-6 * scaleA + 1e-30, "total strength");
            }
            for (int j = 0; j < 9; ++j)
                QVERIFY2(std::abs(nd.m[j] - M[j]) <= 1e-6 * scaleM + 1e-30,
                         qPrintable(QString("node %1..%2: M[%3] %4, direct %5").arg(nd.begin).arg(nd.end).arg(j).arg(nd.m[j]).arg(M[j])));
            for (int j = 0; j < 18; ++j)
                QVERIFY2(std::abs(nd.q[j] - Q[j]) <= 1e-6 * scaleQ + 1e-30,
                         qPrintable(QString("node %1..%2: Q[%3] %4, direct %5").arg(nd.begin).arg(nd.end).arg(j).arg(nd.q[j]).arg(Q[j])));
        }
        QVERIFY(internal > 20);
    }
};

QTEST_APPLESS_MAIN(KernelTest)
#include "test_kernels.moc"
