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
    // Bins `points` into cubic cells of cutoff/2. Cells are keyed by their integer coordinates
    // and only occupied cells exist (points sorted by key), so sparse, spread-out particles cost
    // no more than dense ones. Afterwards forEachCandidate visits every point within `cutoff`.
    void build(std::span<const Vec3> points, float cutoff);

    // Calls f(index) for every binned point in the cells around p that may lie within the
    // cutoff (callers test the distance). Each row of cells is one contiguous index range.
    template <class F>
    void forEachCandidate(Vec3 p, F&& f) const {
        if (order_.empty()) return;
        const std::int64_t ci = coord(p.x, origin_.x), cj = coord(p.y, origin_.y), ck = coord(p.z, origin_.z);
        const std::int64_t i0 = std::max<std::int64_t>(ci - reach_, 0), i1 = std::min<std::int64_t>(ci + reach_, kMask);
        for (std::int64_t k = std::max<std::int64_t>(ck - reach_, 0); k <= std::min<std::int64_t>(ck + reach_, kMask); ++k)
            for (std::int64_t j = std::max<std::int64_t>(cj - reach_, 0); j <= std::min<std::int64_t>(cj + reach_, kMask);
                 ++j) {
                const std::uint64_t lo = key(i0, j, k), hi = key(i1, j, k);
                // One search for the row's start; the row is the run of keys up to hi.
                const std::size_t n = keys_.size();
                for (std::size_t s = std::size_t(std::lower_bound(keys_.begin(), keys_.end(), lo) - keys_.begin());
                     s < n && keys_[s] <= hi; ++s)
                    f(order_[s]);
            }
    }
    float cutoff() const { return cutoff_; }

private:
    static constexpr std::int64_t kMask = (std::int64_t(1) << 21) - 1;
    static std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
        return (std::uint64_t(k) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(i);
    }
    std::int64_t coord(float v, float o) const {
        const float u = (v - o) * inv_;
        if (!(u >= 0.0f)) return 0;  // also NaN
        if (u >= float(kMask)) return kMask;
        return std::int64_t(u);
    }
    Vec3 origin_;
    float inv_ = 1.0f, cutoff_ = 0.0f;
    int reach_ = 2;
    std::vector<std::uint64_t> keys_;    // sorted cell keys, one per point
    std::vector<std::uint32_t> order_;   // point indices in key order (ties: by index)
    std::vector<std::uint64_t> pointKey_;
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
