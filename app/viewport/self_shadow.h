// Self-shadowing of the blended (smoke) layers: how much of the key light reaches each tracer
// through the sprites between it and the light. No GL here; prepareFrame calls it on the frame
// preparer's thread.
//
// The model is Beer-Lambert absorption by a cloud of sprites. A sprite of radius R (m) and
// opacity a draws the opacity a m(r) at the fraction r of its radius, with the profile
// m = (1 - r^2)^2 of the particle shader (shaders.cpp). For light crossing it, its absorbing
// cross-section is the opacity integrated over its disc,
//     sigma = a * integral of m dA = a * pi R^2 / 3    (m^2),
// exact for thin sprites (the optical depth -ln(1 - a m) is a m to first order). Sprites with
// n cross-section per m^3 leave the light a transmittance exp(-integral of n ds) after the
// path s, so a slab of N sprites over the area S passes exp(-N sigma / S).
//
// The cross-sections are spread (trilinearly) over a grid whose third axis points at the light,
// summed along that axis from the light's side, and read back (trilinearly) a cell towards the
// light from each tracer: one pass over the tracers each way and one over the cells. The grid
// cannot tell a sprite from those level with it (they share its nodes), so a sprite is shaded only
// by what lies more than a cell towards the light: the face of even the densest cloud that looks
// at the light is lit, as the sunlit side of a thick cloud is.
#pragma once

#include <cstddef>
#include <vector>

#include "pyrograph/core/vec3.h"

namespace pyro::app {

struct ShadowGridLimits {
    float cell = 0.1f;      // m: the cell's edge wanted (about a sprite's diameter)
    int maxCellsPerAxis = 64;  // the cell grows where the cloud would need more
};

// The transmittance of the key light (towards `toLight`, any length > 0) at each of the points,
// in (0, 1]: 1 where nothing lies between the point and the light. crossSection[i] (m^2) is what
// point i absorbs (0: it casts no shadow). Points that are not finite get 1. Sizes must match
// (std::invalid_argument otherwise).
std::vector<float> keyLightTransmittance(const std::vector<pyro::Vec3>& points, const std::vector<float>& crossSection,
                                         pyro::Vec3 toLight, const ShadowGridLimits& limits = {});

// The absorbing cross-section (m^2) of a sprite of diameter `size` (m) drawn at opacity `opacity`.
float spriteCrossSection(float opacity, float size);

}  // namespace pyro::app
