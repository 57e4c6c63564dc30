// Vortex stretching in the transpose form conserves total vorticity.
//
// Law: d/dt sum_p alpha_p = sum_p sum_q grad_r[(alpha_p x alpha_q) . r g(|r|)] = 0, because the
// (p,q) and (q,p) terms are exact negatives. The only change left is floating-point round-off,
// many orders of magnitude below the change of the individual vortons.
//
// On the grid the stage integrates d omega/dt = G^T omega with the gradient frozen over the
// substep, exactly: omega' = exp(dt G^T) omega. Its exponential is checked against closed
// forms: a diagonal strain scales each component by e^lambda, a rotation generator turns omega
// by its angle (Rodrigues), a nilpotent shear adds A omega and nothing more. The tolerance is
// the Taylor polynomial's truncation, |B|^7 / 7! <= 1.6e-6 per application of the scaled
// matrix (|B| <= 1/2, 2^s applications), grown by e^|A| like the result, plus float round-off.
#include <QtTest>

#include <cmath>

#include "sim/exponential.h"  // internal: the stage's matrix exponential
#include "sim_test_util.h"

using namespace pyro;

class Stretching : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void stretchingConservesTotalVorticityToRoundOff() {
        SimulationDesc d = simtest::onlyStages({StageId::Stretch});
        d.solver.velocityMethod = VelocityMethod::Direct;
        InitialShapeDesc noise;
        noise.kind = InitialShapeKind::Noise;
        noise.radius = 0.5f;
        noise.strength = 20.0f;
        noise.vortons = simtest::reducedSize() ? 150 : 400;
        noise.tracers = 0;
        d.initialShapes = {noise};
        for (KernelKind kernel : {KernelKind::Gaussian, KernelKind::WinckelmansLeonard, KernelKind::TopHat}) {
            d.solver.kernel = kernel;
            Simulation sim(d);
            const Vortons before = sim.vortons();
            const Vec3d total0 = sim.diagnostics().totalVorticity;
            for (int i = 0; i < 10; ++i) sim.step();
            const Vortons& after = sim.vortons();
            const Vec3d total1 = sim.diagnostics().totalVorticity;
            double individual = 0, scale = 0;
            for (std::size_t p = 0; p < after.size(); ++p) {
                individual += double(length((after.vorticity[p] - before.vorticity[p]) * after.volume[p]));
                scale += double(length(before.vorticity[p] * before.volume[p]));
            }
            const double drift =
                std::sqrt((total1.x - total0.x) * (total1.x - total0.x) + (total1.y - total0.y) * (total1.y - total0.y) +
                          (total1.z - total0.z) * (total1.z - total0.z));
            qInfo("kernel %d: |change of total| = %.3g, sum |change of each| = %.3g, sum |alpha| = %.3g", int(kernel),
                  drift, individual, scale);
            QVERIFY2(individual > 1e-3 * scale, "stretching did not change the vortons: the test would be vacuous");
            QVERIFY(drift <= 1e-5 * individual + 1e-6 * scale * 1e-3);
        }
    }
};

namespace {

double infinityNorm(const Mat3& a) {
    double n = 0;
    for (int i = 0; i < 3; ++i) n = std::max(n, double(std::fabs(a.m[i][0]) + std::fabs(a.m[i][1]) + std::fabs(a.m[i][2])));
    return n;
}

// The bound stated above for exp(A) w, with s the halvings that bring |A| to 1/2.
double tolerance(const Mat3& a, Vec3 w) {
    const double n = infinityNorm(a);
    const double s = n > 0.5 ? std::ceil(std::log2(n / 0.5)) : 0.0;
    const double truncation = std::ldexp(1.0, int(s)) * std::pow(0.5, 7) / 5040.0;
    return (truncation + 1e-6 * (s + 7)) * std::exp(n) * double(length(w));
}

double distance(Vec3 a, Vec3 b) { return double(length(a - b)); }

}  // namespace

