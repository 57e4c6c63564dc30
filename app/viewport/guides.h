// Viewport guides: the outlines of where emitters emit and where forces act, drawn as coloured
// lines over the fire (not in screenshots' flipbooks or thumbnails). Pure geometry, no GL: each
// function appends line segments, two vertices each, as x y z r g b floats.
#pragma once

#include <vector>

#include "pyrograph/core/description.h"

namespace pyro::app {

struct GuideColor {
    float r = 1.0f, g = 1.0f, b = 1.0f;
};

// Guides' colours: orange for sources, cyan for forces (the canvas's port colours), at full
// brightness for the selected node and half of it for the others.
GuideColor emitterGuideColor(bool selected);
GuideColor forceGuideColor(bool selected);

inline constexpr int kGuideCircleSegments = 48;

// A sphere: three great circles. A box: its twelve edges. A disc: its rim, a cross through it
// and its normal (as long as the radius).
void addEmitterGuide(std::vector<float>& lines, const pyro::EmitterDesc& emitter, GuideColor color);
// An initial shape: a ring's circle, a tube's axis, or the ball the other kinds fill.
void addInitialShapeGuide(std::vector<float>& lines, const pyro::InitialShapeDesc& shape, GuideColor color);
// The axis through the column (its height, or four core radii each way when endless), the core's
// rim at the centre and, with a height, where full strength ends and where the force ends; a
// chevron on the central rim points the way the fluid turns.
void addVortexGuide(std::vector<float>& lines, const pyro::VortexForceDesc& vortex, GuideColor color);
// The stirred region: three great circles at the radius and one at half of it, where full
// strength ends. Nothing when it stirs everywhere (radius 0), but a small cross at the centre.
void addTurbulenceGuide(std::vector<float>& lines, const pyro::TurbulenceDesc& turbulence, GuideColor color);

// The key light (Output ▸ Key light direction, which points towards the light): a sun, a circle
// of radius 0.12 × distance facing the scene with eight short rays around it, at `distance` from
// `center` along the direction; and an arrow from the sun towards the centre, the way the light
// travels, its head a quarter of the distance short of the centre. Nothing for a direction too
// short to give one (pyro::usableDirection) or a distance that is not positive.
inline constexpr float kKeyLightSunRadius = 0.12f;    // × distance
inline constexpr float kKeyLightArrowStop = 0.25f;    // × distance: where the arrow's head ends
void addKeyLightGuide(std::vector<float>& lines, pyro::Vec3 center, pyro::Vec3 towardsLight, float distance,
                      GuideColor color);

// Turns a direction towards the key light the way a drag in the viewport does: about the world's
// up axis (+y) by yawDeg (positive turns it as the scene turns under a drag to the right, i.e.
// right-handed about +y), and up (towards +y) by pitchDeg, its elevation held within ±89°. The
// result is unit length, and a direction too short to give one starts from the default (nodes::Lighting).
pyro::Vec3 turnKeyLight(pyro::Vec3 towardsLight, float yawDeg, float pitchDeg);
inline constexpr float kKeyLightMaxElevationDeg = 89.0f;

// Segments appended by the functions above, for tests: vertex i of lines.
inline pyro::Vec3 guideVertex(const std::vector<float>& lines, std::size_t i) {
    return {lines[6 * i], lines[6 * i + 1], lines[6 * i + 2]};
}

}  // namespace pyro::app
