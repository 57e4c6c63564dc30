// Orbit/pan/zoom camera around a target point; y is up (gravity is -y in core).
#pragma once

#include <QMatrix4x4>
#include <QVector3D>

#include "pyrograph/core/vec3.h"

namespace pyro::app {

class OrbitCamera {
public:
    QVector3D target{0.0f, 0.6f, 0.0f};  // m
    float distance = 3.2f;              // m from target to eye
    float yawDeg = 25.0f;               // around +y, 0 = looking down -z
    float pitchDeg = 12.0f;             // elevation of the eye above the target
    float fovYDeg = 45.0f;

    QVector3D eye() const;
    QVector3D forward() const;  // unit, from eye to target
    QVector3D right() const;    // unit
    QVector3D up() const;       // unit, camera up
    QMatrix4x4 view() const;
    QMatrix4x4 projection(float aspect) const;

    void orbit(float dxPixels, float dyPixels);                       // 0.4 degrees per pixel
    void pan(float dxPixels, float dyPixels, float viewportHeightPx);  // target moves with the cursor
    void zoom(float wheelSteps);                                       // > 0 moves closer
    // Fit a box (m) in view; keeps the current direction.
    void frame(const pyro::Box& box);
};

}  // namespace pyro::app
