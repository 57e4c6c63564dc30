#include "pyrograph/nodes/render.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pyrograph/core/description.h"
#include "pyrograph/core/parallel.h"

namespace pyro::nodes {

float layerStrength(const RenderLayer& L, float f) {
    f = std::clamp(f, 0.0f, 1.0f);
    const float gain = std::isfinite(L.gain) ? L.gain : 0.0f;
    if (L.blend == BlendMode::Alpha) return std::clamp(f * gain, 0.0f, 1.0f);
    // The temperature ramp's brightest channel is 1.
    const float c = L.colorMode == ColorMode::Constant ? std::max({L.color.r, L.color.g, L.color.b}) : 1.0f;
    return std::max(0.0f, f * gain) * c;
}

float spriteSeed(std::uint32_t i) {
    i ^= i >> 16; i *= 0x7feb352du; i ^= i >> 15; i *= 0x846ca68bu; i ^= i >> 16;
    return float(i >> 8) * (1.0f / 16777216.0f);
}

float spriteSize(const RenderLayer& L, float seed) {
    const float s = std::isfinite(L.particleSize) ? std::max(0.0f, L.particleSize) : 0.0f;
    const float x = seed * 7.31f;
    return s * (0.85f + 0.3f * (x - std::floor(x)));
}

float spriteCrossSection(float opacity, float size) {
    if (!(opacity > 0.0f) || !(size > 0.0f) || !std::isfinite(opacity) || !std::isfinite(size)) return 0.0f;
    const float radius = 0.5f * size;
    return std::min(opacity, 1.0f) * 3.14159265f * radius * radius / 3.0f;
}

float keyLightReaching(float t) {
    t = std::clamp(std::isfinite(t) ? t : 1.0f, 0.0f, 1.0f);
    // Octave i: extinction 2^-i, weight 2^-i (t^(2^-i) is exp(-tau 2^-i)), normalised to 1 at t = 1.
    const float t1 = std::sqrt(t), t2 = std::sqrt(t1);
    return (t + 0.5f * t1 + 0.25f * t2) / 1.75f;
}

float speciesFraction(const TracerArrays& t, Species species, std::size_t i) {
    const std::span<const float> v = species == Species::Fuel ? t.fuel : species == Species::Flame ? t.flame : t.smoke;
    return i < v.size() ? v[i] : 0.0f;
}

namespace {

// Points in the light's frame: u, v across the light, w towards it (m).
struct LightFrame {
    pyro::Vec3 e1, e2, toLight;
    pyro::Vec3 of(pyro::Vec3 p) const { return {pyro::dot(p, e1), pyro::dot(p, e2), pyro::dot(p, toLight)}; }
};

// Nodes at origin + (i, j, k) * cell, k along the light; a column (i, j) is contiguous.
struct ColumnGrid {
    pyro::Vec3 origin;
    float cell = 1.0f;
    int ni = 0, nj = 0, nk = 0;
    std::size_t size() const { return std::size_t(ni) * std::size_t(nj) * std::size_t(nk); }
    std::size_t index(int i, int j, int k) const {
        return (std::size_t(i) * std::size_t(nj) + std::size_t(j)) * std::size_t(nk) + std::size_t(k);
    }
};

// The node below q and q's fractions past it, in grid units (a point far outside lands on a
// node just outside, so that the conversion to int stays defined).
struct Cell {
    int i = -1, j = 0, k = 0;
    float fx = 0, fy = 0, fz = 0;
};
Cell locate(const ColumnGrid& g, pyro::Vec3 q) {
    auto units = [&](float v, float o, int count) { return std::clamp((v - o) / g.cell, -2.0f, float(count) + 1.0f); };
    const float x = units(q.x, g.origin.x, g.ni), y = units(q.y, g.origin.y, g.nj), z = units(q.z, g.origin.z, g.nk);
    const float bx = std::floor(x), by = std::floor(y), bz = std::floor(z);
    return {int(bx), int(by), int(bz), x - bx, y - by, z - bz};
}

float weight(const Cell& c, int di, int dj, int dk) {
    return (di ? c.fx : 1.0f - c.fx) * (dj ? c.fy : 1.0f - c.fy) * (dk ? c.fz : 1.0f - c.fz);
}

}  // namespace

std::vector<float> keyLightTransmittance(std::span<const pyro::Vec3> points, std::span<const float> crossSection,
                                         pyro::Vec3 toLight, const ShadowGridLimits& limits) {
    if (points.size() != crossSection.size())
        throw std::invalid_argument("keyLightTransmittance: " + std::to_string(points.size()) + " points but " +
                                    std::to_string(crossSection.size()) + " cross-sections");
    const std::size_t n = points.size();
    std::vector<float> transmittance(n, 1.0f);
    if (n == 0 || !pyro::usableDirection(toLight)) return transmittance;
    LightFrame frame;
    frame.toLight = pyro::normalized(toLight);
    pyro::basisAround(frame.toLight, frame.e1, frame.e2);
    auto casts = [&](std::size_t i) {
        return crossSection[i] > 0.0f && std::isfinite(crossSection[i]) && pyro::isFinite(points[i]);
    };

    // The casters' extent in the light's frame.
    const pyro::Box extent = pyro::parallelReduce(
        n, pyro::Box{},
        [&](std::size_t b, std::size_t e) {
            pyro::Box x;
            for (std::size_t i = b; i < e; ++i)
                if (casts(i)) x.include(frame.of(points[i]));
            return x;
        },
        [](pyro::Box a, const pyro::Box& b) {
            a.include(b);
            return a;
        });
    if (extent.empty()) return transmittance;

    // One empty node of margin on every side, so every caster's eight nodes lie inside.
    ColumnGrid g;
    const pyro::Vec3 span = extent.extent();
    const float largest = std::max({span.x, span.y, span.z});
    g.cell = std::max({limits.cell, largest / float(std::max(limits.maxCellsPerAxis, 2)), 1e-6f});
    g.origin = extent.min - pyro::Vec3{g.cell, g.cell, g.cell};
    auto nodes = [&](float s) { return int(std::ceil(s / g.cell)) + 3; };
    g.ni = nodes(span.x);
    g.nj = nodes(span.y);
    g.nk = nodes(span.z);

    // Each caster's cell; then the casters in order of their cell's first index (a stable counting
    // sort over fixed chunks), so that each plane of nodes sums its casters in one fixed order.
    std::vector<Cell> cells(n);
    pyro::parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i)
            if (casts(i)) cells[i] = locate(g, frame.of(points[i]));
    });
    constexpr std::size_t kChunk = 8192;
    const std::size_t chunks = (n + kChunk - 1) / kChunk, planes = std::size_t(g.ni);
    std::vector<std::uint32_t> count(chunks * planes, 0);  // [chunk][plane]
    pyro::parallelFor(chunks, [&](std::size_t c0, std::size_t c1) {
        for (std::size_t c = c0; c < c1; ++c)
            for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i)
                if (cells[i].i >= 0) ++count[c * planes + std::size_t(cells[i].i)];
    }, 1);
    std::vector<std::uint32_t> planeStart(planes + 1, 0), offset(chunks * planes, 0);
    std::uint32_t running = 0;
    for (std::size_t p = 0; p < planes; ++p) {
        planeStart[p] = running;
        for (std::size_t c = 0; c < chunks; ++c) {
            offset[c * planes + p] = running;
            running += count[c * planes + p];
        }
    }
    planeStart[planes] = running;
    std::vector<std::uint32_t> order(running);
    pyro::parallelFor(chunks, [&](std::size_t c0, std::size_t c1) {
        for (std::size_t c = c0; c < c1; ++c)
            for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i)
                if (cells[i].i >= 0) order[offset[c * planes + std::size_t(cells[i].i)]++] = std::uint32_t(i);
    }, 1);

    // Each plane of nodes takes the optical depth across a cell (sigma / cell^2) of the casters
    // whose cell touches it: those of the plane below (their upper corners), then its own.
    const float perArea = 1.0f / (g.cell * g.cell);
    std::vector<float> depth(g.size(), 0.0f);
    pyro::parallelFor(planes, [&](std::size_t p0, std::size_t p1) {
        for (std::size_t p = p0; p < p1; ++p)
            for (int di = 1; di >= 0; --di) {
                if (p < std::size_t(di)) continue;
                const std::size_t bucket = p - std::size_t(di);
                for (std::uint32_t r = planeStart[bucket]; r < planeStart[bucket + 1]; ++r) {
                    const std::uint32_t i = order[r];
                    const Cell& c = cells[i];
                    const float d = crossSection[i] * perArea;
                    for (int dj = 0; dj <= 1; ++dj)
                        for (int dk = 0; dk <= 1; ++dk)
                            depth[g.index(int(p), c.j + dj, c.k + dk)] += d * weight(c, di, dj, dk);
                }
            }
    }, 1);

    // Per column, from the light's side down: the optical depth of the nodes above each node.
    std::vector<float> above(g.size(), 0.0f);
    const std::size_t columns = std::size_t(g.ni) * std::size_t(g.nj);
    pyro::parallelFor(columns, [&](std::size_t c0, std::size_t c1) {
        for (std::size_t col = c0; col < c1; ++col) {
            const std::size_t base = col * std::size_t(g.nk);
            double sum = 0.0;
            for (int k = g.nk - 1; k >= 0; --k) {
                above[base + std::size_t(k)] = float(sum);
                sum += double(depth[base + std::size_t(k)]);
            }
        }
    }, 64);

    // Read it back a cell towards the light from every point: past the grid's top or sides
    // nothing shades; below its bottom the whole column does.
    pyro::parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            if (!pyro::isFinite(points[i])) continue;
            Cell c = locate(g, frame.of(points[i]) + pyro::Vec3{0.0f, 0.0f, g.cell});
            if (c.i < 0 || c.j < 0 || c.i >= g.ni - 1 || c.j >= g.nj - 1 || c.k >= g.nk - 1) continue;
            if (c.k < 0) c = {c.i, c.j, 0, c.fx, c.fy, 0.0f};
            float tau = 0.0f;
            for (int corner = 0; corner < 8; ++corner) {
                const int di = corner & 1, dj = corner >> 1 & 1, dk = corner >> 2 & 1;
                tau += weight(c, di, dj, dk) * above[g.index(c.i + di, c.j + dj, c.k + dk)];
            }
            transmittance[i] = std::exp(-std::max(tau, 0.0f));
        }
    });
    return transmittance;
}

