// How a compiled scene's render layers draw the tracers: what the editor's viewport does, here
// so that a game drawing the same tracers (it links core and nodes) draws them alike. No GL.
//
// Visibility. A tracer's strength in a layer is its mass fraction of the layer's species times
// the gain: the opacity of a blended layer, the brightness of an additive one (its brightest
// channel). Below kVisibleStrength a layer does not draw the tracer.
//
// Sprites. A tracer is a round sprite of diameter spriteSize (the layer's particle size varied
// per tracer by its seed, spriteSeed) with the opacity profile m = (1 - r^2)^2 at the fraction r
// of its radius.
//
// Self-shadowing. The blended layers are lit by the Output node's key light through the blended
// sprites between them and the light: Beer-Lambert absorption by a cloud of sprites. A sprite of
// radius R and opacity a absorbs over its cross-section, its opacity integrated over its disc,
//     sigma = a * integral of m dA = a * pi R^2 / 3    (m^2),
// exact for thin sprites (the optical depth -ln(1 - a m) is a m to first order), times its
// layer's shadow density. Sprites with n cross-section per m^3 leave the light a transmittance
// exp(-integral of n ds) after the path s: a slab of N sprites over the area S passes
// exp(-N sigma / S). The cross-sections are spread (trilinearly) over a grid whose third axis
// points at the light, summed along it from the light's side, and read back (trilinearly) a cell
// towards the light from each tracer. The grid cannot tell a sprite from those level with it (they
// share its nodes), so a sprite is shaded only by what lies more than a cell towards the light:
// the face of even the densest cloud that looks at the light is lit, as the sunlit side of a thick
// cloud is. The light smoke scatters on inside itself is approximated by keyLightReaching. The
// sums are in a fixed order: the result does not depend on the thread count.
//
// A blended sprite's colour is then the layer's colour times ambient + (1 - ambient) * L, with L
// its tracerKeyLight and ambient the Output node's share (Lighting).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "pyrograph/core/vec3.h"
#include "pyrograph/nodes/scene.h"

namespace pyro::nodes {

// Opacity (blended) or brightness (additive) of a tracer with fraction f in `layer`.
float layerStrength(const RenderLayer& layer, float f);
// Below this a layer's sprite is not drawn.
inline constexpr float kVisibleStrength = 1.0f / 512.0f;
// The per-tracer variation of sprite shape and size, in [0, 1), from the tracer's index.
float spriteSeed(std::uint32_t tracerIndex);
// A tracer's sprite diameter in `layer` (m).
float spriteSize(const RenderLayer& layer, float seed);
// The absorbing cross-section (m^2) of a sprite of diameter `size` (m) drawn at opacity `opacity`.
float spriteCrossSection(float opacity, float size);

// The share of the key light that lights a sprite whose key-light transmittance is t: single
// scattering plus an approximation of the light smoke scatters on inside itself, three octaves of
// transmittance with the extinction and the weight halved at each (after Wrenninge, Kulla and
// Lundqvist, "Oz: The Great and Volumetric", SIGGRAPH 2013 talk),
//     (t + t^(1/2) / 2 + t^(1/4) / 4) / 1.75.
// 1 at t = 1, increasing, and above t inside the cloud, so deep smoke is dim and not black.
float keyLightReaching(float t);

struct ShadowGridLimits {
    float cell = 0.1f;         // m: the cell's edge wanted (about half a sprite's diameter)
    int maxCellsPerAxis = 64;  // the cell grows where the cloud would need more
};

// The transmittance of the key light (towards `toLight`, any length > 0) at each of the points,
// in (0, 1]: 1 where nothing lies more than a cell towards the light. crossSection[i] (m^2) is
// what point i absorbs (0: it casts no shadow). Points that are not finite get 1. Sizes must
// match (std::invalid_argument otherwise).
std::vector<float> keyLightTransmittance(std::span<const pyro::Vec3> points, std::span<const float> crossSection,
                                         pyro::Vec3 toLight, const ShadowGridLimits& limits = {});

// The tracers' arrays as the simulation holds them (pyro::Tracers): a missing fraction array is
// empty and reads as 0.
struct TracerArrays {
    std::span<const pyro::Vec3> position;  // m
    std::span<const float> fuel, flame, smoke;
};
float speciesFraction(const TracerArrays& tracers, Species species, std::size_t i);

// Each tracer's key light L (keyLightReaching of its transmittance through the blended layers'
// sprites), by tracer index; empty when nothing shades: no blended layer with a shadow density,
// an ambient share of 1, or no key light direction. Only the first `maxLayers` layers count.
std::vector<float> tracerKeyLight(const std::vector<RenderLayer>& layers, const Lighting& lighting,
                                  const TracerArrays& tracers, std::size_t maxLayers = 8);

}  // namespace pyro::nodes
