// Viewport guides are where the things they outline are: the geometry of each guide against its
// description (no GL). A guide is a list of segments, six floats a vertex.
#include <QtTest>

#include <cmath>

#include "guides.h"
#include "pyrograph/core/forces.h"

using namespace pyro;
using namespace pyro::app;

namespace {

std::size_t vertexCount(const std::vector<float>& lines) { return lines.size() / 6; }

}  // namespace

class Guides : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void everyGuideIsWholeSegmentsInItsColour() {
        std::vector<float> lines;
        EmitterDesc e;
        addEmitterGuide(lines, e, emitterGuideColor(true));
        const std::size_t emitterFloats = lines.size();
        addVortexGuide(lines, VortexForceDesc{}, forceGuideColor(false));
        QVERIFY(emitterFloats > 0 && lines.size() > emitterFloats);
        QCOMPARE(lines.size() % 12, std::size_t(0));  // two vertices of six floats per segment
        const GuideColor orange = emitterGuideColor(true), dim = forceGuideColor(false), cyan = forceGuideColor(true);
        for (std::size_t i = 0; i < vertexCount(lines); ++i) {
            const GuideColor c = i < emitterFloats / 6 ? orange : dim;
            QCOMPARE(lines[6 * i + 3], c.r);
            QCOMPARE(lines[6 * i + 4], c.g);
            QCOMPARE(lines[6 * i + 5], c.b);
        }
        QVERIFY2(std::fabs(dim.g - 0.5f * cyan.g) < 1e-6f, "an unselected guide is not half as bright as a selected one");
    }

    // A disc emitter's rim is a circle of its radius in the plane across its normal, and a
    // sphere's three great circles lie on the sphere.
    void anEmittersGuideLiesOnItsShape() {
        EmitterDesc disc;
        disc.shape = EmitterShape::Disc;
        disc.center = {0.3f, 0.1f, -0.2f};
        disc.halfExtents = {0.4f, 0, 0};
        disc.normal = {0, 0, 2};
        std::vector<float> lines;
        addEmitterGuide(lines, disc, emitterGuideColor(false));
        const Vec3 n{0, 0, 1};
        const std::size_t rim = 2 * kGuideCircleSegments;
        QVERIFY(vertexCount(lines) > rim);
        for (std::size_t i = 0; i < rim; ++i) {
            const Vec3 d = guideVertex(lines, i) - disc.center;
            QVERIFY(std::fabs(length(d) - 0.4f) < 1e-5f);
            QVERIFY(std::fabs(dot(d, n)) < 1e-5f);
        }
        EmitterDesc ball;
        ball.halfExtents = {0.25f, 0, 0};
        lines.clear();
        addEmitterGuide(lines, ball, emitterGuideColor(false));
        QCOMPARE(vertexCount(lines), std::size_t(3 * 2 * kGuideCircleSegments));
        for (std::size_t i = 0; i < vertexCount(lines); ++i) QVERIFY(std::fabs(length(guideVertex(lines, i) - ball.center) - 0.25f) < 1e-5f);
    }

    // A box's guide is its twelve edges: every vertex is a corner.
    void aBoxEmittersGuideIsItsEdges() {
        EmitterDesc box;
        box.shape = EmitterShape::Box;
        box.center = {1, 2, 3};
        box.halfExtents = {0.1f, 0.2f, 0.3f};
        std::vector<float> lines;
        addEmitterGuide(lines, box, emitterGuideColor(false));
        QCOMPARE(vertexCount(lines), std::size_t(24));
        for (std::size_t i = 0; i < 24; ++i) {
            const Vec3 d = guideVertex(lines, i) - box.center;
            QVERIFY(std::fabs(std::fabs(d.x) - 0.1f) < 1e-5f && std::fabs(std::fabs(d.y) - 0.2f) < 1e-5f &&
                    std::fabs(std::fabs(d.z) - 0.3f) < 1e-5f);
        }
    }

    // A vortex's first segment is its axis through the centre, as long as the column; its rim is
    // the core's; its chevron points the way the force turns the fluid there, either sign.
    void aVortexsGuideShowsItsAxisCoreAndTurn() {
        for (float strength : {5.0f, -5.0f}) {
            VortexForceDesc v;
            v.center = {0.5f, 1.0f, 0.0f};
            v.axis = {1, 1, 0};
            v.radius = 0.3f;
            v.height = 2.0f;
            v.strength = strength;
            std::vector<float> lines;
            addVortexGuide(lines, v, forceGuideColor(true));
            const Vec3 a = normalized(v.axis);
            const Vec3 p0 = guideVertex(lines, 0), p1 = guideVertex(lines, 1);
            QVERIFY(length((p0 + p1) * 0.5f - v.center) < 1e-5f);
            QVERIFY(std::fabs(length(p1 - p0) - v.height) < 1e-5f);
            QVERIFY(length(cross(p1 - p0, a)) < 1e-5f);
            for (std::size_t i = 2; i < 2 + 2 * kGuideCircleSegments; ++i) {
                const Vec3 d = guideVertex(lines, i) - v.center;
                QVERIFY(std::fabs(length(d) - v.radius) < 1e-5f && std::fabs(dot(d, a)) < 1e-5f);
            }
            // The chevron: the last two segments, from the tip back to the two tails.
            const std::size_t n = vertexCount(lines);
            const Vec3 tip = guideVertex(lines, n - 4);
            QVERIFY(length(guideVertex(lines, n - 2) - tip) < 1e-6f);
            const Vec3 pointing = tip - (guideVertex(lines, n - 3) + guideVertex(lines, n - 1)) * 0.5f;
            const Vec3 turn = VortexForceField(v).force(tip);
            QVERIFY2(dot(normalized(pointing), normalized(turn)) > 0.999f, "the chevron points against the turn");
        }
    }

    // A turbulence region is three circles at its radius and one at half of it; one that stirs
    // everywhere is only a small cross at its centre.
    void aTurbulencesGuideIsItsRegion() {
        TurbulenceDesc t;
        t.center = {0, 1, 0};
        t.radius = 2.0f;
        std::vector<float> lines;
        addTurbulenceGuide(lines, t, forceGuideColor(false));
        QCOMPARE(vertexCount(lines), std::size_t(4 * 2 * kGuideCircleSegments));
        for (std::size_t i = 0; i < vertexCount(lines); ++i) {
            const float r = length(guideVertex(lines, i) - t.center);
            QVERIFY(std::fabs(r - (i < 6 * std::size_t(kGuideCircleSegments) ? 2.0f : 1.0f)) < 1e-5f);
        }
        t.radius = 0.0f;
        lines.clear();
        addTurbulenceGuide(lines, t, forceGuideColor(false));
        QCOMPARE(vertexCount(lines), std::size_t(6));
    }

    // The key light's guide: a sun of radius 0.12 × distance, facing the centre, at the
    // distance along the direction; its rays outside the disc; the shaft along the direction
    // from the sun to a quarter of the distance; the head's strokes leaning back towards the sun.
    void theKeyLightsGuideIsASunTowardsTheLightWithAnArrowToTheScene() {
        const Vec3 center{0.2f, 0.7f, -0.1f}, towards{0.0f, 2.0f, 2.0f};  // 45° up, towards +z
        const float distance = 1.5f;
        std::vector<float> lines;
        addKeyLightGuide(lines, center, towards, distance, GuideColor{1.0f, 0.9f, 0.7f});
        const Vec3 d = normalized(towards), sun = center + d * distance;
        const float r = kKeyLightSunRadius * distance;
        const std::size_t disc = 2 * kGuideCircleSegments, rays = 2 * 8;
        QCOMPARE(vertexCount(lines), disc + rays + 2 + 2 * 4);
        for (std::size_t i = 0; i < disc; ++i) {
            const Vec3 p = guideVertex(lines, i) - sun;
            QVERIFY(std::fabs(length(p) - r) < 1e-5f);
            QVERIFY(std::fabs(dot(p, d)) < 1e-5f);  // the disc faces along the direction
        }
        for (std::size_t i = disc; i < disc + rays; ++i) {
            const Vec3 p = guideVertex(lines, i) - sun;
            QVERIFY(length(p) > r && std::fabs(dot(p, d)) < 1e-5f);
        }
        const Vec3 from = guideVertex(lines, disc + rays), tip = guideVertex(lines, disc + rays + 1);
        QVERIFY(length(from - sun) < 1e-5f);
        QVERIFY(length(tip - (center + d * (kKeyLightArrowStop * distance))) < 1e-5f);
        for (std::size_t k = 0; k < 4; ++k) {
            const std::size_t i = disc + rays + 2 + 2 * k;
            QVERIFY(length(guideVertex(lines, i) - tip) < 1e-6f);
            QVERIFY(dot(guideVertex(lines, i + 1) - tip, d) > 0.0f);  // back along the shaft
        }
        QCOMPARE(lines[3], 1.0f);
        QCOMPARE(lines[4], 0.9f);
        QCOMPARE(lines[5], 0.7f);
        const std::size_t n = lines.size();
        addKeyLightGuide(lines, center, Vec3{}, distance, GuideColor{});                       // no direction
        addKeyLightGuide(lines, center, towards, 0.0f, GuideColor{});                          // no size
        addKeyLightGuide(lines, center, Vec3{std::nanf(""), 1.0f, 0.0f}, distance, GuideColor{});  // not a number
        QCOMPARE(lines.size(), n);
    }

    // Turning the key light: right-handed about +y by the yaw (a quarter turn takes +x to -z),
    // up by the pitch, unit length always, its elevation held within ±89°.
    void turningTheKeyLightRotatesItAboutUpAndRaisesIt() {
        auto near = [](Vec3 a, Vec3 b) { return length(a - b) < 1e-5f; };
        QVERIFY(near(turnKeyLight({1, 0, 0}, 90.0f, 0.0f), {0, 0, -1}));
        QVERIFY(near(turnKeyLight({0, 0, -1}, 90.0f, 0.0f), {-1, 0, 0}));
        QVERIFY(near(turnKeyLight({2, 0, 0}, 0.0f, 30.0f), {std::cos(0.5235988f), 0.5f, 0.0f}));
        const Vec3 high = turnKeyLight({1, 0, 0}, 0.0f, 500.0f), low = turnKeyLight({1, 0, 0}, 0.0f, -500.0f);
        const float s89 = std::sin(kKeyLightMaxElevationDeg * 3.14159265f / 180.0f);
        QVERIFY(std::fabs(high.y - s89) < 1e-5f && std::fabs(low.y + s89) < 1e-5f);
        QVERIFY(high.x > 0.0f);  // the azimuth survives the clamp
        for (const Vec3 v : {Vec3{0.3f, -0.2f, 0.9f}, Vec3{-5, 1, 2}, Vec3{0, 1, 0}}) {
            const Vec3 t = turnKeyLight(v, 37.0f, -12.0f);
            QVERIFY(std::fabs(length(t) - 1.0f) < 1e-5f);
        }
        // A yaw leaves the elevation alone; NaN angles leave the direction alone.
        const Vec3 v = normalized(Vec3{0.4f, 0.8f, 0.3f});
        QVERIFY(std::fabs(turnKeyLight(v, 123.0f, 0.0f).y - v.y) < 1e-5f);
        QVERIFY(near(turnKeyLight(v, std::nanf(""), std::nanf("")), v));
        QVERIFY(near(turnKeyLight(Vec3{}, 0.0f, 0.0f), v));  // no direction: the default's
    }
};

QTEST_APPLESS_MAIN(Guides)
#include "test_guides.moc"
