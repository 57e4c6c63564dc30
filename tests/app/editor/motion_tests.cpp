// Flipbook motion vectors (app/editor/motion_vectors.h) against what they are defined to be: the
// weighted mean of the sprites' on-screen displacements, and their coverage 1 - Π(1 - w) with
// w = opacity · (1 - r²)². A linear projection (100 px a metre) makes the expected figures closed
// forms. No GL.
#include <QTest>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "motion_vectors.h"
#include "pyrograph/core/parallel.h"
#include "pyrograph/nodes/render.h"

using namespace pyro;
using namespace pyro::editor;

namespace {

constexpr int kCell = 64;
constexpr float kPixelsPerMetre = 100.0f;

// x to the right, y up, centred in the cell; z does not show.
QPointF flat(const Vec3& p) { return {0.5 * kCell + kPixelsPerMetre * p.x, 0.5 * kCell - kPixelsPerMetre * p.y}; }

nodes::RenderLayer smokeLayer(float gain) {
    nodes::RenderLayer l;
    l.species = nodes::Species::Smoke;
    l.blend = nodes::BlendMode::Alpha;
    l.gain = gain;
    l.particleSize = 0.2f;  // about 10 px of radius
    return l;
}

app::FrameSnapshot cloud(const std::vector<Vec3>& at, const std::vector<Vec3>& velocity, float gain = 0.5f) {
    app::FrameSnapshot s;
    s.tracerPosition = at;
    s.tracerVelocity = velocity;
    s.tracerSmoke.assign(at.size(), 1.0f);
    s.layers = {smokeLayer(gain)};
    return s;
}

float at(const std::vector<float>& v, int x, int y) { return v[std::size_t(y) * kCell + std::size_t(x)]; }

}  // namespace

