// Viewport pixel tests on synthetic snapshots (independent of the solver's tuning). Each
// expected value follows from the compositing law the layer claims to use:
//   additive:  C = C_bg + sum_i c_i            (two coincident sprites give twice one)
//   blended:   C = c a + C_bg (1 - a)          ("over", applied back to front)
// at a sprite's centre, where its soft profile is 1. Images are written to
// <build>/viewport-test-images/ for people to look at.
#include <QtTest/QtTest>

#include <QDir>

#include "simulation_controller.h"
#include "viewport_widget.h"

using namespace pyro::app;
using pyro::nodes::BlendMode;
using pyro::nodes::ColorMode;
using pyro::nodes::RenderLayer;
using pyro::nodes::Species;

namespace {

const QSize kSize(320, 240);
constexpr int kTol = 4;  // 8-bit levels: quantisation and the sprite profile's slope at the centre pixel

RenderLayer makeLayer(Species s, BlendMode b, pyro::nodes::Color c, float gain, float size = 0.3f) {
    RenderLayer L;
    L.name = "test";
    L.species = s;
    L.blend = b;
    L.colorMode = ColorMode::Constant;
    L.color = c;
    L.gain = gain;
    L.particleSize = size;
    L.shadow = 0.0f;  // these tests are about blending; selfShadowing has its own
    return L;
}

struct Rgb {
    int r, g, b, a;
};

Rgb pixelAt(const QImage& img, QPointF p) {
    const QColor c = img.pixelColor(int(std::floor(p.x())), int(std::floor(p.y())));
    return {c.red(), c.green(), c.blue(), c.alpha()};
}

void save(const QImage& img, const QString& name) {
    const QString dir = QStringLiteral(PYROGRAPH_BINARY_DIR) + "/viewport-test-images";
    QDir().mkpath(dir);
    img.save(dir + "/" + name + ".png");
}

QString str(Rgb c) { return QStringLiteral("(%1,%2,%3,%4)").arg(c.r).arg(c.g).arg(c.b).arg(c.a); }

bool near(int v, double expected, int tol = kTol) { return std::abs(double(v) - expected) <= tol; }

// The largest difference of any channel (red, green, blue, alpha) at any pixel of two images
// of one size, in 8-bit levels.
int largestDifference(const QImage& a, const QImage& b) {
    int worst = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const QColor p = a.pixelColor(x, y), q = b.pixelColor(x, y);
            worst = std::max({worst, std::abs(p.red() - q.red()), std::abs(p.green() - q.green()),
                              std::abs(p.blue() - q.blue()), std::abs(p.alpha() - q.alpha())});
        }
    return worst;
}

// A dense cloud of a casting layer 3 m above the left of two smoke puffs, out of view, with the
// key light straight above: the left puff is in full shadow, the right one in the open.
constexpr float kShadowGain = 0.6f, kShadowGrey = 0.5f;
const pyro::Vec3 kShaded{-0.4f, 0, 0}, kLit{0.4f, 0, 0};
std::shared_ptr<FrameSnapshot> shadowScene(float ambient) {
    auto s = std::make_shared<FrameSnapshot>();
    RenderLayer caster = makeLayer(Species::Fuel, BlendMode::Alpha, {1, 1, 1}, 1.0f);
    caster.shadow = 100.0f;
    s->layers = {makeLayer(Species::Smoke, BlendMode::Alpha, {kShadowGrey, kShadowGrey, kShadowGrey}, kShadowGain),
                 caster};
    s->lighting.keyDirection = {0, 2, 0};
    s->lighting.ambient = ambient;
    s->tracerPosition = {kShaded, kLit};
    s->tracerSmoke = {1.0f, 1.0f};
    s->tracerFuel = {0.0f, 0.0f};
    for (int k = 0; k < 50; ++k) {
        s->tracerPosition.push_back({-0.4f + 0.002f * float(k % 7), 3.0f + 0.01f * float(k), 0});
        s->tracerSmoke.push_back(0.0f);
        s->tracerFuel.push_back(1.0f);
    }
    return s;
}

}  // namespace

class PixelTest : public QObject {
    Q_OBJECT
    ViewportWidget* w = nullptr;

