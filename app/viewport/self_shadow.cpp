#include "self_shadow.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "pyrograph/core/description.h"

namespace pyro::app {

float spriteCrossSection(float opacity, float size) {
    if (!(opacity > 0.0f) || !(size > 0.0f) || !std::isfinite(opacity) || !std::isfinite(size)) return 0.0f;
    const float radius = 0.5f * size;
    return std::min(opacity, 1.0f) * 3.14159265f * radius * radius / 3.0f;
}

namespace {

// Points in the light's frame: u, v across the light, w towards it (m).
struct LightFrame {
    pyro::Vec3 e1, e2, toLight;
    pyro::Vec3 of(pyro::Vec3 p) const { return {pyro::dot(p, e1), pyro::dot(p, e2), pyro::dot(p, toLight)}; }
};

struct Extent {
    pyro::Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    void include(pyro::Vec3 q) {
        lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
        hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
    }
    void include(const Extent& o) { include(o.lo); include(o.hi); }
    bool empty() const { return !(lo.x <= hi.x); }
};

// Nodes at origin + (i, j, k) * cell, k along the light; a column (i, j) is contiguous.
struct ColumnGrid {
    pyro::Vec3 origin;
    float cell = 1.0f;
    int ni = 0, nj = 0, nk = 0;
    std::size_t size() const { return std::size_t(ni) * std::size_t(nj) * std::size_t(nk); }
    std::size_t index(int i, int j, int k) const { return (std::size_t(i) * std::size_t(nj) + std::size_t(j)) * std::size_t(nk) + std::size_t(k); }
};

// The node below q and q's fractions past it, in grid units (a point far outside lands on a
// node just outside, so that the conversion to int stays defined).
struct Cell {
    int i, j, k;
    float fx, fy, fz;
};
Cell locate(const ColumnGrid& g, pyro::Vec3 q) {
    auto units = [&](float v, float o, int count) { return std::clamp((v - o) / g.cell, -2.0f, float(count) + 1.0f); };
    const float x = units(q.x, g.origin.x, g.ni), y = units(q.y, g.origin.y, g.nj), z = units(q.z, g.origin.z, g.nk);
    const float bx = std::floor(x), by = std::floor(y), bz = std::floor(z);
    return {int(bx), int(by), int(bz), x - bx, y - by, z - bz};
}

}  // namespace

std::vector<float> keyLightTransmittance(const std::vector<pyro::Vec3>& points, const std::vector<float>& crossSection,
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
    const Extent extent = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, n, 8192), Extent{},
        [&](const tbb::blocked_range<std::size_t>& r, Extent e) {
            for (std::size_t i = r.begin(); i < r.end(); ++i)
                if (casts(i)) e.include(frame.of(points[i]));
            return e;
        },
        [](Extent a, const Extent& b) { a.include(b); return a; });
    if (extent.empty()) return transmittance;

    // One empty node of margin on every side, so every caster's eight nodes lie inside.
    ColumnGrid g;
    const pyro::Vec3 span = extent.hi - extent.lo;
    const float largest = std::max({span.x, span.y, span.z});
    const int maxCells = std::max(limits.maxCellsPerAxis, 2);
    g.cell = std::max({limits.cell, largest / float(maxCells), 1e-6f});
    g.origin = extent.lo - pyro::Vec3{g.cell, g.cell, g.cell};
    auto nodes = [&](float s) { return int(std::ceil(s / g.cell)) + 3; };
    g.ni = nodes(span.x);
    g.nj = nodes(span.y);
    g.nk = nodes(span.z);

    // Spread each caster's optical depth across a cell (sigma / cell^2) over its eight nodes.
    const float perArea = 1.0f / (g.cell * g.cell);
    tbb::enumerable_thread_specific<std::vector<float>> partial([&] { return std::vector<float>(g.size(), 0.0f); });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<float>& depth = partial.local();
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            if (!casts(i)) continue;
            const Cell c = locate(g, frame.of(points[i]));
            const float d = crossSection[i] * perArea;
            for (int corner = 0; corner < 8; ++corner) {
                const int di = corner & 1, dj = corner >> 1 & 1, dk = corner >> 2 & 1;
                const float w = (di ? c.fx : 1.0f - c.fx) * (dj ? c.fy : 1.0f - c.fy) * (dk ? c.fz : 1.0f - c.fz);
                depth[g.index(c.i + di, c.j + dj, c.k + dk)] += d * w;
            }
        }
    });

    // Per column, from the light's side down: the optical depth of the nodes above each node.
    std::vector<float> above(g.size(), 0.0f);
    const int columns = g.ni * g.nj;
    tbb::parallel_for(tbb::blocked_range<int>(0, columns, 16), [&](const tbb::blocked_range<int>& r) {
        for (int col = r.begin(); col < r.end(); ++col) {
            const std::size_t base = std::size_t(col) * std::size_t(g.nk);
            double sum = 0.0;
            for (int k = g.nk - 1; k >= 0; --k) {
                above[base + std::size_t(k)] = float(sum);
                for (const std::vector<float>& depth : partial) sum += double(depth[base + std::size_t(k)]);
            }
        }
    });

    // Read it back a cell towards the light from every point, so that a point's own sprite and
    // those level with it (which share its nodes) do not shade it: past the grid's top or sides
    // nothing shades; below its bottom the whole column does.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            if (!pyro::isFinite(points[i])) continue;
            Cell c = locate(g, frame.of(points[i]) + pyro::Vec3{0.0f, 0.0f, g.cell});
            if (c.i < 0 || c.j < 0 || c.i >= g.ni - 1 || c.j >= g.nj - 1 || c.k >= g.nk - 1) continue;
            if (c.k < 0) c = {c.i, c.j, 0, c.fx, c.fy, 0.0f};
            float tau = 0.0f;
            for (int corner = 0; corner < 8; ++corner) {
                const int di = corner & 1, dj = corner >> 1 & 1, dk = corner >> 2 & 1;
                const float w = (di ? c.fx : 1.0f - c.fx) * (dj ? c.fy : 1.0f - c.fy) * (dk ? c.fz : 1.0f - c.fz);
                tau += w * above[g.index(c.i + di, c.j + dj, c.k + dk)];
            }
            transmittance[i] = std::exp(-std::max(tau, 0.0f));
        }
    });
    return transmittance;
}

}  // namespace pyro::app
