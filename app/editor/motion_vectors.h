// Motion vectors for flipbooks: how far the effect moves on screen from one cell to the next,
// pixel by pixel, so that a game can blend two cells by moving each along the motion instead of
// cross-fading them (at a blend t between cell i and i + 1 it samples cell i at uv - t·mv and cell
// i + 1 at uv + (1 - t)·mv). A flipbook of few cells then plays as smoothly as one of many.
//
// The motion is measured from the simulation, not guessed from the pictures: each sprite a render
// layer draws (nodes/render.h: a tracer whose strength reaches kVisibleStrength, of diameter
// spriteSize, with the opacity profile m = (1 - r^2)^2) moves on screen by
//     d = project(x + v·interval) - project(x),
// with x its position and v its velocity (m/s). Every pixel it covers gets the weight
// w = min(strength, 1)·m; the pixel's motion is the weighted mean of the d of the sprites over it,
// and its coverage 1 - Π(1 - w). The mean is over all the sprites on the pixel, near and far:
// the flipbook's cells are soft volumes, and a front-to-back order would change a pixel's motion
// only where a fast sprite crosses a slow one.
//
// Encoding (one RGBA8 cell per flipbook cell, not premultiplied):
//     R = 0.5 + 0.5 · dx / scale      (dx: cell widths to the right)
//     G = 0.5 ± 0.5 · dy / scale      (dy: cell heights upwards; + with GreenAxis::Up)
//     B = 0,  A = coverage
// (0.5, no motion, is written as 128 of 255: a still pixel decodes to 0.4% of the scale)
// where scale is the sheet's 99th percentile of max(|dx|, |dy|) (motionScale), so the motion uses
// the whole range of the texture; the game multiplies (2·RG - 1) by that scale, which the export reports
// and writes into the PNG (text key "MotionScale").
#pragma once

#include <QImage>
#include <QPointF>
#include <QSize>
#include <functional>
#include <vector>

#include "pyrograph/core/vec3.h"
#include "simulation_controller.h"

namespace pyro::editor {

// A world point (m) to its pixel in the cell (x to the right, y down), as the viewport's camera
// sees it (ViewportWidget::project).
using CellProjection = std::function<QPointF(const pyro::Vec3&)>;

// One cell's motion, row-major from the top row.
struct MotionField {
    QSize size;
    std::vector<float> dx, dy;    // cell widths to the right and cell heights up, per interval
    std::vector<float> coverage;  // 0..1
};

// The motion of `s` over `intervalSeconds` (the time from this cell to the next). cameraRight
// (unit) gives the sprites their size on screen. Tracers without a velocity in `s`
// (FrameSnapshot::tracerVelocity empty or shorter) do not move. The result does not depend on the
// thread count.
MotionField motionField(const app::FrameSnapshot& s, const CellProjection& project, pyro::Vec3 cameraRight, QSize cell,
                        float intervalSeconds);

// The scale of the sheet: the kMotionScalePercentile-th percentile (nearest rank) of the larger of
// |dx| and |dy| over the fields' pixels of coverage at least 1/255; 0 when nothing is covered. The
// 1% of pixels that move fastest (a spark, a sprite torn off) saturate instead of squeezing the
// rest of the motion into a few levels around 0.5.
inline constexpr double kMotionScalePercentile = 99.0;
float motionScale(const std::vector<MotionField>& fields);

// The blend of two fields of one size, as a looping flipbook blends its cells (flipbook.h,
// loopFrames): coverage (1 - w)·a + w·b, motion the mean of a's and b's weighted by (1 - w)·coverage
// and w·coverage. Throws std::invalid_argument for fields of different sizes.
MotionField blendMotion(const MotionField& a, const MotionField& b, float w);

enum class GreenAxis { Up, Down };  // Up: OpenGL and Unity's texture space; Down: DirectX and Unreal's

// A field encoded as above with `scale` (> 0; a smaller one saturates the motion).
QImage encodeMotion(const MotionField& field, float scale, GreenAxis green);

}  // namespace pyro::editor
