// Geometric multigrid for  -lap(u) = f  on vertex grids with Dirichlet boundaries (Vec3 values:
// the three components of the vector potential are solved together).
#include <algorithm>
#include <cmath>
#include <vector>

#include "pyrograph/core/errors.h"
#include "pyrograph/core/parallel.h"
#include "pyrograph/core/velocity.h"

namespace pyro {
namespace {

struct Level {
    int nx = 0, ny = 0, nz = 0;
    float hx = 1, hy = 1, hz = 1;
    std::vector<Vec3> u, f, r;  // unknown, right-hand side, residual
    std::size_t idx(int i, int j, int k) const {
        return (std::size_t(k) * std::size_t(ny) + std::size_t(j)) * std::size_t(nx) + std::size_t(i);
    }
    std::size_t count() const { return std::size_t(nx) * std::size_t(ny) * std::size_t(nz); }
};

bool canCoarsen(const Level& l) {
    auto ok = [](int n) { return (n - 1) % 2 == 0 && (n - 1) >= 4; };
    return ok(l.nx) && ok(l.ny) && ok(l.nz);
}

// One red-black Gauss-Seidel sweep (both colours). Points of one colour only read points of
// the other, so each colour is updated in parallel over z-planes with a fixed result.
void smooth(Level& l) {
    const float cx = 1.0f / (l.hx * l.hx), cy = 1.0f / (l.hy * l.hy), cz = 1.0f / (l.hz * l.hz);
    const float diag = 1.0f / (2.0f * (cx + cy + cz));
    const std::size_t sx = 1, sy = std::size_t(l.nx), sz = std::size_t(l.nx) * std::size_t(l.ny);
    for (int colour = 0; colour < 2; ++colour) {
        parallelFor(std::size_t(std::max(l.nz - 2, 0)), [&](std::size_t b, std::size_t e) {
            Vec3* u = l.u.data();
            const Vec3* f = l.f.data();
            for (std::size_t kk = b; kk < e; ++kk) {
                const int k = int(kk) + 1;
                for (int j = 1; j < l.ny - 1; ++j) {
                    const int i0 = 1 + ((1 + j + k + colour) & 1);
                    for (int i = i0; i < l.nx - 1; i += 2) {
                        const std::size_t p = l.idx(i, j, k);
                        u[p] = ((u[p - sx] + u[p + sx]) * cx + (u[p - sy] + u[p + sy]) * cy +
                                (u[p - sz] + u[p + sz]) * cz + f[p]) * diag;
                    }
                }
            }
        }, 1);
    }
}

// r = f + lap(u) at interior points (0 on the boundary); returns the L2 norm over the interior.
double residual(Level& l) {
    const float cx = 1.0f / (l.hx * l.hx), cy = 1.0f / (l.hy * l.hy), cz = 1.0f / (l.hz * l.hz);
    const float c0 = 2.0f * (cx + cy + cz);
    const std::size_t sx = 1, sy = std::size_t(l.nx), sz = std::size_t(l.nx) * std::size_t(l.ny);
    std::fill(l.r.begin(), l.r.end(), Vec3{});
    const double sum = parallelReduce(
        std::size_t(std::max(l.nz - 2, 0)), 0.0,
        [&](std::size_t b, std::size_t e) {
            double s = 0.0;
            for (std::size_t kk = b; kk < e; ++kk) {
                const int k = int(kk) + 1;
                for (int j = 1; j < l.ny - 1; ++j)
                    for (int i = 1; i < l.nx - 1; ++i) {
                        const std::size_t p = l.idx(i, j, k);
                        const Vec3* u = l.u.data();
                        const Vec3 lap = (u[p - sx] + u[p + sx]) * cx + (u[p - sy] + u[p + sy]) * cy +
                                         (u[p - sz] + u[p + sz]) * cz - u[p] * c0;
                        const Vec3 r = l.f[p] + lap;
                        l.r[p] = r;
                        s += double(r.x) * r.x + double(r.y) * r.y + double(r.z) * r.z;
                    }
            }
            return s;
        },
        [](double a, double b) { return a + b; }, 1);
    return std::sqrt(sum);
}

// Full-weighting restriction of the fine residual into the coarse right-hand side.
void restrictResidual(const Level& fine, Level& coarse) {
    std::fill(coarse.f.begin(), coarse.f.end(), Vec3{});
    const float w1[3] = {0.25f, 0.5f, 0.25f};
    parallelFor(std::size_t(std::max(coarse.nz - 2, 0)), [&](std::size_t b, std::size_t e) {
        for (std::size_t kk = b; kk < e; ++kk) {
            const int K = int(kk) + 1;
            for (int J = 1; J < coarse.ny - 1; ++J)
                for (int I = 1; I < coarse.nx - 1; ++I) {
                    Vec3 s{};
                    for (int dk = -1; dk <= 1; ++dk)
                        for (int dj = -1; dj <= 1; ++dj)
                            for (int di = -1; di <= 1; ++di)
                                s += fine.r[fine.idx(2 * I + di, 2 * J + dj, 2 * K + dk)] *
                                     (w1[di + 1] * w1[dj + 1] * w1[dk + 1]);
                    coarse.f[coarse.idx(I, J, K)] = s;
                }
        }
    }, 1);
}

// Adds the trilinear interpolation of the coarse correction to the fine interior.
void prolongAdd(const Level& coarse, Level& fine) {
    parallelFor(std::size_t(std::max(fine.nz - 2, 0)), [&](std::size_t b, std::size_t e) {
        for (std::size_t kk = b; kk < e; ++kk) {
            const int k = int(kk) + 1;
            const int K0 = k / 2, K1 = (k + 1) / 2;
            for (int j = 1; j < fine.ny - 1; ++j) {
                const int J0 = j / 2, J1 = (j + 1) / 2;
                for (int i = 1; i < fine.nx - 1; ++i) {
                    const int I0 = i / 2, I1 = (i + 1) / 2;
                    const Vec3 c = (coarse.u[coarse.idx(I0, J0, K0)] + coarse.u[coarse.idx(I1, J0, K0)] +
                                    coarse.u[coarse.idx(I0, J1, K0)] + coarse.u[coarse.idx(I1, J1, K0)] +
                                    coarse.u[coarse.idx(I0, J0, K1)] + coarse.u[coarse.idx(I1, J0, K1)] +
                                    coarse.u[coarse.idx(I0, J1, K1)] + coarse.u[coarse.idx(I1, J1, K1)]) *
                                   0.125f;
                    fine.u[fine.idx(i, j, k)] += c;
                }
            }
        }
    }, 1);
}

void vcycle(std::vector<Level>& levels, std::size_t l) {
    Level& lv = levels[l];
    if (l + 1 == levels.size()) {
        // Coarsest grid: a few points per axis; relax to convergence.
        const int sweeps = 4 * std::max({lv.nx, lv.ny, lv.nz}) + 8;
        for (int s = 0; s < sweeps; ++s) smooth(lv);
        return;
    }
    smooth(lv);
    smooth(lv);
    residual(lv);
    Level& coarse = levels[l + 1];
    restrictResidual(lv, coarse);
    std::fill(coarse.u.begin(), coarse.u.end(), Vec3{});
    vcycle(levels, l + 1);
    prolongAdd(coarse, lv);
    smooth(lv);
    smooth(lv);
}

}  // namespace

MultigridReport solvePoissonMultigrid(UniformGrid<Vec3>& psi, const UniformGrid<Vec3>& omega, int maxCycles,
                                      double relTolerance) {
    const GridShape& s = psi.shape();
    const GridShape& so = omega.shape();
    if (s.nx != so.nx || s.ny != so.ny || s.nz != so.nz)
        throw Error("solvePoissonMultigrid: psi and omega grids differ in size");
    MultigridReport report;
    if (s.nx < 3 || s.ny < 3 || s.nz < 3) {
        report.levels = 1;
        return report;  // no interior points
    }
    if (!(s.spacing.x > 0 && s.spacing.y > 0 && s.spacing.z > 0))
        throw Error("solvePoissonMultigrid: grid spacing must be positive");

    std::vector<Level> levels(1);
    Level& top = levels[0];
    top.nx = s.nx; top.ny = s.ny; top.nz = s.nz;
    top.hx = s.spacing.x; top.hy = s.spacing.y; top.hz = s.spacing.z;
    top.u = psi.values();
    top.f = omega.values();
    top.r.assign(top.count(), Vec3{});
    while (canCoarsen(levels.back())) {
        const Level& f = levels.back();
        Level c;
        c.nx = (f.nx - 1) / 2 + 1; c.ny = (f.ny - 1) / 2 + 1; c.nz = (f.nz - 1) / 2 + 1;
        c.hx = 2 * f.hx; c.hy = 2 * f.hy; c.hz = 2 * f.hz;
        c.u.assign(c.count(), Vec3{});
        c.f.assign(c.count(), Vec3{});
        c.r.assign(c.count(), Vec3{});
        levels.push_back(std::move(c));
    }
    report.levels = int(levels.size());

    const double r0 = residual(levels[0]);
    report.residualNorm.push_back(r0);
    if (std::isfinite(r0) && r0 > 0.0) {
        for (int c = 0; c < maxCycles; ++c) {
            vcycle(levels, 0);
            const double r = residual(levels[0]);
            report.residualNorm.push_back(r);
            if (!std::isfinite(r) || r <= relTolerance * r0) break;
        }
    }
    psi.values() = std::move(levels[0].u);
    return report;
}

}  // namespace pyro
