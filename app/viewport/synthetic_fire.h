// A deterministic, solver-independent FrameSnapshot shaped like a campfire plume: fuel at the
// base, flame above it (hottest low down), smoke on top. Used by the viewport benchmark and
// by pixel tests that must not depend on the solver's tuning.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "simulation_controller.h"

namespace pyro::app {

// The seed's three layers: fuel (blue, blended), flame (temperature ramp, additive), smoke
// (grey, blended), with gains suited to `tracers` particles.
std::vector<pyro::nodes::RenderLayer> seedLayers(std::size_t tracers);

std::shared_ptr<FrameSnapshot> makeSyntheticFire(std::size_t tracers, std::uint64_t seed = 1, double time = 0.0);

}  // namespace pyro::app