class MotionVectors : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // A cloud moving as one has, at every pixel it covers, the motion of its projected
    // displacement v·Δt: here (1.5, -0.5) m/s for 0.1 s is 15 px right and 5 px down.
    void aCloudMovingAsOneHasItsProjectedDisplacementEverywhere() {
        std::vector<Vec3> p, v;
        for (int i = -3; i <= 3; ++i)
            for (int j = -3; j <= 3; ++j) {
                p.push_back({0.04f * float(i), 0.04f * float(j), 0.01f * float(i * j)});
                v.push_back({1.5f, -0.5f, 0.3f});
            }
        const MotionField f = motionField(cloud(p, v), flat, {1, 0, 0}, QSize(kCell, kCell), 0.1f);
        int covered = 0;
        for (int y = 0; y < kCell; ++y)
            for (int x = 0; x < kCell; ++x) {
                if (at(f.coverage, x, y) <= 0.0f) continue;
                ++covered;
                QVERIFY(std::fabs(at(f.dx, x, y) - 15.0f / kCell) < 1e-5f);
                QVERIFY(std::fabs(at(f.dy, x, y) - -5.0f / kCell) < 1e-5f);
            }
        QVERIFY2(covered > 400, qPrintable(QString::number(covered)));
        QCOMPARE(at(f.coverage, 0, 0), 0.0f);  // the corner is clear
        QVERIFY(std::fabs(motionScale({f}) - 15.0f / kCell) < 1e-5f);
    }

    // One sprite's coverage is its opacity times (1 - r²)² at the fraction r of its radius
    // (render.h's profile): its full opacity at its centre, nothing past its rim.
    void aSpritesCoverageIsItsOpacityTimesTheProfile() {
        // At a pixel's centre: (32.5, 32.5) px is (0.005, -0.005) m.
        const app::FrameSnapshot s = cloud({{0.005f, -0.005f, 0.0f}}, {{0.0f, 0.0f, 0.0f}}, 0.5f);
        const float radius = 0.5f * nodes::spriteSize(s.layers[0], nodes::spriteSeed(0)) * kPixelsPerMetre;
        QVERIFY(radius > 5.0f && radius < 20.0f);
        const MotionField f = motionField(s, flat, {1, 0, 0}, QSize(kCell, kCell), 0.1f);
        for (const int d : {0, 3, 6, 9}) {
            const float r = float(d) / radius;
            const float expected = r < 1.0f ? 0.5f * (1.0f - r * r) * (1.0f - r * r) : 0.0f;
            QVERIFY2(std::fabs(at(f.coverage, 32 + d, 32) - expected) < 1e-5f,
                     qPrintable(QStringLiteral("%1 px out: %2, expected %3").arg(d).arg(at(f.coverage, 32 + d, 32)).arg(expected)));
        }
        QCOMPARE(at(f.coverage, 32 + int(std::ceil(radius)) + 1, 32), 0.0f);
        QCOMPARE(motionScale({f}), 0.0f);  // it does not move
    }

    // Halfway between two sprites moving apart, the motion is the mean of +v and -v weighted by
    // each sprite's profile there (their sizes differ by their seeds; equal sizes would cancel),
    // and the coverage 1 - (1 - w0)(1 - w1).
    void halfwayBetweenTwoSpritesMovingApartTheirMotionsMixByWeight() {
        // At pixel centres 32.5 +- 4 px: x = 0.005 -+ 0.04 m.
        const app::FrameSnapshot s = cloud({{-0.035f, -0.005f, 0.0f}, {0.045f, -0.005f, 0.0f}},
                                           {{-1.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}}, 0.5f);
        const MotionField f = motionField(s, flat, {1, 0, 0}, QSize(kCell, kCell), 0.1f);
        const float r0 = 0.5f * nodes::spriteSize(s.layers[0], nodes::spriteSeed(0)) * kPixelsPerMetre;
        const float r1 = 0.5f * nodes::spriteSize(s.layers[0], nodes::spriteSeed(1)) * kPixelsPerMetre;
        auto w = [](float d, float r) { const float q = d * d / (r * r); return q < 1.0f ? 0.5f * (1 - q) * (1 - q) : 0.0f; };
        const float w0 = w(4.0f, r0), w1 = w(4.0f, r1);
        QVERIFY(w0 > 0.0f && w1 > 0.0f);
        const float expected = (w0 * -10.0f + w1 * 10.0f) / (w0 + w1) / kCell;  // cells
        QVERIFY2(std::fabs(at(f.dx, 32, 32) - expected) < 1e-5f,
                 qPrintable(QStringLiteral("%1, expected %2").arg(at(f.dx, 32, 32)).arg(expected)));
        QVERIFY(std::fabs(at(f.coverage, 32, 32) - (1.0f - (1.0f - w0) * (1.0f - w1))) < 1e-5f);
        QVERIFY(at(f.dx, 28, 32) < 0.0f && at(f.dx, 36, 32) > 0.0f);  // each on its own side
    }

    // The scale is the 99th percentile of the pixels' motion (nearest rank): one fast pixel in
    // 200 saturates and leaves the others their range.
    void theScaleIsThe99thPercentileSoASparkSaturates() {
        MotionField f;
        f.size = QSize(200, 1);
        for (int i = 0; i < 200; ++i) {
            f.dx.push_back(i == 7 ? 5.0f : 0.001f * float(i % 100));  // 0 .. 0.099, twice; one spark
            f.dy.push_back(i == 8 ? -0.2f : 0.0f);
            f.coverage.push_back(1.0f);
        }
        // Sorted: 0, 0, 0.001, 0.001, ... 0.099, 0.099 with one 0.099-or-less value replaced by
        // each outlier; rank ceil(0.99 * 200) = 198 of 200 is below both outliers.
        std::vector<float> sorted;
        for (int i = 0; i < 200; ++i) sorted.push_back(std::max(std::fabs(f.dx[std::size_t(i)]), std::fabs(f.dy[std::size_t(i)])));
        std::sort(sorted.begin(), sorted.end());
        QCOMPARE(motionScale({f}), sorted[197]);
        QVERIFY(motionScale({f}) < 0.2f);
        f.coverage.assign(200, 0.0f);
        QCOMPARE(motionScale({f}), 0.0f);  // nothing covered
    }

    // A looping sheet blends motion as it blends colour: coverage linearly, motion weighted by
    // each side's share of the coverage.
    void blendingTwoFieldsWeighsTheirMotionByCoverage() {
        MotionField a, b;
        a.size = b.size = QSize(2, 1);
        a.dx = {1.0f, 0.3f};
        a.dy = {0.0f, 0.0f};
        a.coverage = {1.0f, 0.0f};
        b.dx = {-1.0f, -0.5f};
        b.dy = {0.5f, 0.2f};
        b.coverage = {0.5f, 1.0f};
        const MotionField m = blendMotion(a, b, 0.25f);
        // Pixel 0: weights 0.75 and 0.125.
        QVERIFY(std::fabs(m.coverage[0] - 0.875f) < 1e-6f);
        QVERIFY(std::fabs(m.dx[0] - (0.75f * 1.0f + 0.125f * -1.0f) / 0.875f) < 1e-6f);
        QVERIFY(std::fabs(m.dy[0] - (0.125f * 0.5f) / 0.875f) < 1e-6f);
        // Pixel 1: only b covers it.
        QVERIFY(std::fabs(m.dx[1] - -0.5f) < 1e-6f && std::fabs(m.coverage[1] - 0.25f) < 1e-6f);
        MotionField c = a;
        c.size = QSize(1, 2);
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, blendMotion(a, c, 0.5f));
    }

    // Encoding: the scale is the full range, red counts right, green up (Up) or down (Down),
    // alpha the coverage; 0.5 is no motion.
    void theEncodingMapsTheScaleToTheFullRange() {
        MotionField f;
        f.size = QSize(2, 1);
        f.dx = {0.2f, 0.0f};
        f.dy = {-0.1f, 0.0f};
        f.coverage = {1.0f, 0.25f};
        const QImage up = encodeMotion(f, 0.2f, GreenAxis::Up), down = encodeMotion(f, 0.2f, GreenAxis::Down);
        QCOMPARE(up.pixelColor(0, 0).red(), 255);
        QCOMPARE(up.pixelColor(0, 0).green(), 64);     // 0.5 - 0.25, downwards
        QCOMPARE(down.pixelColor(0, 0).green(), 191);  // 0.5 + 0.25
        QCOMPARE(up.pixelColor(0, 0).alpha(), 255);
        QCOMPARE(up.pixelColor(1, 0).red(), 128);
        QCOMPARE(up.pixelColor(1, 0).green(), 128);
        QCOMPARE(up.pixelColor(1, 0).blue(), 0);
        QCOMPARE(up.pixelColor(1, 0).alpha(), 64);
        QCOMPARE(encodeMotion(f, 0.05f, GreenAxis::Up).pixelColor(0, 0).red(), 255);  // saturates
    }

    // Nothing to draw leaves nothing: a fraction below the visible strength, a point behind the
    // eye (NaN from the projection), no velocities (no motion, but coverage).
    void whatIsNotDrawnLeavesNoMotion() {
        app::FrameSnapshot faint = cloud({{0.0f, 0.0f, 0.0f}}, {{1.0f, 0.0f, 0.0f}}, 0.5f);
        faint.tracerSmoke = {0.5f * nodes::kVisibleStrength};  // strength 0.25 of the threshold
        QCOMPARE(motionScale({motionField(faint, flat, {1, 0, 0}, QSize(kCell, kCell), 0.1f)}), 0.0f);
        const MotionField behind = motionField(cloud({{0, 0, 0}}, {{1, 0, 0}}),
                                               [](const Vec3&) { return QPointF(std::nan(""), std::nan("")); },
                                               {1, 0, 0}, QSize(kCell, kCell), 0.1f);
        for (float c : behind.coverage) QCOMPARE(c, 0.0f);
        const MotionField still = motionField(cloud({{0, 0, 0}}, {}), flat, {1, 0, 0}, QSize(kCell, kCell), 0.1f);
        QVERIFY(at(still.coverage, 32, 32) > 0.0f);
        QCOMPARE(motionScale({still}), 0.0f);
    }

    // The sums run band by band in splat order: 1 and 2 threads give the same bits.
    void oneAndTwoThreadsGiveTheSameField() {
        std::vector<Vec3> p, v;
        for (int i = 0; i < 3000; ++i) {
            const float a = 0.002f * float(i), r = 0.05f + 0.0001f * float(i);
            p.push_back({r * std::cos(7 * a), r * std::sin(5 * a) + 0.02f, 0.0f});
            v.push_back({-std::sin(7 * a), std::cos(5 * a), 0.1f});
        }
        const app::FrameSnapshot s = cloud(p, v, 0.2f);
        MotionField one, two;
        {
            ThreadLimit limit(1);
            one = motionField(s, flat, {1, 0, 0}, QSize(kCell, kCell), 0.05f);
        }
        {
            ThreadLimit limit(2);
            two = motionField(s, flat, {1, 0, 0}, QSize(kCell, kCell), 0.05f);
        }
        QVERIFY(one.dx == two.dx && one.dy == two.dy && one.coverage == two.coverage);
    }
};

QTEST_APPLESS_MAIN(MotionVectors)
#include "motion_tests.moc"