    QImage render(std::shared_ptr<FrameSnapshot> s, bool transparent = false) {
        w->setSnapshot(std::move(s));
        return w->renderImage(kSize, transparent).convertToFormat(QImage::Format_RGBA8888_Premultiplied);
    }

private Q_SLOTS:
    void initTestCase() {
        w = new ViewportWidget;
        w->resize(kSize);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w));
        QVERIFY2(w->stats().glOk, "no OpenGL 3.3 core context (run under xvfb-run)");
        w->setShowGround(false);
        w->setShowOverlay(false);
    }
    void init() {
        w->setBackgroundColor(Qt::black);
        // Eye on +z, 2 m from the origin, looking down -z.
        w->setCamera(QVector3D(0, 0, 0), 2.0f, 0.0f, 0.0f);
    }
    void cleanupTestCase() { delete w; }

    void theFlameLayerIsWarmAndAdditive() {
        auto s = std::make_shared<FrameSnapshot>();
        const pyro::nodes::Color orange{1.0f, 0.5f, 0.15f};
        const float gain = 0.35f;
        s->layers = {makeLayer(Species::Flame, BlendMode::Additive, orange, gain)};
        const pyro::Vec3 single{-0.4f, 0, 0}, pair{0.4f, 0, 0};
        s->tracerPosition = {single, pair, pair};
        s->tracerFlame = {1.0f, 1.0f, 1.0f};
        const QImage img = render(s);
        save(img, "flame_additive");
        QVERIFY(!img.isNull());
        const Rgb one = pixelAt(img, w->project(single, kSize));
        const Rgb two = pixelAt(img, w->project(pair, kSize));
        const Rgb bg = pixelAt(img, QPointF(5, 5));
        QVERIFY2(bg.r == 0 && bg.g == 0 && bg.b == 0, qPrintable(str(bg)));
        // Warm: R > G > B, at the level the layer's colour and gain say.
        QVERIFY2(one.r > one.g && one.g > one.b, qPrintable(str(one)));
        QVERIFY2(near(one.r, 255.0 * gain * orange.r) && near(one.g, 255.0 * gain * orange.g) &&
                     near(one.b, 255.0 * gain * orange.b),
                 qPrintable(str(one)));
        // Additive: where two sprites overlap the light is twice one sprite's.
        QVERIFY2(two.r > one.r && two.g > one.g && two.b > one.b, qPrintable(str(one) + " vs " + str(two)));
        QVERIFY2(near(two.r, 2.0 * one.r) && near(two.g, 2.0 * one.g) && near(two.b, 2.0 * one.b),
                 qPrintable(str(one) + " vs " + str(two)));
        QVERIFY2(two.r > two.g && two.g > two.b, qPrintable(str(two)));
    }

    void smokeIsGrey() {
        const float gain = 0.6f, grey = 0.5f;
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Smoke, BlendMode::Alpha, {grey, grey, grey}, gain)};
        const pyro::Vec3 p{0, 0, 0};
        s->tracerPosition = {p};
        s->tracerSmoke = {1.0f};
        for (const int bgLevel : {0, 255}) {
            w->setBackgroundColor(QColor(bgLevel, bgLevel, bgLevel));
            const QImage img = render(s);
            save(img, QStringLiteral("smoke_grey_bg%1").arg(bgLevel));
            const Rgb c = pixelAt(img, w->project(p, kSize));
            QVERIFY2(std::abs(c.r - c.g) <= 2 && std::abs(c.g - c.b) <= 2, qPrintable(str(c)));
            const double expected = 255.0 * grey * gain + bgLevel * (1.0 - gain);
            QVERIFY2(near(c.r, expected), qPrintable(str(c) + QStringLiteral(" expected %1").arg(expected)));
            if (bgLevel == 0) QVERIFY(c.r > 0);      // lighter than a black background
            if (bgLevel == 255) QVERIFY(c.r < 255);  // darker than a white one
        }
    }

    void smokeInFullShadowIsLitByTheAmbientShareAlone() {
        const float ambient = 0.3f;
        auto s = shadowScene(ambient);
        const QImage img = render(s);
        save(img, "smoke_in_shadow");
        const Rgb a = pixelAt(img, w->project(kShaded, kSize)), b = pixelAt(img, w->project(kLit, kSize));
        const double full = 255.0 * kShadowGrey * kShadowGain;
        QVERIFY2(near(b.r, full) && near(b.b, full), qPrintable(str(b) + QStringLiteral(" expected %1").arg(full)));
        QVERIFY2(near(a.r, full * ambient) && near(a.b, full * ambient),
                 qPrintable(str(a) + QStringLiteral(" expected %1").arg(full * ambient)));
        // With the ambient share at 1 the shadow is gone.
        const Rgb c = pixelAt(render(shadowScene(1.0f)), w->project(kShaded, kSize));
        QVERIFY2(near(c.r, full), qPrintable(str(c)));
    }

    void theKeyLightAndTheSkyColourTheLitAndTheShadowedSmoke() {
        // Lit: ambient * sky + (1 - ambient) * key; in full shadow: ambient * sky, per channel.
        const float ambient = 0.3f;
        const pyro::nodes::Color key{1.0f, 0.5f, 0.25f}, sky{0.25f, 0.5f, 1.0f};
        auto s = shadowScene(ambient);
        s->lighting.keyColor = key;
        s->lighting.skyColor = sky;
        const QImage img = render(s);
        save(img, "smoke_coloured_light");
        const Rgb a = pixelAt(img, w->project(kShaded, kSize)), b = pixelAt(img, w->project(kLit, kSize));
        const double full = 255.0 * kShadowGrey * kShadowGain;
        auto lit = [&](float k, float c) { return full * (ambient * c + (1.0f - ambient) * k); };
        QVERIFY2(near(b.r, lit(key.r, sky.r)) && near(b.g, lit(key.g, sky.g)) && near(b.b, lit(key.b, sky.b)),
                 qPrintable(str(b) + QStringLiteral(" expected %1 %2 %3").arg(lit(key.r, sky.r)).arg(lit(key.g, sky.g)).arg(lit(key.b, sky.b))));
        QVERIFY2(near(a.r, full * ambient * sky.r) && near(a.g, full * ambient * sky.g) && near(a.b, full * ambient * sky.b),
                 qPrintable(str(a)));
    }

    void blendedLayersAreDrawnBackToFront() {
        // A red fuel puff and a blue smoke puff on the view axis, 1 m apart, listed near-first.
        const float gain = 0.9f;
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Fuel, BlendMode::Alpha, {1, 0, 0}, gain),
                     makeLayer(Species::Smoke, BlendMode::Alpha, {0, 0, 1}, gain)};
        const pyro::Vec3 red{0, 0, 0.5f}, blue{0, 0, -0.5f};
        s->tracerPosition = {red, blue};
        s->tracerFuel = {1.0f, 0.0f};
        s->tracerSmoke = {0.0f, 1.0f};
        const double front = 255.0 * gain, behind = 255.0 * gain * (1.0 - gain);

        const QImage fromFront = render(s);  // eye at +z: red is nearer
        save(fromFront, "back_to_front_red_near");
        const Rgb a = pixelAt(fromFront, w->project(red, kSize));
        QVERIFY2(near(a.r, front) && near(a.b, behind) && a.g <= 2, qPrintable(str(a)));

        w->setCamera(QVector3D(0, 0, 0), 2.0f, 180.0f, 0.0f);  // eye at -z: blue is nearer
        const QImage fromBack = render(s);
        save(fromBack, "back_to_front_blue_near");
        const Rgb b = pixelAt(fromBack, w->project(blue, kSize));
        QVERIFY2(near(b.b, front) && near(b.r, behind) && b.g <= 2, qPrintable(str(b)));
    }

    void aSmokePuffInFrontHidesTheFlameBehindIt() {
        // Additive and blended layers share one back-to-front pass: smoke in front of a flame
        // attenuates it by (1 - a); the flame is not simply added on top afterwards.
        const float smokeGain = 0.8f, flameGain = 0.5f;
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Flame, BlendMode::Additive, {1.0f, 0.5f, 0.15f}, flameGain),
                     makeLayer(Species::Smoke, BlendMode::Alpha, {0.2f, 0.2f, 0.2f}, smokeGain)};
        const pyro::Vec3 flame{0, 0, -0.5f}, smoke{0, 0, 0.5f};
        s->tracerPosition = {smoke, flame};
        s->tracerFlame = {0.0f, 1.0f};
        s->tracerSmoke = {1.0f, 0.0f};
        const QImage img = render(s);
        save(img, "smoke_hides_flame");
        const Rgb c = pixelAt(img, w->project(smoke, kSize));
        const double r = 255.0 * (0.2 * smokeGain + flameGain * 1.0 * (1.0 - smokeGain));
        const double b = 255.0 * (0.2 * smokeGain + flameGain * 0.15 * (1.0 - smokeGain));
        QVERIFY2(near(c.r, r) && near(c.b, b), qPrintable(str(c) + QStringLiteral(" expected r %1 b %2").arg(r).arg(b)));
    }

    // A flame's blue is the light of its reaction zone, where fuel burns: the band at the ramp's
    // low end is weighted by the fuel's share of fuel and flame, so flame that has cooled to
    // that temperature with its fuel spent glows dim red, exactly as with no blue core at all.
    void theTemperatureRampGlowsWarmWithABlueCoreWhereFuelBurns() {
        RenderLayer L = makeLayer(Species::Flame, BlendMode::Additive, {1, 1, 1}, 0.8f);
        L.colorMode = ColorMode::TemperatureRamp;
        L.rampLow = 600.0f;
        L.rampHigh = 1800.0f;
        L.blueCore = true;
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {L};
        const pyro::Vec3 burning{-0.6f, 0, 0}, spent{0, 0, 0}, hot{0.6f, 0, 0};
        s->tracerPosition = {burning, spent, hot};
        s->tracerFuel = {0.5f, 0.0f, 0.0f};
        s->tracerFlame = {1.0f, 1.0f, 1.0f};
        s->tracerTemperature = {600.0f, 600.0f, 1300.0f};
        QImage img = render(s);
        save(img, "ramp_blue_core");
        const Rgb core = pixelAt(img, w->project(burning, kSize));
        const Rgb cooled = pixelAt(img, w->project(spent, kSize));
        const Rgb body = pixelAt(img, w->project(hot, kSize));
        QVERIFY2(core.b > core.r && core.b > core.g, qPrintable(str(core)));
        QVERIFY2(cooled.r > cooled.g && cooled.g >= cooled.b && cooled.r > 2 * cooled.b + 10, qPrintable(str(cooled)));
        QVERIFY2(body.r > body.g && body.g > body.b, qPrintable(str(body)));
        // Without the blue core the activation temperature glows dim red, still warm, burning or not.
        auto s2 = std::make_shared<FrameSnapshot>(*s);
        s2->layers[0].blueCore = false;
        img = render(s2);
        const Rgb red = pixelAt(img, w->project(burning, kSize));
        const Rgb redSpent = pixelAt(img, w->project(spent, kSize));
        QVERIFY2(red.r > red.g && red.g >= red.b && red.r > 2 * red.b + 10, qPrintable(str(red)));
        QVERIFY2(near(redSpent.r, cooled.r, 2) && near(redSpent.g, cooled.g, 2) && near(redSpent.b, cooled.b, 2),
                 qPrintable(str(redSpent) + " vs " + str(cooled)));
        // Hotter is brighter (a blackbody ramp rises monotonically in luminance).
        QVERIFY(body.r + body.g + body.b > red.r + red.g + red.b);
    }

    void aTransparentRenderKeepsPremultipliedAlpha() {
        const float gain = 0.6f, grey = 0.5f;
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Smoke, BlendMode::Alpha, {grey, grey, grey}, gain),
                     makeLayer(Species::Flame, BlendMode::Additive, {1.0f, 0.5f, 0.15f}, 0.5f)};
        const pyro::Vec3 smoke{-0.4f, 0, 0}, flame{0.4f, 0, 0};
        s->tracerPosition = {smoke, flame};
        s->tracerSmoke = {1.0f, 0.0f};
        s->tracerFlame = {0.0f, 1.0f};
        w->setBackgroundColor(Qt::white);  // must not leak into a transparent render
        w->setSnapshot(s);
        const QImage raw = w->renderImage(kSize, true);
        QVERIFY(raw.format() == QImage::Format_RGBA8888_Premultiplied ||
                raw.format() == QImage::Format_ARGB32_Premultiplied);
        const QImage img = raw.convertToFormat(QImage::Format_RGBA8888_Premultiplied);
        save(img, "transparent_premultiplied");
        const QRgb corner = img.pixel(3, 3);
        QCOMPARE(qAlpha(corner), 0);
        // Premultiplied: stored colour = c * a.
        const QPointF ps = w->project(smoke, kSize);
        const QRgb sp = img.pixel(int(ps.x()), int(ps.y()));
        QVERIFY2(near(qAlpha(sp), 255.0 * gain), qPrintable(QString::number(qAlpha(sp))));
        QVERIFY2(near(qRed(sp), 255.0 * grey * gain), qPrintable(QString::number(qRed(sp))));
        // Additive sprites write their colour and a coverage of max(RGB), so sheets keep the glow.
        const QPointF pf = w->project(flame, kSize);
        const QRgb fp = img.pixel(int(pf.x()), int(pf.y()));
        QVERIFY2(near(qRed(fp), 255.0 * 0.5) && near(qAlpha(fp), 255.0 * 0.5),
                 qPrintable(QStringLiteral("%1 %2").arg(qRed(fp)).arg(qAlpha(fp))));
    }

    void theFireLightLightsTheSpheres() {
        w->setShowGround(false);
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Flame, BlendMode::Additive, {1.0f, 0.5f, 0.15f}, 1.0f, 0.08f)};
        pyro::BodyState ball;
        ball.position = {0, 0, 0};
        ball.radius = 0.3f;
        s->bodies = {ball};
        const pyro::Vec3 fire{0.9f, 0, 0.3f};
        s->tracerPosition.assign(200, fire);
        s->tracerFlame.assign(200, 1.0f);
        const pyro::Vec3 lit = pyro::normalized(pyro::Vec3{1, 0, 1}) * ball.radius;   // faces the fire
        const pyro::Vec3 away = pyro::normalized(pyro::Vec3{-1, 0, 1}) * ball.radius; // faces away
        const QImage img = render(s);
        save(img, "fire_lights_sphere");
        const Rgb onLit = pixelAt(img, w->project(lit, kSize));
        const Rgb onAway = pixelAt(img, w->project(away, kSize));
        auto dark = std::make_shared<FrameSnapshot>(*s);
        dark->tracerFlame.assign(200, 0.0f);
        const QImage darkImg = render(dark);
        save(darkImg, "no_fire_sphere");
        const Rgb unlit = pixelAt(darkImg, w->project(lit, kSize));
        QVERIFY2(onLit.r > unlit.r + 30, qPrintable(str(onLit) + " vs " + str(unlit)));
        QVERIFY2(onLit.r > onLit.b + 20, qPrintable(str(onLit)));  // the light is orange
        QVERIFY2(onLit.r > onAway.r + 20, qPrintable(str(onLit) + " vs " + str(onAway)));
        QVERIFY(unlit.r > 0);  // spheres are visible without a fire too
    }

    // The widget's own frame, as drawn at its preview resolution.
    // Empty when the frame never settles (the caller's checks then fail).
    QImage grabFrame(std::shared_ptr<FrameSnapshot> s) {
        w->setSnapshot(std::move(s));
        if (!QTest::qWaitFor([&] { return !w->preparing(); }, 10000)) return {};
        (void)w->grabFramebuffer();  // takes the prepared frame and uploads it
        if (!QTest::qWaitFor([&] { return w->preparationIdle(); }, 10000)) return {};
        return w->grabFramebuffer().convertToFormat(QImage::Format_RGBA8888);
    }

    // Bilinear resampling keeps a smooth sprite where it is and keeps its light: at half
    // resolution the red light's centroid stays within a pixel of the full-resolution frame's and
    // its sum within 6% (the coarser grid's sampling error on a sprite about 20 pixels across).
    void aHalfResolutionPreviewShowsTheSameFireScaledUp() {
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Flame, BlendMode::Additive, {1.0f, 0.5f, 0.15f}, 0.5f)};
        s->tracerPosition = {{0.45f, 0.25f, 0.0f}};  // off centre: a misplaced scale would move it
        s->tracerFlame = {1.0f};
        struct Light {
            double sum = 0, x = 0, y = 0;
        };
        auto measure = [](const QImage& img) {
            Light L;
            for (int y = 0; y < img.height(); ++y)
                for (int x = 0; x < img.width(); ++x) {
                    const double r = img.pixelColor(x, y).red();
                    L.sum += r;
                    L.x += r * (x + 0.5);
                    L.y += r * (y + 0.5);
                }
            if (L.sum > 0) {
                L.x /= L.sum;
                L.y /= L.sum;
            }
            return L;
        };
        w->setRenderScale(1.0);
        const QImage full = grabFrame(s);
        QCOMPARE(w->stats().renderSize, full.size());
        w->setRenderScale(0.5);
        const QImage half = grabFrame(s);
        const QSize drawn = w->stats().renderSize;
        w->setRenderScale(1.0);
        save(full, "preview_full");
        save(half, "preview_half");
        QCOMPARE(half.size(), full.size());
        QCOMPARE(drawn, QSize((full.width() + 1) / 2, (full.height() + 1) / 2));
        const Light a = measure(full), b = measure(half);
        QVERIFY2(a.sum > 0, "no light in the full-resolution frame");
        const QPointF at = w->project({0.45f, 0.25f, 0.0f}, full.size());
        QVERIFY2(std::hypot(a.x - at.x(), a.y - at.y()) < 1.0,
                 qPrintable(QStringLiteral("full: centroid (%1, %2), sprite at (%3, %4)").arg(a.x).arg(a.y).arg(at.x()).arg(at.y())));
        QVERIFY2(std::hypot(b.x - a.x, b.y - a.y) < 1.0,
                 qPrintable(QStringLiteral("centroid (%1, %2) at half resolution, (%3, %4) at full")
                                .arg(b.x).arg(b.y).arg(a.x).arg(a.y)));
        QVERIFY2(std::abs(b.sum / a.sum - 1.0) < 0.06,
                 qPrintable(QStringLiteral("light %1 against %2").arg(b.sum).arg(a.sum)));
    }

    // Below full resolution only the particles are drawn small: the ground's grid lines and a
    // body's outline are the full-resolution frame's, to 8-bit rounding (2 levels). Drawn at a
    // quarter, each line would be a run of blocks four pixels wide.
    void aQuarterResolutionPreviewKeepsTheGroundAndBodiesSharp() {
        w->setShowGround(true);
        w->setCamera(QVector3D(0, 0, 0), 2.0f, 30.0f, 25.0f);  // looking down on the ground
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Smoke, BlendMode::Alpha, {0.6f, 0.6f, 0.6f}, 0.8f)};  // no tracers
        pyro::BodyState ball;
        ball.position = {0.3f, 0.3f, 0.0f};
        ball.radius = 0.3f;
        s->bodies = {ball};
        w->setRenderScale(1.0);
        const QImage full = grabFrame(s);
        w->setRenderScale(0.25);
        const QImage quarter = grabFrame(s);
        const QSize drawn = w->stats().renderSize;
        w->setRenderScale(1.0);
        w->setShowGround(false);
        save(full, "opaque_full");
        save(quarter, "opaque_quarter");
        QVERIFY(!full.isNull());
        QCOMPARE(quarter.size(), full.size());
        QVERIFY2(drawn.width() < full.width() / 2, "the particles were not drawn at a quarter");
        int lit = 0;
        for (int y = 0; y < full.height(); ++y)
            for (int x = 0; x < full.width(); ++x) lit += full.pixelColor(x, y) != QColor(Qt::black);
        QVERIFY2(lit > full.width() * full.height() / 4, "the ground and the ball cover little of the frame");
        const int worst = largestDifference(full, quarter);
        QVERIFY2(worst <= 2, qPrintable(QStringLiteral("a pixel differs by %1 levels").arg(worst)));
    }

    // The particles' layer, drawn at a quarter, still composites "over" a body drawn at full
    // size, C = c a + C_body (1 - a), and a puff behind the body stays hidden by it (the
    // particles are depth-tested against the body drawn at their resolution). The tolerance adds
    // 2 levels to kTol for the coarser sampling of the sprite's profile at its centre.
    void aQuarterResolutionPreviewCompositesSmokeOverABody() {
        const float gain = 0.6f, grey = 0.5f;
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Smoke, BlendMode::Alpha, {grey, grey, grey}, gain)};
        pyro::BodyState ball;
        ball.position = {0, 0, 0};
        ball.radius = 0.3f;
        s->bodies = {ball};
        const pyro::Vec3 front{0, 0, 0.5f}, behind{0, 0, -0.5f};
        auto bare = std::make_shared<FrameSnapshot>(*s);
        auto inFront = std::make_shared<FrameSnapshot>(*s);
        inFront->tracerPosition = {front};
        inFront->tracerSmoke = {1.0f};
        auto atBack = std::make_shared<FrameSnapshot>(*s);
        atBack->tracerPosition = {behind};
        atBack->tracerSmoke = {1.0f};
        w->setRenderScale(0.25);
        const QImage body = grabFrame(bare), covered = grabFrame(inFront), hidden = grabFrame(atBack);
        w->setRenderScale(1.0);
        save(covered, "quarter_smoke_over_body");
        QVERIFY(!body.isNull() && !covered.isNull() && !hidden.isNull());
        const QPointF centre = w->project(front, body.size());
        const Rgb b = pixelAt(body, centre), c = pixelAt(covered, centre), h = pixelAt(hidden, centre);
        QVERIFY2(b.r > 10, qPrintable("the body is not drawn: " + str(b)));
        const double expected = 255.0 * grey * gain + b.r * (1.0 - gain);
        QVERIFY2(near(c.r, expected, kTol + 2) && near(c.b, 255.0 * grey * gain + b.b * (1.0 - gain), kTol + 2),
                 qPrintable(str(c) + QStringLiteral(" expected %1 over ").arg(expected) + str(b)));
        QVERIFY2(near(h.r, b.r, 2) && near(h.g, b.g, 2) && near(h.b, b.b, 2), qPrintable(str(h) + " vs " + str(b)));
    }

    // A sprite drawn as a point is the billboard's own circle: the billboard lies in a plane
    // parallel to the image, so it projects to a circle of the diameter the point is given. The
    // two ways therefore draw the same picture, to rounding (2 levels), including a sprite whose
    // centre lies just outside the frame (a point is clipped by its centre; the guard band keeps
    // it) and the ragged rim, whose orientation a flipped point coordinate would mirror.
    void pointSpritesAndTrianglesDrawTheSamePicture() {
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Flame, BlendMode::Additive, {1.0f, 0.5f, 0.15f}, 0.4f, 0.25f),
                     makeLayer(Species::Smoke, BlendMode::Alpha, {0.6f, 0.6f, 0.6f}, 0.7f, 0.4f)};
        float edge = 0.0f;  // x of a point that projects 4 px left of the frame
        while (w->project({edge, 0.0f, 0.0f}, kSize).x() > -4.0) edge -= 0.005f;
        s->tracerPosition = {{edge, 0.0f, 0.0f}, {0.3f, 0.2f, 0.2f}, {-0.2f, -0.1f, -0.3f}, {0.0f, 0.0f, 0.1f}};
        s->tracerFlame = {0.0f, 1.0f, 0.5f, 0.8f};
        s->tracerSmoke = {1.0f, 0.2f, 0.9f, 0.4f};
        w->setPointSprites(true);
        const QImage points = render(s);
        const bool drewPoints = w->stats().pointSprites;
        w->setPointSprites(false);
        const QImage triangles = render(s);
        const bool drewTriangles = !w->stats().pointSprites;
        w->setPointSprites(true);
        save(points, "sprites_as_points");
        save(triangles, "sprites_as_triangles");
        QVERIFY2(drewPoints, "the sprites fit in points but were drawn as triangles");
        QVERIFY2(drewTriangles, "point sprites were turned off but drawn");
        int atEdge = 0;
        for (int y = 0; y < triangles.height(); ++y)
            for (int x = 0; x < 3; ++x) atEdge += triangles.pixelColor(x, y).red() > 20;
        QVERIFY2(atEdge > 0, "the sprite outside the frame does not reach into it: the test shows nothing");
        const int worst = largestDifference(points, triangles);
        QVERIFY2(worst <= 2, qPrintable(QStringLiteral("a pixel differs by %1 levels").arg(worst)));
    }

    // Close to the camera a sprite outgrows the largest point the implementation draws (255 px
    // under llvmpipe), and the frame falls back to triangles: the puff still shows at the
    // opacity the "over" law gives it at its centre, C = c a.
    void aSpriteLargerThanTheLargestPointIsDrawnAsATriangle() {
        const float gain = 0.6f, grey = 0.5f;
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Smoke, BlendMode::Alpha, {grey, grey, grey}, gain, 0.6f)};
        const pyro::Vec3 closeBy{0.0f, 0.0f, 1.9f};  // 0.1 m in front of the eye: about 1,500 px across here
        s->tracerPosition = {closeBy};
        s->tracerSmoke = {1.0f};
        const QImage img = render(s);
        if (w->stats().maxPointSize >= 4096.0f) QSKIP("this GL draws points larger than the sprite");
        QVERIFY2(!w->stats().pointSprites, "a sprite larger than the largest point was drawn as a point");
        const Rgb c = pixelAt(img, w->project(closeBy, kSize));
        QVERIFY2(near(c.r, 255.0 * grey * gain), qPrintable(str(c)));
        // Farther away the same sprite fits in a point again.
        s->tracerPosition = {{0.0f, 0.0f, 0.0f}};
        (void)render(s);
        QVERIFY(w->stats().pointSprites);
    }

    // Screenshots, thumbnails and flipbooks render at the size they ask for, whatever the preview.
    void renderImageIgnoresThePreviewResolution() {
        auto s = std::make_shared<FrameSnapshot>();
        s->layers = {makeLayer(Species::Smoke, BlendMode::Alpha, {0.6f, 0.6f, 0.6f}, 0.8f)};
        s->tracerPosition = {{0.0f, 0.0f, 0.0f}, {0.3f, -0.2f, 0.1f}};
        s->tracerSmoke = {1.0f, 0.7f};
        w->setRenderScale(1.0);
        const QImage a = render(s);
        w->setRenderScale(0.25);
        const QImage b = render(s);
        w->setRenderScale(1.0);
        QVERIFY(!a.isNull());
        QCOMPARE(b, a);
    }

    // Guides are for the artist at the viewport: a guide segment across the view shows in the
    // widget's own frame in its colour, and never in renderImage's images (flipbooks, thumbnails).
    void aGuideShowsInTheWidgetButNotInImages() {
        auto s = std::make_shared<FrameSnapshot>();
        w->setGuideLines({-0.5f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.5f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f});
        const QImage frame = grabFrame(s);
        const QImage image = render(s);
        w->setGuideLines({});
        const QImage cleared = grabFrame(s);
        save(frame, "guide_frame");
        QVERIFY(!frame.isNull() && !cleared.isNull());
        const QPointF at = w->project({0.2f, 0.0f, 0.0f}, frame.size());
        // The line is a pixel wide: look at the pixel and its neighbours above and below.
        int green = 0;
        for (int dy = -1; dy <= 1; ++dy) {
            const Rgb c = pixelAt(frame, at + QPointF(0, dy));
            if (c.g > 200 && c.r < 40 && c.b < 40) ++green;
        }
        QVERIFY2(green > 0, qPrintable("no green guide at the segment: " + str(pixelAt(frame, at))));
        const QPointF imageAt = w->project({0.2f, 0.0f, 0.0f}, image.size());
        for (int dy = -1; dy <= 1; ++dy) {
            const Rgb c = pixelAt(image, imageAt + QPointF(0, dy));
            QVERIFY2(c.g < 10, qPrintable("the guide is in the image: " + str(c)));
            const Rgb k = pixelAt(cleared, at + QPointF(0, dy));
            QVERIFY2(k.g < 10, qPrintable("the guide stayed after it was cleared: " + str(k)));
        }
    }

    void aSnapshotWithoutLayersDrawsNothingAndDoesNotCrash() {
        auto s = std::make_shared<FrameSnapshot>();
        s->tracerPosition = {{0, 0, 0}};
        const QImage img = render(s);
        QVERIFY(!img.isNull());
        const Rgb c = pixelAt(img, w->project({0, 0, 0}, kSize));
        QCOMPARE(c.r + c.g + c.b, 0);
        QVERIFY(w->renderImage(QSize(0, 0), false).isNull());
    }
};

QTEST_MAIN(PixelTest)
#include "test_viewport_pixels.moc"
