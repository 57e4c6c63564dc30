#include "sim/neighbors.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pyrograph/core/parallel.h"

namespace pyro::sim {

void CellList::build(std::span<const Vec3> points, float cutoff) {
    const std::size_t n = points.size();
    cutoff_ = cutoff;
    order_.clear();
    keys_.clear();
    cellStart_.clear();
    sx_.clear();
    sy_.clear();
    sz_.clear();
    dense_ = false;
    if (n == 0 || !(cutoff > 0.0f) || !std::isfinite(cutoff)) return;
    Box box = finiteBounds(points);
    if (box.empty()) box.include(Vec3{});
    const Vec3 ext = box.extent();
    const float longest = std::max({ext.x, ext.y, ext.z});
    // Cells of a little over half the cutoff, but never more than 2^21 per axis.
    cell_ = std::max(0.5f * kCellOverHalfCutoff * cutoff, longest / float(kMask - 1));
    origin_ = box.min;
    inv_ = 1.0f / cell_;
    // Points whose cells are `reach_` + 1 apart along an axis are more than reach_ cells apart
    // in space, beyond the cutoff, as long as binning moves no point by more than `slack` cells:
    // the float error of (v - o) / cell, about 1.2e-7 of the cell count along the axis, kept
    // at no less than 1e-4. With cutoff / cell <= 2 / 1.001 and at most 2^21 cells along an axis
    // (slack <= 0.51), reach_ is 2 for all but huge spreads and never more than 4.
    const float slack = std::min(std::max(1e-4f, 2.4e-7f * longest * inv_), 0.51f);
    reach_ = int(std::floor(cutoff * inv_ + 2.0f * slack)) + 1;
    nx_ = coord(box.max.x, origin_.x) + 1;
    ny_ = coord(box.max.y, origin_.y) + 1;
    nz_ = coord(box.max.z, origin_.z) + 1;
    // A dense table while it costs at most 32 entries per point (or 1 MiB) and 64 MiB in all.
    // A plume is mostly empty space around its particles: at the campfire's 4,096 vortons the
    // box holds about 28 cells per vorton, and the sparse table's binary search per row of
    // cells made the neighbour rows 1.7x slower to build than the dense table's lookups.
    const double cells = double(nx_) * double(ny_) * double(nz_);
    dense_ = cells <= std::max(32.0 * double(n), 262144.0) && cells <= 16777216.0;
    order_.resize(n);
    if (dense_) {
        // Counting sort by cell: O(n), stable, so each cell keeps its points in index order.
        pointCell_.resize(n);
        parallelFor(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                const Vec3 p = points[i];
                const std::int64_t ci = std::min(coord(p.x, origin_.x), nx_ - 1);
                const std::int64_t cj = std::min(coord(p.y, origin_.y), ny_ - 1);
                const std::int64_t ck = std::min(coord(p.z, origin_.z), nz_ - 1);
                pointCell_[i] = std::uint32_t(ci + nx_ * (cj + ny_ * ck));
            }
        });
        cellStart_.assign(std::size_t(cells) + 1, 0);
        for (std::size_t i = 0; i < n; ++i) ++cellStart_[pointCell_[i] + 1];
        for (std::size_t c = 1; c < cellStart_.size(); ++c) cellStart_[c] += cellStart_[c - 1];
        cursor_.assign(cellStart_.begin(), cellStart_.end() - 1);
        for (std::size_t i = 0; i < n; ++i) order_[cursor_[pointCell_[i]]++] = std::uint32_t(i);
    } else {
        pointKey_.resize(n);
        parallelFor(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                const Vec3 p = points[i];
                pointKey_[i] = key(coord(p.x, origin_.x), coord(p.y, origin_.y), coord(p.z, origin_.z));
                order_[i] = std::uint32_t(i);
            }
        });
        // Sort by (key, index): a strict total order, so the result is unique.
        std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
            return pointKey_[a] < pointKey_[b] || (pointKey_[a] == pointKey_[b] && a < b);
        });
        keys_.resize(n);
        for (std::size_t s = 0; s < n; ++s) keys_[s] = pointKey_[order_[s]];
    }
    // kSlotPadding entries past the last slot at +infinity, so that a vector of 8 slots may
    // start at any slot: its lanes past the end lie beyond every cutoff.
    const float far = std::numeric_limits<float>::infinity();
    sx_.assign(n + kSlotPadding, far);
    sy_.assign(n + kSlotPadding, far);
    sz_.assign(n + kSlotPadding, far);
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t s = b; s < e; ++s) {
            const Vec3 p = points[order_[s]];
            sx_[s] = p.x;
            sy_[s] = p.y;
            sz_[s] = p.z;
        }
    });
}

void CellList::cellOfSlot(std::size_t s, std::int64_t& i, std::int64_t& j, std::int64_t& k, std::size_t& begin,
                          std::size_t& end) const {
    if (dense_) {
        const std::uint32_t c = pointCell_[order_[s]];
        i = std::int64_t(c) % nx_;
        j = std::int64_t(c) / nx_ % ny_;
        k = std::int64_t(c) / (nx_ * ny_);
        begin = cellStart_[c];
        end = cellStart_[c + 1];
        return;
    }
    const std::uint64_t key = keys_[s];
    i = std::int64_t(key & std::uint64_t(kMask));
    j = std::int64_t(key >> 21 & std::uint64_t(kMask));
    k = std::int64_t(key >> 42);
    begin = std::size_t(std::lower_bound(keys_.begin(), keys_.end(), key) - keys_.begin());
    end = std::size_t(std::upper_bound(keys_.begin(), keys_.end(), key) - keys_.begin());
}

namespace {
// Integral over the ball |z| < a of z_1^2 exp(-|z|^2) (m = 2) or exp(-|z|^2) (m = 0), in 3-D.
double truncatedMoment(int m, double a) {
    const int steps = 4000;
    const double h = a / steps;
    double sum = 0.0;
    for (int i = 0; i <= steps; ++i) {
        const double r = h * i;
        const double f = std::pow(r, 2 + m) * std::exp(-r * r);
        sum += f * ((i == 0 || i == steps) ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    const double radial = sum * h / 3.0;                 // int_0^a r^(2+m) e^{-r^2} dr
    const double pi = 3.14159265358979323846;
    return m == 2 ? (4.0 * pi / 3.0) * radial : 4.0 * pi * radial;  // <z_1^2> = r^2/3
}
}  // namespace

float pseNormalisation() {
    static const float c = float(2.0 / truncatedMoment(2, kPseCutoff));
    return c;
}

float smoothingNormalisation() {
    static const float c = float(1.0 / truncatedMoment(0, kPseCutoff));
    return c;
}

}  // namespace pyro::sim
