// Uniform-grid cell list over a set of points, for neighbour searches within a cutoff.
//
// Points are binned by a counting sort (stable: points keep index order inside a cell), so the
// order in which neighbours are visited depends only on the positions, never on threads.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "pyrograph/core/vec3.h"

namespace pyro::sim {

class CellList {
public:
    // Bins `points` into cubic cells of at least cutoff/2 (larger if the box would need too
    // many cells). Afterwards forEachCandidate visits every point within `cutoff` of a query.
    void build(std::span<const Vec3> points, float cutoff);

    // Calls f(index) for every binned point in the cells around p that may lie within the
    // cutoff (callers test the distance). Visits rows of cells as contiguous index ranges.
    template <class F>
    void forEachCandidate(Vec3 p, F&& f) const {
        if (order_.empty()) return;
        int ci = cellCoord(p.x, origin_.x, nx_), cj = cellCoord(p.y, origin_.y, ny_),
            ck = cellCoord(p.z, origin_.z, nz_);
        const int i0 = std::max(ci - reach_, 0), i1 = std::min(ci + reach_, nx_ - 1);
        const int j0 = std::max(cj - reach_, 0), j1 = std::min(cj + reach_, ny_ - 1);
        const int k0 = std::max(ck - reach_, 0), k1 = std::min(ck + reach_, nz_ - 1);
        for (int k = k0; k <= k1; ++k)
            for (int j = j0; j <= j1; ++j) {
                const std::size_t row = (std::size_t(k) * std::size_t(ny_) + std::size_t(j)) * std::size_t(nx_);
                const std::uint32_t b = start_[row + std::size_t(i0)], e = start_[row + std::size_t(i1) + 1];
                for (std::uint32_t s = b; s < e; ++s) f(order_[s]);
            }
    }
    float cutoff() const { return cutoff_; }

private:
    int cellCoord(float v, float o, int n) const {
        float u = (v - o) * inv_;
        if (!(u >= 0.0f)) return 0;  // also NaN
        if (u >= float(n - 1)) return n - 1;
        return int(u);
    }
    Vec3 origin_;
    float inv_ = 1.0f, cutoff_ = 0.0f;
    int nx_ = 0, ny_ = 0, nz_ = 0, reach_ = 1;
    std::vector<std::uint32_t> start_;   // per cell, first slot in order_ (size cells+1)
    std::vector<std::uint32_t> order_;   // point indices sorted by cell
    std::vector<std::uint32_t> cellOf_;  // cell of each point
    std::vector<std::uint32_t> fill_;    // counting-sort cursors
};

// Particle-strength-exchange kernel: eta_eps(r) = C / eps^3 * exp(-r^2/eps^2), truncated at
// r = kPseCutoff * eps, with C chosen so the truncated kernel's second moment is exactly 2
// (the Degond-Mas-Gallic normalisation), which makes the PSE operator approximate the
// Laplacian with unit coefficient at every resolution.
inline constexpr float kPseCutoff = 3.0f;  // in units of eps
float pseNormalisation();                  // C above
// Smoothing kernel W_eps(r) = C_W / eps^3 exp(-r^2/eps^2), truncated at the same cutoff,
// with C_W making its integral exactly 1 (used for SPH gradients).
float smoothingNormalisation();

}  // namespace pyro::sim
