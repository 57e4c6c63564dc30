// Uniform-grid cell list over a set of points, for neighbour searches within a cutoff.
//
// Points are binned into cubic cells and stored cell by cell ("slots"), with a copy of their
// coordinates in slot order, so a neighbour search reads contiguous memory. Inside a cell,
// points keep index order, so the order in which neighbours are visited depends only on the
// positions, never on threads.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "pyrograph/core/vec3.h"

namespace pyro::sim {

class CellList {
public:
    // Bins `points` into cubic cells of a little over cutoff/2, so that points whose cells are
    // two apart along an axis may lie within the cutoff and three apart cannot, float rounding
    // included. When the cells of the points' bounding box are few enough (a few per point), a
    // dense table holds each cell's first slot; otherwise only occupied cells exist (slots
    // sorted by cell key, found by binary search), so sparse, spread-out particles cost no more
    // than dense ones. Non-finite points are binned in clamped cells; callers' distance tests
    // reject them.
    void build(std::span<const Vec3> points, float cutoff);

    // Calls row(s0, s1) for every run of slots [s0, s1) that may hold points within `cutoff`
    // of p (callers test the distance). A run is one row of cells along x, trimmed to the
    // sphere of radius cutoff around p: rows whose slab is farther than the cutoff are
    // skipped and each row covers only the cells the sphere's chord crosses.
    template <class F>
    void forEachRow(Vec3 p, F&& row) const;

    // The slots after a point that may hold points within the cutoff of it, found once for
    // every point of its cell: each pair of points is then met once, from the one in the lower
    // slot. A point in slot a of the cell meets [a + 1, ownRowEnd) (the rest of its cell and
    // of its row of cells), then runs[0 .. count): rows of cells that are not trimmed to the
    // point's sphere, so callers test the distance. All in ascending slot order.
    struct CellRuns {
        // Rows after the own one: (reach + 1)(2 reach + 1) - reach - 1, and reach <= 4 (build()).
        static constexpr int kMaxRuns = 40;
        std::size_t begin = 0, end = 0;  // the cell's slots
        std::size_t ownRowEnd = 0;
        int count = 0;
        std::size_t runBegin[kMaxRuns], runEnd[kMaxRuns];
    };
    // Calls cell(runs) for every cell that holds a slot of [slotBegin, slotEnd), in slot order.
    // One lookup per cell and row of cells, where forEachRow makes one per point and row: a
    // cell of half the cutoff holds one or two vortons of a plume, and the per-point rows'
    // trimming cost more than the candidates it saved.
    template <class F>
    void forEachCellAfter(std::size_t slotBegin, std::size_t slotEnd, F&& cell) const;

    // Calls f(index) for every candidate point (index into the built span).
    template <class F>
    void forEachCandidate(Vec3 p, F&& f) const {
        forEachRow(p, [&](std::size_t s0, std::size_t s1) {
            for (std::size_t s = s0; s < s1; ++s) f(order_[s]);
        });
    }

    // Readable entries of x(), y() and z() past size() (at +infinity): loops may read 8 slots
    // from any slot on.
    static constexpr std::size_t kSlotPadding = 8;

    float cutoff() const { return cutoff_; }
    std::size_t size() const { return order_.size(); }
    // Slot s holds point order()[s] at (x()[s], y()[s], z()[s]).
    const std::uint32_t* order() const { return order_.data(); }
    const float* x() const { return sx_.data(); }  // size() + kSlotPadding entries
    const float* y() const { return sy_.data(); }
    const float* z() const { return sz_.data(); }
    bool dense() const { return dense_; }

private:
    static constexpr std::int64_t kMask = (std::int64_t(1) << 21) - 1;
    static constexpr float kCellOverHalfCutoff = 1.001f;
    static std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
        return (std::uint64_t(k) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(i);
    }
    std::int64_t coord(float v, float o) const {
        const float u = (v - o) * inv_;
        if (!(u >= 0.0f)) return 0;  // also NaN
        if (u >= float(kMask)) return kMask;
        return std::int64_t(u);
    }
    // The cell of slot s: its coordinates and its slots.
    void cellOfSlot(std::size_t s, std::int64_t& i, std::int64_t& j, std::int64_t& k, std::size_t& begin,
                    std::size_t& end) const;
    // Slots of cells i0..i1 of row (j, k).
    void rowSlots(std::int64_t i0, std::int64_t i1, std::int64_t j, std::int64_t k, std::size_t& s0,
                  std::size_t& s1) const {
        if (dense_) {
            const std::size_t base = std::size_t(nx_) * (std::size_t(j) + std::size_t(ny_) * std::size_t(k));
            s0 = cellStart_[base + std::size_t(i0)];
            s1 = cellStart_[base + std::size_t(i1) + 1];
            return;
        }
        const std::uint64_t lo = key(i0, j, k), hi = key(i1, j, k);
        s0 = std::size_t(std::lower_bound(keys_.begin(), keys_.end(), lo) - keys_.begin());
        s1 = s0;
        while (s1 < keys_.size() && keys_[s1] <= hi) ++s1;
    }

