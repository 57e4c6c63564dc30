// Six-way lightmaps for flipbooks: the smoke rendered lit from the six directions of the camera's
// axes, so that a game can light the flipbook's smoke from any side at run time.
//
// Two sheets, one pixel of each per pixel of the effect, not premultiplied:
//   positive  R: light from the right   G: from the top      B: from behind   A: opacity
//   negative  R: light from the left    G: from the bottom   B: from the front  A: emission
// "Behind" is the far side of the smoke as the camera sees it (the light shines towards the
// camera through it), "front" the camera's side. Each light channel is the share of that light
// the smoke reflects to the camera (0..1) with the blended layers white and no ambient light:
// the game multiplies it by its own colours and light. The emission is the brightest channel of
// the flame layers' light that reaches the camera through the smoke in front of it.
#pragma once

#include <QImage>
#include <array>
#include <memory>

#include "pyrograph/core/vec3.h"
#include "simulation_controller.h"

namespace pyro::editor {

// The directions towards the six lights, world space: right, top, behind, left, bottom, front.
std::array<pyro::Vec3, 6> sixWayLightDirections(pyro::Vec3 cameraRight, pyro::Vec3 cameraUp, pyro::Vec3 cameraForward);

// `s` drawn for one light channel: the blended layers white, lit by the key light towards
// `toLight` alone (no ambient light), the additive (flame) layers left out.
std::shared_ptr<app::FrameSnapshot> lightChannelSnapshot(const app::FrameSnapshot& s, pyro::Vec3 toLight);
// `s` drawn for the emission channel: the additive layers as they are, the blended layers black
// (they still hide the flame behind them).
std::shared_ptr<app::FrameSnapshot> emissionSnapshot(const app::FrameSnapshot& s);

// Packs one cell's renders (premultiplied RGBA images of one size: the six light channels in the
// order of sixWayLightDirections, then the emission) into the positive and the negative cell.
struct SixWayCell {
    QImage positive, negative;
};
SixWayCell packSixWay(const std::array<QImage, 6>& lit, const QImage& emission);

}  // namespace pyro::editor
