// The viewport's CPU preparation: back-to-front order for the view, culling of tracers that no
// layer shows, and the fire light at the emission-weighted centroid.
#include <QtTest/QtTest>

#include <atomic>
#include <cmath>
#include <cstring>
#include <iterator>

#include "frame_prep.h"
#include "synthetic_fire.h"

using namespace pyro::app;
using pyro::nodes::BlendMode;
using pyro::nodes::RenderLayer;
using pyro::nodes::Species;

namespace {
RenderLayer layer(Species s, BlendMode b, float gain) {
    RenderLayer L;
    L.species = s;
    L.blend = b;
    L.gain = gain;
    L.color = {1.0f, 0.5f, 0.2f};
    return L;
}
}  // namespace

class FramePrepTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // A tracer under a slab of smoke gets the key light Beer-Lambert's law leaves it, through the
    // octave approximation of the scattered light; one above the slab gets all of it; with the
    // ambient share at 1 nothing is computed.
    void aSpriteUnderSmokeCarriesTheKeyLightTheSlabLeavesIt() {
        auto s = std::make_shared<FrameSnapshot>();
        RenderLayer smoke = layer(Species::Smoke, BlendMode::Alpha, 0.01f);  // opacity 0.01 at fraction 1
        smoke.particleSize = 0.1f;
        smoke.shadow = 1.0f;
        s->layers = {smoke};
        s->lighting.keyDirection = {0, 1, 0};
        s->lighting.ambient = 0.3f;
        // 40,000 sprites in a slab over S = 1 m^2 (about 130 above each probe's cell), 25 faint
        // probes under its middle, one above it.
        const std::size_t n = 40000;
        std::uint32_t h = 12345;
        auto unit = [&] { h = h * 1664525u + 1013904223u; return float(h >> 8) / 16777216.0f; };
        for (std::size_t i = 0; i < n; ++i) s->tracerPosition.push_back({unit() - 0.5f, 0.2f * unit(), unit() - 0.5f});
        s->tracerSmoke.assign(n, 1.0f);
        for (int a = 0; a < 5; ++a)
            for (int b = 0; b < 5; ++b) s->tracerPosition.push_back({-0.2f + 0.1f * a, -0.5f, -0.2f + 0.1f * b});
        const pyro::Vec3 above{0, 1.0f, 0};
        s->tracerPosition.push_back(above);
        s->tracerSmoke.resize(s->tracerPosition.size(), 0.2f);  // probes: visible, shading themselves little
        auto p = prepareFrame(s, {{0, 0, 5}, {0, 0, -1}}, {});
        QVERIFY(p->selfShadowed);
        double sumBelow = 0;
        int probes = 0;
        float lightAbove = -1;
        for (const SpriteInstance& sp : p->sprites) {
            if (sp.tracer.y == -0.5f) { sumBelow += sp.keyLight; ++probes; }
            if (sp.tracer.y == above.y) lightAbove = sp.keyLight;
        }
        QCOMPARE(probes, 25);
        QVERIFY2(lightAbove > 0.999f, qPrintable(QString::number(lightAbove)));
        // sigma_i = a pi (d_i / 2)^2 / 3 with the sprite diameters d_i = 0.1 m (0.85 + 0.3 u),
        // E[(0.85 + 0.3 u)^2] = 1.0075 for u uniform.
        const double tau = double(n) * 0.01 * 3.14159265 * 0.05 * 0.05 / 3.0 * 1.0075 / 1.0;
        const double expected = pyro::nodes::keyLightReaching(float(std::exp(-tau)));
        const double below = sumBelow / probes;
        QVERIFY2(std::fabs(below / expected - 1.0) < 0.05,
                 qPrintable(QString("below the slab %1, Beer-Lambert %2").arg(below).arg(expected)));
        auto open = std::make_shared<FrameSnapshot>(*s);
        open->lighting.ambient = 1.0f;  // the shadows are filled: not computed
        auto q = prepareFrame(open, {{0, 0, 5}, {0, 0, -1}}, {});
        QVERIFY(!q->selfShadowed);
        for (const SpriteInstance& sp : q->sprites) QCOMPARE(sp.keyLight, 1.0f);
    }

    void preparedTracersAreOrderedBackToFront() {
        auto s = makeSyntheticFire(20000, 7);
        const ViewKey views[] = {{{0, 0.5f, 3}, {0, 0, -1}},
                                 {{3, 2, 0}, pyro::normalized(pyro::Vec3{-3, -1.5f, 0})},
                                 {{0, 5, 0}, {0, -1, 0}}};
        for (const ViewKey& v : views) {
            auto p = prepareFrame(s, v, {});
            QVERIFY(!p->tracers.empty());
            for (std::size_t i = 1; i < p->tracers.size(); ++i) {
                const auto& a = p->tracers[i - 1];
                const auto& b = p->tracers[i];
                const float da = pyro::dot(pyro::Vec3{a.x, a.y, a.z} - v.eye, v.forward);
                const float db = pyro::dot(pyro::Vec3{b.x, b.y, b.z} - v.eye, v.forward);
                QVERIFY2(da >= db, "a nearer tracer is drawn before a farther one");
            }
        }
    }

    void tracersNoLayerShowsAreCulled() {
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {layer(Species::Smoke, BlendMode::Alpha, 1.0f)};
        // 0: visible smoke; 1: only flame (no flame layer); 2: NaN position; 3: negligible smoke.
        s->tracerPosition = {{0, 0, 0}, {1, 0, 0}, {std::nanf(""), 0, 0}, {2, 0, 0}};
        s->tracerSmoke = {0.5f, 0.0f, 0.5f, 1e-4f};
        s->tracerFlame = {0.0f, 1.0f, 0.0f, 0.0f};
        auto p = prepareFrame(s, {}, {});
        QCOMPARE(p->tracers.size(), std::size_t(1));
        QCOMPARE(p->tracers[0].x, 0.0f);
        QCOMPARE(p->culled, std::size_t(3));
    }

    // A tracer is drawn once per layer it is visible in, and in no other: its sprites follow
    // the tracers' back-to-front order, each tracer's in layer order (so blending is unchanged).
    void aTracerGetsASpriteInEachLayerItIsVisibleInAndNoOther() {
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {layer(Species::Fuel, BlendMode::Alpha, 1.0f), layer(Species::Flame, BlendMode::Additive, 1.0f),
                     layer(Species::Smoke, BlendMode::Alpha, 1.0f)};
        // Eye at z = +10 looking down -z: the tracer at z = -2 is the farthest.
        // 0 (z 0): flame and smoke; 1 (z -2): fuel only; 2 (z 1): all three; 3: none visible.
        s->tracerPosition = {{0, 0, 0}, {0, 0, -2}, {0, 0, 1}, {0, 0, 2}};
        s->tracerFuel = {0.0f, 0.9f, 0.5f, 0.0f};
        s->tracerFlame = {0.6f, 0.0f, 0.5f, 1e-4f};
        s->tracerSmoke = {0.3f, 0.0f, 0.5f, 0.0f};
        auto p = prepareFrame(s, {{0, 0, 10}, {0, 0, -1}}, {});
        QCOMPARE(p->tracers.size(), std::size_t(3));
        const std::pair<float, std::uint32_t> want[] = {{-2, 0}, {0, 1}, {0, 2}, {1, 0}, {1, 1}, {1, 2}};
        QCOMPARE(p->sprites.size(), std::size(want));
        for (std::size_t k = 0; k < std::size(want); ++k) {
            QCOMPARE(p->sprites[k].tracer.z, want[k].first);
            QCOMPARE(p->sprites[k].layer, want[k].second);
        }
    }

    // The viewport draws points only when the nearest sprite fits in one: the preparer records
    // the distance from the eye to the nearest drawn tracer, and a nearer culled one (invisible in
    // every layer, or not finite) does not count.
    void theNearestDrawnTracersDistanceIsRecorded() {
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {layer(Species::Smoke, BlendMode::Alpha, 1.0f)};
        // Eye at z = +10: drawn tracers 4, 5 and 12 m away; a culled one (no smoke) 1 m away
        // and a NaN one.
        s->tracerPosition = {{0, 4, 10}, {3, 0, 6}, {0, 0, 9}, {std::nanf(""), 0, 9}, {0, 0, -2}};
        s->tracerSmoke = {0.5f, 0.5f, 0.0f, 0.5f, 0.5f};
        auto p = prepareFrame(s, {{0, 0, 10}, {0, 0, -1}}, {});
        QCOMPARE(p->tracers.size(), std::size_t(3));
        QCOMPARE(p->nearestDistance, 4.0f);  // (0, 4, 10): 4 m beside the eye; (3, 0, 6): 5 m
        auto none = prepareFrame(std::make_shared<FrameSnapshot>(), {}, {});
        QVERIFY(std::isinf(none->nearestDistance));
    }

    // The shader collapses a sprite whose strength is under 1/512 (shaders.cpp); the cull uses
    // the same strength, so it never drops a sprite the shader would draw.
    void theLayerStrengthIsTheShadersOpacityOrBrightestLight() {
        RenderLayer smoke = layer(Species::Smoke, BlendMode::Alpha, 4.0f);
        QCOMPARE(layerStrength(smoke, 0.1f), 0.4f);   // opacity f * gain
        QCOMPARE(layerStrength(smoke, 0.5f), 1.0f);   // at most opaque
        QCOMPARE(layerStrength(smoke, -1.0f), 0.0f);  // a fraction below 0 counts as 0
        RenderLayer flame = layer(Species::Flame, BlendMode::Additive, 0.5f);  // colour (1, 0.5, 0.2)
        QCOMPARE(layerStrength(flame, 0.5f), 0.25f);  // f * gain * brightest channel
        flame.colorMode = pyro::nodes::ColorMode::TemperatureRamp;               // brightest channel 1
        QCOMPARE(layerStrength(flame, 0.5f), 0.25f);
        flame.gain = std::nanf("");
        QCOMPARE(layerStrength(flame, 0.5f), 0.0f);   // a NaN gain draws nothing (as the widget does)
    }

    void missingArraysReadAsZeroAndNeverCrash() {
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {layer(Species::Flame, BlendMode::Additive, 1.0f)};
        s->tracerPosition.assign(10, {0, 0, 0});
        s->tracerFlame.assign(3, 1.0f);  // shorter than positions
        auto p = prepareFrame(s, {}, {});
        QCOMPARE(p->tracers.size(), std::size_t(3));
        auto empty = prepareFrame(nullptr, {}, {});
        QVERIFY(empty->tracers.empty());
    }

    void theFireLightSitsAtTheFlameWeightedCentroid() {
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {layer(Species::Flame, BlendMode::Additive, 1.0f), layer(Species::Smoke, BlendMode::Alpha, 1.0f)};
        // Flame 3 at x=0 and 1 at x=4: centroid x = (3*0 + 1*4)/4 = 1. Smoke elsewhere must not pull it.
        s->tracerPosition = {{0, 1, 0}, {4, 1, 0}, {-10, 5, 0}};
        s->tracerFlame = {0.75f, 0.25f, 0.0f};
        s->tracerSmoke = {0.0f, 0.0f, 1.0f};
        auto p = prepareFrame(s, {}, {});
        QVERIFY(std::abs(p->lightPosition.x - 1.0f) < 1e-5f);
        QVERIFY(std::abs(p->lightPosition.y - 1.0f) < 1e-5f);
        // RMS distance from the centroid: sqrt((0.75*1 + 0.25*9)/1) = sqrt(3).
        QVERIFY(std::abs(p->flameSpread - std::sqrt(3.0f)) < 1e-4f);
        QVERIFY(p->lightStrength > 0.0f && p->lightStrength < 1.0f);

        s->tracerFlame = {0.0f, 0.0f, 0.0f};
        auto dark = prepareFrame(s, {}, {});
        QCOMPARE(dark->lightStrength, 0.0f);
    }

    void debugGeometryIsBuiltOnlyWhenAsked() {
        auto s = makeSyntheticFire(100);
        s->vortonPosition = {{0, 0, 0}, {0, 1, 0}};
        s->vortonVorticity = {{0, 0, 2}, {3, 4, 0}};
        pyro::GridShape g;
        g.nx = g.ny = g.nz = 4;
        g.spacing = {0.5f, 0.5f, 0.5f};
        s->velocity.reset(g, pyro::Vec3{0, 1, 0});
        auto none = prepareFrame(s, {}, {});
        QVERIFY(none->vortonPoints.empty());
        QVERIFY(none->sliceLines.empty());
        auto dbg = prepareFrame(s, {}, {true, true});
        QCOMPARE(dbg->vortonPoints.size(), std::size_t(8));
        QCOMPARE(dbg->maxVorticity, 5.0f);  // |(3,4,0)|
        QCOMPARE(dbg->maxSliceSpeed, 1.0f);
        // Outline (4 lines) plus one arrow (3 lines) per grid point of the slice.
        QCOMPARE(dbg->sliceLines.size() / 6, std::size_t(8 + 16 * 6));
    }

    void preparationIsDeterministic() {
        auto s = makeSyntheticFire(50000, 3);
        const ViewKey v{{1, 1, 3}, pyro::normalized(pyro::Vec3{-1, -0.3f, -3})};
        auto a = prepareFrame(s, v, {});
        auto b = prepareFrame(s, v, {});
        QCOMPARE(a->tracers.size(), b->tracers.size());
        QVERIFY(std::memcmp(a->tracers.data(), b->tracers.data(), a->tracers.size() * sizeof(TracerInstance)) == 0);
    }

    void thePreparerDeliversTheNewestRequest() {
        std::atomic<int> ready{0};
        FramePreparer prep([&] { ++ready; });
        auto s1 = makeSyntheticFire(1000, 1);
        auto s2 = makeSyntheticFire(2000, 2);
        prep.request(s1, {}, {});
        prep.request(s2, {}, {});
        std::shared_ptr<const PreparedFrame> got;
        QTRY_VERIFY_WITH_TIMEOUT(!prep.busy(), 10000);
        got = prep.take();
        QVERIFY(got);
        QCOMPARE(got->snapshot, std::shared_ptr<const FrameSnapshot>(s2));
        QVERIFY(ready.load() >= 1);
        QVERIFY(!prep.take());  // taken once
    }
};

QTEST_GUILESS_MAIN(FramePrepTest)
#include "test_frame_prep.moc"
