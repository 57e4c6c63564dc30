#include "guides.h"

#include <algorithm>
#include <cmath>

#include "pyrograph/nodes/scene.h"

namespace pyro::app {

namespace {

constexpr float kTwoPi = 6.28318530717958647692f;

void vertex(std::vector<float>& out, pyro::Vec3 p, GuideColor c) {
    out.insert(out.end(), {p.x, p.y, p.z, c.r, c.g, c.b});
}
void segment(std::vector<float>& out, pyro::Vec3 a, pyro::Vec3 b, GuideColor c) {
    vertex(out, a, c);
    vertex(out, b, c);
}

void circle(std::vector<float>& out, pyro::Vec3 center, pyro::Vec3 e1, pyro::Vec3 e2, float radius, GuideColor c) {
    for (int i = 0; i < kGuideCircleSegments; ++i) {
        const float a0 = kTwoPi * float(i) / kGuideCircleSegments, a1 = kTwoPi * float(i + 1) / kGuideCircleSegments;
        segment(out, center + (e1 * std::cos(a0) + e2 * std::sin(a0)) * radius,
                center + (e1 * std::cos(a1) + e2 * std::sin(a1)) * radius, c);
    }
}

void ball(std::vector<float>& out, pyro::Vec3 center, float radius, GuideColor c) {
    circle(out, center, {1, 0, 0}, {0, 1, 0}, radius, c);
    circle(out, center, {0, 1, 0}, {0, 0, 1}, radius, c);
    circle(out, center, {0, 0, 1}, {1, 0, 0}, radius, c);
}

// The selected node's guide in the full colour, the others' at half its brightness.
GuideColor shade(GuideColor c, bool selected) {
    if (selected) return c;
    return {0.5f * c.r, 0.5f * c.g, 0.5f * c.b};
}

}  // namespace

GuideColor emitterGuideColor(bool selected) { return shade({1.0f, 0.6f, 0.2f}, selected); }
GuideColor forceGuideColor(bool selected) { return shade({0.3f, 0.85f, 1.0f}, selected); }

void addEmitterGuide(std::vector<float>& lines, const pyro::EmitterDesc& e, GuideColor c) {
    const pyro::Vec3 o = e.center, h = e.halfExtents;
    switch (e.shape) {
        case pyro::EmitterShape::Sphere: ball(lines, o, h.x, c); break;
        case pyro::EmitterShape::Box: {
            for (int axis = 0; axis < 3; ++axis) {
                const int u = (axis + 1) % 3, v = (axis + 2) % 3;
                for (float su : {-1.0f, 1.0f})
                    for (float sv : {-1.0f, 1.0f}) {
                        pyro::Vec3 a = o, b = o;
                        a[axis] -= h[axis];
                        b[axis] += h[axis];
                        a[u] += su * h[u];
                        b[u] += su * h[u];
                        a[v] += sv * h[v];
                        b[v] += sv * h[v];
                        segment(lines, a, b, c);
                    }
            }
            break;
        }
        case pyro::EmitterShape::Disc: {
            const pyro::Vec3 n = pyro::normalized(e.normal);
            if (pyro::lengthSquared(n) == 0.0f) break;
            pyro::Vec3 e1, e2;
            pyro::basisAround(n, e1, e2);
            circle(lines, o, e1, e2, h.x, c);
            segment(lines, o - e1 * h.x, o + e1 * h.x, c);
            segment(lines, o - e2 * h.x, o + e2 * h.x, c);
            segment(lines, o, o + n * h.x, c);
            break;
        }
    }
}

void addInitialShapeGuide(std::vector<float>& lines, const pyro::InitialShapeDesc& sh, GuideColor c) {
    const pyro::Vec3 a = pyro::normalized(sh.axis);
    switch (sh.kind) {
        case pyro::InitialShapeKind::VortexRing: {
            if (pyro::lengthSquared(a) == 0.0f) break;
            pyro::Vec3 e1, e2;
            pyro::basisAround(a, e1, e2);
            circle(lines, sh.center, e1, e2, sh.radius, c);
            break;
        }
        case pyro::InitialShapeKind::VortexTube:
            if (pyro::lengthSquared(a) == 0.0f) break;
            segment(lines, sh.center - a * sh.radius, sh.center + a * sh.radius, c);
            break;
        default: ball(lines, sh.center, sh.radius, c); break;
    }
}

void addVortexGuide(std::vector<float>& lines, const pyro::VortexForceDesc& v, GuideColor c) {
    const pyro::Vec3 a = pyro::normalized(v.axis);
    if (pyro::lengthSquared(a) == 0.0f || !(v.radius > 0.0f)) return;
    pyro::Vec3 e1, e2;
    pyro::basisAround(a, e1, e2);
    const float half = v.height > 0.0f ? 0.5f * v.height : 4.0f * v.radius;
    segment(lines, v.center - a * half, v.center + a * half, c);
    circle(lines, v.center, e1, e2, v.radius, c);
    if (v.height > 0.0f)
        for (float z : {-0.5f * half, 0.5f * half, -half, half}) circle(lines, v.center + a * z, e1, e2, v.radius, c);
    // The chevron at the rim's e1 point, along a x e1 (the way the fluid turns) or against it.
    const pyro::Vec3 tip = v.center + e1 * v.radius;
    const pyro::Vec3 along = e2 * (v.strength >= 0.0f ? 1.0f : -1.0f);
    const float s = 0.35f * v.radius;
    segment(lines, tip, tip - along * s + e1 * (0.5f * s), c);
    segment(lines, tip, tip - along * s - e1 * (0.5f * s), c);
}

void addTurbulenceGuide(std::vector<float>& lines, const pyro::TurbulenceDesc& t, GuideColor c) {
    if (t.radius > 0.0f) {
        ball(lines, t.center, t.radius, c);
        circle(lines, t.center, {0, 0, 1}, {1, 0, 0}, 0.5f * t.radius, c);
        return;
    }
    const float s = 0.5f * t.scale;
    for (int axis = 0; axis < 3; ++axis) {
        pyro::Vec3 d;
        d[axis] = s;
        segment(lines, t.center - d, t.center + d, c);
    }
}

void addKeyLightGuide(std::vector<float>& lines, pyro::Vec3 center, pyro::Vec3 towardsLight, float distance,
                      GuideColor c) {
    if (!pyro::usableDirection(towardsLight) || !(distance > 0.0f) || !std::isfinite(distance)) return;
    const pyro::Vec3 d = pyro::normalized(towardsLight);
    pyro::Vec3 e1, e2;
    pyro::basisAround(d, e1, e2);
    const pyro::Vec3 sun = center + d * distance;
    const float r = kKeyLightSunRadius * distance;
    circle(lines, sun, e1, e2, r, c);
    for (int i = 0; i < 8; ++i) {
        const float a = kTwoPi * float(i) / 8.0f;
        const pyro::Vec3 out = e1 * std::cos(a) + e2 * std::sin(a);
        segment(lines, sun + out * (1.3f * r), sun + out * (1.8f * r), c);
    }
    // The shaft leaves the sun's disc at its centre; the head is four strokes back along it.
    const pyro::Vec3 tip = center + d * (kKeyLightArrowStop * distance);
    segment(lines, sun, tip, c);
    const float head = 0.08f * distance;
    for (const pyro::Vec3 side : {e1, e1 * -1.0f, e2, e2 * -1.0f}) segment(lines, tip, tip + d * head + side * (0.5f * head), c);
}

pyro::Vec3 turnKeyLight(pyro::Vec3 towardsLight, float yawDeg, float pitchDeg) {
    constexpr float kDeg = kTwoPi / 360.0f;
    const pyro::Vec3 d = pyro::usableDirection(towardsLight) ? pyro::normalized(towardsLight)
                                                              : pyro::normalized(pyro::nodes::Lighting{}.keyDirection);
    // Azimuth phi = atan2(z, x); a right-handed turn about +y lowers it.
    const float phi = std::atan2(d.z, d.x) - (std::isfinite(yawDeg) ? yawDeg : 0.0f) * kDeg;
    const float limit = kKeyLightMaxElevationDeg * kDeg;
    const float theta = std::clamp(std::asin(std::clamp(d.y, -1.0f, 1.0f)) + (std::isfinite(pitchDeg) ? pitchDeg : 0.0f) * kDeg,
                                   -limit, limit);
    const float c = std::cos(theta);
    return {std::clamp(c * std::cos(phi), -1.0f, 1.0f), std::clamp(std::sin(theta), -1.0f, 1.0f),
            std::clamp(c * std::sin(phi), -1.0f, 1.0f)};
}

}  // namespace pyro::app