class StretchExponential : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void aDiagonalStrainScalesEachComponentByItsExponential() {
        const Vec3 w{0.7f, -1.3f, 2.1f};
        // |A| from 0.3 (no halving) to 5.2 (s = 4, the matrix form).
        for (float scale : {0.3f, 1.0f, 1.8f, 5.2f}) {
            const float l[3] = {0.4f * scale, -1.0f * scale, 0.9f * scale};
            Mat3 a;
            for (int i = 0; i < 3; ++i) a.m[i][i] = l[i];
            const Vec3 exact{float(double(w.x) * std::exp(double(l[0]))), float(double(w.y) * std::exp(double(l[1]))),
                             float(double(w.z) * std::exp(double(l[2])))};
            const Vec3 got = sim::expTimes(a, w);
            qInfo("|A| = %.2f: error %.3g, bound %.3g", infinityNorm(a), distance(got, exact), tolerance(a, w));
            QVERIFY(distance(got, exact) <= tolerance(a, w));
            QVERIFY(distance(sim::expm(a) * w, exact) <= tolerance(a, w));
        }
    }

    void aRotationGeneratorTurnsTheVorticityByItsAngle() {
        const Vec3 n = normalized(Vec3{1.0f, 2.0f, -0.5f});
        const Vec3 w{0.3f, -0.8f, 1.1f};
        for (float angle : {0.2f, 0.9f, 2.5f}) {
            Mat3 a;  // a w = angle (n x w)
            a.m[0][1] = -angle * n.z; a.m[0][2] = angle * n.y;
            a.m[1][0] = angle * n.z;  a.m[1][2] = -angle * n.x;
            a.m[2][0] = -angle * n.y; a.m[2][1] = angle * n.x;
            const double c = std::cos(double(angle)), s = std::sin(double(angle));
            const Vec3 exact = w * float(c) + cross(n, w) * float(s) + n * float(dot(n, w) * (1.0 - c));
            const Vec3 got = sim::expTimes(a, w);
            qInfo("angle %.2f: error %.3g, bound %.3g", angle, distance(got, exact), tolerance(a, w));
            QVERIFY(distance(got, exact) <= tolerance(a, w));
            // A rotation keeps the length.
            QVERIFY(std::fabs(double(length(got)) - double(length(w))) <= tolerance(a, w));
        }
    }

    void aShearAddsItsProductAndNothingMore() {
        Mat3 a;  // nilpotent: a^2 = 0, so exp(a) = 1 + a exactly
        a.m[0][1] = 1.7f;
        const Vec3 w{0.2f, 0.9f, -0.4f};
        const Vec3 exact = w + a * w;
        QVERIFY(distance(sim::expTimes(a, w), exact) <= tolerance(a, w));
    }

    void theVectorAndMatrixFormsAgree() {
        // Both are (T6(B))^(2^s) w; they differ by the order of their rounding only.
        std::uint32_t state = 12345u;
        auto next = [&state] {
            state = state * 1664525u + 1013904223u;
            return float(state >> 8) / float(1u << 24) * 2.0f - 1.0f;
        };
        for (int trial = 0; trial < 200; ++trial) {
            Mat3 a;
            const float scale = 0.1f + 0.01f * float(trial);  // |A| up to about 6
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) a.m[i][j] = scale * next();
            const Vec3 w{next(), next(), next()};
            const Vec3 m = sim::expm(a) * w, v = sim::expTimes(a, w);
            QVERIFY2(distance(m, v) <= 1e-5 * std::exp(infinityNorm(a)) * double(length(w)),
                     qPrintable(QString("trial %1: |A| = %2, %3 apart").arg(trial).arg(infinityNorm(a)).arg(distance(m, v))));
        }
    }
};

int main(int argc, char** argv) {
    int status = 0;
    {
        Stretching t;
        status |= QTest::qExec(&t, argc, argv);
    }
    {
        StretchExponential t;
        status |= QTest::qExec(&t, argc, argv);
    }
    return status;
}
#include "test_stretch.moc"
