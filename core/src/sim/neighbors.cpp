#include "sim/neighbors.h"

#include <algorithm>
#include <cmath>

#include "pyrograph/core/parallel.h"

namespace pyro::sim {

void CellList::build(std::span<const Vec3> points, float cutoff) {
    const std::size_t n = points.size();
    order_.resize(n);
    cellOf_.resize(n);
    cutoff_ = cutoff;
    if (n == 0 || !(cutoff > 0.0f) || !std::isfinite(cutoff)) {
        order_.clear();
        nx_ = ny_ = nz_ = 0;
        return;
    }
    Box box = parallelReduce(
        n, Box{},
        [&](std::size_t b, std::size_t e) {
            Box bx;
            for (std::size_t i = b; i < e; ++i)
                if (isFinite(points[i])) bx.include(points[i]);
            return bx;
        },
        [](Box a, const Box& b) { a.include(b); return a; });
    if (box.empty()) box.include(Vec3{});
    const Vec3 ext = box.extent();
    float cell = 0.5f * cutoff;
    // Keep the number of cells proportional to the number of points.
    const double maxCells = std::max<double>(64.0, 8.0 * double(n));
    for (;;) {
        const double cx = std::floor(ext.x / cell) + 1, cy = std::floor(ext.y / cell) + 1,
                     cz = std::floor(ext.z / cell) + 1;
        if (cx * cy * cz <= maxCells) break;
        cell *= 1.25f;
    }
    origin_ = box.min;
    inv_ = 1.0f / cell;
    nx_ = int(std::floor(ext.x / cell)) + 1;
    ny_ = int(std::floor(ext.y / cell)) + 1;
    nz_ = int(std::floor(ext.z / cell)) + 1;
    reach_ = std::max(1, int(std::ceil(cutoff / cell)));
    const std::size_t cells = std::size_t(nx_) * std::size_t(ny_) * std::size_t(nz_);
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const Vec3 p = points[i];
            const int ci = cellCoord(p.x, origin_.x, nx_), cj = cellCoord(p.y, origin_.y, ny_),
                      ck = cellCoord(p.z, origin_.z, nz_);
            cellOf_[i] = std::uint32_t((std::size_t(ck) * std::size_t(ny_) + std::size_t(cj)) * std::size_t(nx_) +
                                       std::size_t(ci));
        }
    });
    start_.assign(cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++start_[cellOf_[i] + 1];
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
      fill_.assign(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill_[cellOf_[i]]++] = std::uint32_t(i);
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
