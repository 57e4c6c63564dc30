#include "orbit_camera.h"

#include <algorithm>
#include <cmath>

namespace pyro::app {

namespace {
constexpr float kDegToRad = 3.14159265358979f / 180.0f;
}

QVector3D OrbitCamera::forward() const {
    const float y = yawDeg * kDegToRad, p = pitchDeg * kDegToRad;
    // The eye sits at target + distance * (cos p sin y, sin p, cos p cos y); forward points back.
    return -QVector3D(std::cos(p) * std::sin(y), std::sin(p), std::cos(p) * std::cos(y));
}

QVector3D OrbitCamera::eye() const { return target - forward() * distance; }

QVector3D OrbitCamera::right() const {
    return QVector3D::crossProduct(forward(), QVector3D(0, 1, 0)).normalized();
}

QVector3D OrbitCamera::up() const { return QVector3D::crossProduct(right(), forward()).normalized(); }

QMatrix4x4 OrbitCamera::view() const {
    QMatrix4x4 m;
    m.lookAt(eye(), target, QVector3D(0, 1, 0));
    return m;
}

QMatrix4x4 OrbitCamera::projection(float aspect) const {
    QMatrix4x4 m;
    const float nearPlane = std::max(1e-3f, distance * 0.01f);
    m.perspective(fovYDeg, std::max(aspect, 1e-3f), nearPlane, distance * 200.0f + 100.0f);
    return m;
}

void OrbitCamera::orbit(float dxPixels, float dyPixels) {
    yawDeg = std::fmod(yawDeg - dxPixels * 0.4f, 360.0f);
    pitchDeg = std::clamp(pitchDeg + dyPixels * 0.4f, -89.0f, 89.0f);
}

void OrbitCamera::pan(float dxPixels, float dyPixels, float viewportHeightPx) {
    // World size of one pixel at the target's depth.
    const float worldPerPixel =
        2.0f * distance * std::tan(0.5f * fovYDeg * kDegToRad) / std::max(1.0f, viewportHeightPx);
    target += (-right() * dxPixels + up() * dyPixels) * worldPerPixel;
}

void OrbitCamera::zoom(float wheelSteps) {
    distance = std::clamp(distance * std::pow(0.88f, wheelSteps), 0.02f, 5000.0f);
}

void OrbitCamera::frame(const pyro::Box& box) {
    if (box.empty()) return;
    const pyro::Vec3 c = box.center();
    const float radius = std::max(0.25f, 0.5f * pyro::length(box.extent()));
    target = QVector3D(c.x, c.y, c.z);
    distance = 1.1f * radius / std::sin(0.5f * fovYDeg * kDegToRad);
}

}  // namespace pyro::app