    Vec3 origin_;
    float inv_ = 1.0f, cell_ = 1.0f, cutoff_ = 0.0f;
    int reach_ = 2;  // cells along an axis within which points may lie within the cutoff
    bool dense_ = false;
    std::int64_t nx_ = 0, ny_ = 0, nz_ = 0;  // cells per axis (dense table)
    std::vector<std::uint32_t> cellStart_;   // dense: first slot of each cell, plus the end
    std::vector<std::uint64_t> keys_;        // sparse: cell key of each slot, ascending
    std::vector<std::uint32_t> order_;       // point index of each slot
    std::vector<float> sx_, sy_, sz_;        // point coordinates in slot order
    std::vector<std::uint64_t> pointKey_;
    std::vector<std::uint32_t> pointCell_, cursor_;
};

template <class F>
void CellList::forEachCellAfter(std::size_t slotBegin, std::size_t slotEnd, F&& cell) const {
    slotEnd = std::min(slotEnd, order_.size());
    const std::int64_t R = reach_;
    const std::int64_t jMax = dense_ ? ny_ - 1 : kMask, kMax = dense_ ? nz_ - 1 : kMask, iMax = dense_ ? nx_ - 1 : kMask;
    CellRuns cr;
    for (std::size_t s = slotBegin; s < slotEnd; s = cr.end) {
        std::int64_t ci, cj, ck;
        cellOfSlot(s, ci, cj, ck, cr.begin, cr.end);
        const std::int64_t i0 = std::max<std::int64_t>(ci - R, 0), i1 = std::min(ci + R, iMax);
        std::size_t s0, s1;
        rowSlots(ci, i1, cj, ck, s0, s1);
        cr.ownRowEnd = s1;
        cr.count = 0;
        // Rows after the own one: the rest of this z layer, then the next R layers.
        for (std::int64_t k = ck; k <= std::min(ck + R, kMax); ++k)
            for (std::int64_t j = std::max<std::int64_t>(k == ck ? cj + 1 : cj - R, 0); j <= std::min(cj + R, jMax); ++j) {
                rowSlots(i0, i1, j, k, s0, s1);
                if (s1 > s0) {
                    cr.runBegin[cr.count] = s0;
                    cr.runEnd[cr.count] = s1;
                    ++cr.count;
                }
            }
        cell(static_cast<const CellRuns&>(cr));
    }
}

template <class F>
void CellList::forEachRow(Vec3 p, F&& row) const {
    if (order_.empty() || !isFinite(p)) return;
    const float cut = cutoff_;
    const float cut2 = cut * cut;
    // Conservative slab distances: shrunk by a relative 1e-4 so rounding never drops a row
    // that holds a point inside the cutoff (extra candidates are tested by the caller).
    constexpr float kShrink = 0.9999f;
    const std::int64_t cj = coord(p.y, origin_.y), ck = coord(p.z, origin_.z);
    const std::int64_t jMax = dense_ ? ny_ - 1 : kMask, kMax = dense_ ? nz_ - 1 : kMask, iMax = dense_ ? nx_ - 1 : kMask;
    const std::int64_t k0 = coord(p.z - cut, origin_.z), k1 = std::min(coord(p.z + cut, origin_.z), kMax);
    const std::int64_t j0 = coord(p.y - cut, origin_.y), j1 = std::min(coord(p.y + cut, origin_.y), jMax);
    auto slabDistance = [&](std::int64_t c, std::int64_t cp, float v, float o) {
        if (c == cp) return 0.0f;
        const float lo = o + float(c) * cell_, hi = o + float(c + 1) * cell_;
        return std::max(0.0f, std::max(lo - v, v - hi)) * kShrink;
    };
    for (std::int64_t k = k0; k <= k1; ++k) {
        const float dz = slabDistance(k, ck, p.z, origin_.z);
        const float rz2 = cut2 - dz * dz;
        if (rz2 < 0.0f) continue;
        for (std::int64_t j = j0; j <= j1; ++j) {
            const float dy = slabDistance(j, cj, p.y, origin_.y);
            const float r2 = rz2 - dy * dy;
            if (r2 < 0.0f) continue;
            const float half = std::sqrt(r2) * 1.0001f + 1e-6f * cut;
            const std::int64_t i0 = coord(p.x - half, origin_.x), i1 = std::min(coord(p.x + half, origin_.x), iMax);
            if (i0 > i1) continue;
            std::size_t s0, s1;
            rowSlots(i0, i1, j, k, s0, s1);
            if (s1 > s0) row(s0, s1);
        }
    }
}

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