std::vector<float> tracerKeyLight(const std::vector<RenderLayer>& allLayers, const Lighting& lighting,
                                  const TracerArrays& tracers, std::size_t maxLayers) {
    const std::span<const RenderLayer> layers(allLayers.data(), std::min(allLayers.size(), maxLayers));
    if (!(lighting.ambient < 1.0f) || !pyro::usableDirection(lighting.keyDirection)) return {};
    float largest = 0.0f;  // m, the largest casting sprite
    for (const RenderLayer& L : layers)
        if (L.blend == BlendMode::Alpha && L.shadow > 0.0f && std::isfinite(L.shadow))
            largest = std::max(largest, 1.15f * (std::isfinite(L.particleSize) ? L.particleSize : 0.0f));
    if (!(largest > 0.0f)) return {};
    const std::size_t n = tracers.position.size();
    std::vector<float> crossSection(n, 0.0f);
    pyro::parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const float seed = spriteSeed(std::uint32_t(i));
            float sigma = 0.0f;
            for (const RenderLayer& L : layers) {
                if (L.blend != BlendMode::Alpha || !(L.shadow > 0.0f)) continue;
                const float a = layerStrength(L, speciesFraction(tracers, L.species, i));
                if (a < kVisibleStrength) continue;  // not drawn: casts nothing
                sigma += std::min(L.shadow, 100.0f) * spriteCrossSection(a, spriteSize(L, seed));
            }
            crossSection[i] = sigma;
        }
    });
    ShadowGridLimits limits;
    limits.cell = 0.5f * largest;  // half the largest sprite: the shadow is about as soft as the sprites
    std::vector<float> light = keyLightTransmittance(tracers.position, crossSection, lighting.keyDirection, limits);
    pyro::parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) light[i] = keyLightReaching(light[i]);
    });
    return light;
}

}  // namespace pyro::nodes
