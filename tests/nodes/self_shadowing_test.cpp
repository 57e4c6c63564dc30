// The smoke's self-shadowing (pyrograph/nodes/render.h) follows Beer-Lambert's law: a slab of N sprites of
// cross-section sigma over the area S passes exp(-N sigma / S) of the light straight through it,
// and exp(-N sigma / (S cos theta)) at the angle theta from its normal; nothing shades what lies
// above or beside the cloud. A sprite's cross-section is its opacity integrated over its disc.
#include <QtTest/QtTest>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

#include "pyrograph/core/parallel.h"
#include "pyrograph/nodes/render.h"

using namespace pyro::nodes;

namespace {

// N points uniform in [-half, half] x [0, thickness] x [-half, half] (y is the slab's normal).
std::vector<pyro::Vec3> slab(std::size_t n, float half, float thickness, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> across(-half, half), through(0.0f, thickness);
    std::vector<pyro::Vec3> p(n);
    for (auto& q : p) q = {across(rng), through(rng), across(rng)};
    return p;
}

// The mean optical depth -ln T the function gives at probes on a square grid below the slab.
double meanDepthBelow(const std::vector<pyro::Vec3>& cloud, float sigma, pyro::Vec3 toLight, float x0, float x1,
                      float z0, float z1, float y, int* probeCount = nullptr) {
    std::vector<pyro::Vec3> points = cloud;
    std::vector<float> cross(cloud.size(), sigma);
    const int side = 20;
    for (int a = 0; a < side; ++a)
        for (int b = 0; b < side; ++b) {
            points.push_back({x0 + (x1 - x0) * (float(a) + 0.5f) / side, y, z0 + (z1 - z0) * (float(b) + 0.5f) / side});
            cross.push_back(0.0f);  // the probes cast nothing
        }
    ShadowGridLimits limits;
    limits.cell = 0.1f;
    const std::vector<float> t = keyLightTransmittance(points, cross, toLight, limits);
    double sum = 0.0;
    for (std::size_t i = cloud.size(); i < points.size(); ++i) sum += -std::log(double(t[i]));
    if (probeCount) *probeCount = side * side;
    return sum / double(side * side);
}

}  // namespace

class SelfShadowTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void aSlabPassesBeerLambertsShareOfTheLight() {
        // 40,000 sprites over S = 4 m x 4 m: N sigma / S = 1.2 with sigma = 4.8e-4 m^2.
        const std::size_t n = 40000;
        const float half = 2.0f, sigma = 4.8e-4f;
        const double expected = double(n) * sigma / (4.0 * half * half);
        const auto cloud = slab(n, half, 0.3f, 1);
        // Probes under the middle, a cell and more from the edges. The count of sprites above a
        // probe is Poisson; over 400 probes the mean depth's spread is well under 1%.
        const double depth = meanDepthBelow(cloud, sigma, {0, 1, 0}, -1.5f, 1.5f, -1.5f, 1.5f, -0.4f);
        QVERIFY2(std::fabs(depth / expected - 1.0) < 0.03, qPrintable(QString("depth %1, Beer-Lambert %2").arg(depth).arg(expected)));
    }

    void aSlantedLightCrossesTheSlabOverALongerPath() {
        // At 60 degrees from the normal the path through the slab is twice as long.
        const std::size_t n = 40000;
        const float half = 2.0f, sigma = 4.8e-4f;
        const double expected = 2.0 * double(n) * sigma / (4.0 * half * half);
        const auto cloud = slab(n, half, 0.3f, 2);
        const float theta = 60.0f * 3.14159265f / 180.0f;
        const pyro::Vec3 toLight{std::sin(theta), std::cos(theta), 0.0f};
        // From y = -0.3 the ray meets the slab 0.52-1.04 m further along +x: probes in [-1.6, 0.4].
        const double depth = meanDepthBelow(cloud, sigma, toLight, -1.6f, 0.4f, -1.5f, 1.5f, -0.3f);
        QVERIFY2(std::fabs(depth / expected - 1.0) < 0.04, qPrintable(QString("depth %1, Beer-Lambert %2").arg(depth).arg(expected)));
    }

    void aSpriteIsShadedByWhatLiesTowardsTheLightNotByWhatIsLevelWithIt() {
        // Two dense layers of casters 0.5 m apart, each on a 0.02 m lattice over 2 m x 2 m; the
        // points read: one in the upper layer (nothing above it), one in the lower layer (the upper
        // layer above it: exp(-tau) with tau = N sigma / S of one layer), one below both.
        std::vector<pyro::Vec3> points;
        const int side = 100;
        for (const float y : {0.5f, 0.0f})
            for (int a = 0; a < side; ++a)
                for (int b = 0; b < side; ++b) points.push_back({-1.0f + 0.02f * (a + 0.5f), y, -1.0f + 0.02f * (b + 0.5f)});
        const float sigma = 1e-4f;  // tau = 10,000 * 1e-4 / 4 = 0.25 a layer
        std::vector<float> cross(points.size(), sigma);
        const std::size_t upper = std::size_t(side / 2) * side + side / 2;  // near the middle of each layer
        const std::size_t lower = std::size_t(side) * side + upper;
        points.push_back({0.01f, -0.5f, 0.01f});
        cross.push_back(0.0f);
        ShadowGridLimits limits;
        limits.cell = 0.1f;
        const auto t = keyLightTransmittance(points, cross, {0, 1, 0}, limits);
        QVERIFY2(t[upper] > 0.999f, qPrintable(QString::number(t[upper])));  // level with its own layer: lit
        QVERIFY2(std::fabs(t[lower] - std::exp(-0.25f)) < 0.01f, qPrintable(QString::number(t[lower])));
        QVERIFY2(std::fabs(t.back() - std::exp(-0.5f)) < 0.01f, qPrintable(QString::number(t.back())));
        // However dense the smoke, the layer facing the light stays lit.
        std::vector<float> dense(cross.size(), 1.0f);
        dense.back() = 0.0f;
        const auto d = keyLightTransmittance(points, dense, {0, 1, 0}, limits);
        QVERIFY2(d[upper] > 0.999f, qPrintable(QString::number(d[upper])));
        QVERIFY(d[lower] < 1e-6f);
    }

    void theKeyLightOfAScenesTracersDoesNotDependOnTheThreadCount() {
        // A smoke layer over 100,000 random tracers: the sums run in one fixed order, so one
        // thread and two give the same bits.
        RenderLayer smoke;
        smoke.species = Species::Smoke;
        smoke.gain = 0.5f;
        smoke.particleSize = 0.1f;
        smoke.shadow = 1.0f;
        const std::vector<RenderLayer> layers{smoke};
        const Lighting light;  // the default key light and ambient share
        const std::vector<pyro::Vec3> position = slab(100000, 1.0f, 1.0f, 4);
        std::vector<float> fraction(position.size());
        for (std::size_t i = 0; i < fraction.size(); ++i) fraction[i] = float(i % 97) / 96.0f;
        const TracerArrays tracers{position, {}, {}, fraction};
        std::vector<float> one, two;
        {
            pyro::ThreadLimit limit(1);
            one = tracerKeyLight(layers, light, tracers);
        }
        {
            pyro::ThreadLimit limit(2);
            two = tracerKeyLight(layers, light, tracers);
        }
        QCOMPARE(one.size(), position.size());
        QVERIFY(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)) == 0);
        // Some tracers lie in shadow, and none is darker than no light at all.
        QVERIFY(*std::min_element(one.begin(), one.end()) < 0.5f);
        QVERIFY(*std::min_element(one.begin(), one.end()) >= 0.0f);
        // With the ambient share at 1 nothing is computed.
        Lighting open;
        open.ambient = 1.0f;
        QVERIFY(tracerKeyLight(layers, open, tracers).empty());
    }

    void nothingShadesWhatLiesAboveOrBesideTheCloud() {
        const auto cloud = slab(5000, 0.5f, 0.2f, 3);
        std::vector<pyro::Vec3> points = cloud;
        std::vector<float> cross(cloud.size(), 1e-3f);
        points.push_back({0, 1.0f, 0});     // above
        points.push_back({3.0f, 0.1f, 0});  // beside, at the slab's height
        points.push_back({0, -1.0f, 0});    // below: in its shadow
        points.push_back({1e30f, 0, 0});    // far away (finite)
        points.push_back({std::nanf(""), 0, 0});
        cross.insert(cross.end(), 5, 0.0f);
        const auto t = keyLightTransmittance(points, cross, {0, 2, 0});  // any length
        const std::size_t k = cloud.size();
        QCOMPARE(t[k], 1.0f);
        QCOMPARE(t[k + 1], 1.0f);
        QVERIFY(t[k + 2] < 0.05f);
        QCOMPARE(t[k + 3], 1.0f);
        QCOMPARE(t[k + 4], 1.0f);
        for (float v : t) QVERIFY(v > 0.0f || v == 0.0f);  // finite, never NaN
    }

    void noCastersOrNoDirectionLeaveEverythingLit() {
        const std::vector<pyro::Vec3> points = {{0, 0, 0}, {0, -1, 0}};
        for (float v : keyLightTransmittance(points, std::vector<float>{0.0f, 0.0f}, {0, 1, 0})) QCOMPARE(v, 1.0f);
        for (float v : keyLightTransmittance(points, std::vector<float>{1.0f, 0.0f}, {0, 0, 0})) QCOMPARE(v, 1.0f);
        QVERIFY(keyLightTransmittance({}, {}, {0, 1, 0}).empty());
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, keyLightTransmittance(points, std::vector<float>{1.0f}, {0, 1, 0}));
    }

    void aSpritesCrossSectionIsItsOpacityOverItsDisc() {
        // The particle shader's profile m = (1 - r^2)^2 at the fraction r of the radius R,
        // integrated numerically: a * integral of m 2 pi rho d rho over [0, R].
        const float a = 0.6f, size = 0.3f, R = 0.5f * size;
        double integral = 0.0;
        const int steps = 20000;
        for (int k = 0; k < steps; ++k) {
            const double rho = (k + 0.5) * R / steps, r = rho / R;
            integral += (1.0 - r * r) * (1.0 - r * r) * 2.0 * 3.14159265358979 * rho * (R / steps);
        }
        QVERIFY(std::fabs(spriteCrossSection(a, size) / (a * integral) - 1.0) < 1e-4);
        QCOMPARE(spriteCrossSection(0.0f, size), 0.0f);
        QCOMPARE(spriteCrossSection(std::nanf(""), size), 0.0f);
        QCOMPARE(spriteCrossSection(2.0f, size), spriteCrossSection(1.0f, size));  // opacity is at most 1
    }

    void theScatteredLightIsFullInTheOpenAndDimButNotBlackDeepInside() {
        QCOMPARE(keyLightReaching(1.0f), 1.0f);
        QCOMPARE(keyLightReaching(0.0f), 0.0f);
        float previous = 0.0f;
        for (int k = 1; k <= 100; ++k) {
            const float t = float(k) / 100.0f;
            const float light = keyLightReaching(t);
            QVERIFY(light >= previous);  // more transmittance, more light
            QVERIFY(light >= t - 1e-6f);  // scattering only adds light
            previous = light;
        }
        // Deep inside (optical depth 8) single scattering leaves 3.4e-4 of the light; the octaves
        // keep 2.5%, over 70 times as much.
        QVERIFY(keyLightReaching(std::exp(-8.0f)) > 50.0f * std::exp(-8.0f));
        QCOMPARE(keyLightReaching(std::nanf("")), 1.0f);
    }
};

QTEST_APPLESS_MAIN(SelfShadowTest)
#include "self_shadowing_test.moc"
