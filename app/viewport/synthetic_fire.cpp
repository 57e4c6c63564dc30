#include "synthetic_fire.h"

#include <algorithm>
#include <cmath>

namespace pyro::app {

namespace {
// SplitMix64: a counter-based generator, so tracer i is the same for any tracer count.
std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
float unit(std::uint64_t seed, std::uint64_t i, int k) {
    return float(mix(seed * 0x100000001b3ull + i * 8 + std::uint64_t(k)) >> 40) * (1.0f / 16777216.0f);
}
float smooth(float a, float b, float x) {
    const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}
}  // namespace

std::vector<pyro::nodes::RenderLayer> seedLayers(std::size_t tracers) {
    using namespace pyro::nodes;
    // Gains fall with the square root of the tracer count so the look stays similar.
    const float density = std::sqrt(float(std::max<std::size_t>(tracers, 1)) / 16384.0f);
    RenderLayer fuel{"Fuel", Species::Fuel, BlendMode::Alpha, ColorMode::Constant, {0.25f, 0.4f, 1.0f},
                     0.25f / density, 0.05f};
    RenderLayer flame{"Flame", Species::Flame, BlendMode::Additive, ColorMode::TemperatureRamp,
                      {1.0f, 0.5f, 0.15f}, 0.07f / density, 0.09f};
    flame.rampLow = 600.0f;
    flame.rampHigh = 1800.0f;
    flame.blueCore = true;
    RenderLayer smoke{"Smoke", Species::Smoke, BlendMode::Alpha, ColorMode::Constant, {0.32f, 0.32f, 0.33f},
                      0.12f / density, 0.14f};
    return {fuel, flame, smoke};
}

std::shared_ptr<FrameSnapshot> makeSyntheticFire(std::size_t tracers, std::uint64_t seed, double time) {
    auto s = std::make_shared<FrameSnapshot>();
    s->tracerPosition.resize(tracers);
    s->tracerFuel.resize(tracers);
    s->tracerFlame.resize(tracers);
    s->tracerSmoke.resize(tracers);
    s->tracerTemperature.resize(tracers);
    const float height = 1.8f;  // m, top of the smoke column
    for (std::size_t i = 0; i < tracers; ++i) {
        // Heights skewed toward the base, where the fire is densest.
        const float h = height * std::pow(unit(seed, i, 0), 1.3f);
        const float a = 6.2831853f * unit(seed, i, 1);
        // The flame narrows upward to a tip near 0.7 m; the smoke column widens above it.
        const float flameR = 0.22f * std::max(0.05f, 1.0f - h / 0.75f);
        const float smokeR = 0.06f + 0.18f * std::max(0.0f, h - 0.5f);
        const float mixHS = smooth(0.45f, 0.85f, h);
        const float wobble = 0.05f * std::sin(6.0f * h + float(time) * 7.0f);
        const float r = (flameR * (1 - mixHS) + smokeR * mixHS) * std::sqrt(unit(seed, i, 2));
        s->tracerPosition[i] = {r * std::cos(a) + wobble, h, r * std::sin(a)};
        const float radial = flameR > 0 ? std::min(1.0f, r / std::max(flameR, 1e-3f)) : 1.0f;
        s->tracerFuel[i] = (1.0f - smooth(0.0f, 0.12f, h)) * 0.9f;
        s->tracerFlame[i] = smooth(0.02f, 0.1f, h) * (1.0f - smooth(0.5f, 0.8f, h)) * (1.0f - 0.5f * radial);
        s->tracerSmoke[i] = smooth(0.5f, 0.9f, h);
        // Hottest just above the fuel, cooling with height and toward the edges.
        const float T = 600.0f + 1250.0f * std::exp(-h / 0.45f) * (1.0f - 0.35f * radial) * smooth(0.0f, 0.06f, h) +
                        80.0f * (unit(seed, i, 3) - 0.5f);
        s->tracerTemperature[i] = std::max(300.0f, T);
    }
    s->bodies.push_back({});
    s->bodies.back().position = {0.75f, 0.25f, 0.1f};
    s->bodies.back().radius = 0.25f;
    s->layers = seedLayers(tracers);
    s->diagnostics.tracers = tracers;
    s->diagnostics.time = time;
    return s;
}

}  // namespace pyro::app
