// Poisson (vector potential) velocity solver, Gourlay parts 6 and 19.
//
//   lap(psi) = -omega  on a uniform grid spanning the vortons,   u = curl(psi).
// Vorticity is splatted to the grid points with the kernel's smoothing (a Gaussian of the same
// variance, normalised), the
// boundary values of psi come from the treecode (regularised vector-potential kernel
// psi = sum alpha g(rho) / (4 pi sigma)), the interior from multigrid, and u from central
// differences of psi (one-sided on the boundary). For points outside the grid, velocity is
// taken from the treecode directly.
#include <algorithm>
#include <cmath>

#include "pyrograph/core/errors.h"
#include "pyrograph/core/parallel.h"
#include "velocity/kernels.h"
#include "velocity/solvers.h"

namespace pyro::velocity_detail {
namespace {

class PoissonSolver final : public VelocitySolver {
public:
    explicit PoissonSolver(const VelocitySettings& s) : settings_(s) {}

    void update(const VortonSource& vortons) override {
        tree_.build(vortons, settings_.kernel, settings_.theta);
        velocity_ = UniformGrid<Vec3>();
        report_ = MultigridReport{};
        if (tree_.empty()) return;
        const PackedVortons& v = tree_.vortons();

        // Grid: cubic cells, two cells of padding beyond the vortons on every side, cell
        // counts rounded up to multiples of 8 so that multigrid can coarsen three times.
        Box box = v.bounds();
        const float sigmaMax = v.maxSigma();
        Vec3 ext = box.extent();
        const float minExt = std::max(4.0f * sigmaMax, 1e-4f);
        const float longest = std::max({ext.x, ext.y, ext.z, minExt});
        const int cellsLongest = std::max(settings_.gridResolution - 1, 8);
        const float h = longest / float(std::max(cellsLongest - 4, 4));
        auto cells = [&](float e) {
            const int c = int(std::ceil(std::max(e, 0.0f) / h)) + 4;
            return std::max(16, (c + 7) / 8 * 8);
        };
        GridShape shape;
        shape.nx = cells(ext.x) + 1;
        shape.ny = cells(ext.y) + 1;
        shape.nz = cells(ext.z) + 1;
        shape.spacing = {h, h, h};
        const Vec3 c = box.center();
        shape.origin = {c.x - 0.5f * h * float(shape.nx - 1), c.y - 0.5f * h * float(shape.ny - 1),
                        c.z - 0.5f * h * float(shape.nz - 1)};

        UniformGrid<Vec3> omega(shape);
        splat(v, omega);

        // Boundary values of psi from the treecode's vector potential.
        UniformGrid<Vec3> psi(shape);
        forBoundary(shape, [&](int i, int j, int k) { psi.at(i, j, k) = tree_.potential(shape.position(i, j, k)); });
        report_ = solvePoissonMultigrid(psi, omega, 12, 1e-4);

        // u = curl psi: central differences inside, second-order one-sided differences
        // (-3 psi_0 + 4 psi_1 - psi_2) / 2h across the boundary.
        velocity_.reset(shape);
        const float inv2h = 0.5f / h;
        const int n[3] = {shape.nx, shape.ny, shape.nz};
        const std::size_t stride[3] = {1, std::size_t(shape.nx), std::size_t(shape.nx) * std::size_t(shape.ny)};
        parallelFor(std::size_t(shape.nz), [&](std::size_t b, std::size_t e) {
            const Vec3* p = psi.data();
            Vec3* u = velocity_.data();
            for (std::size_t kk = b; kk < e; ++kk) {
                const int k = int(kk);
                for (int j = 0; j < shape.ny; ++j)
                    for (int i = 0; i < shape.nx; ++i) {
                        const std::size_t q = shape.index(i, j, k);
                        const int c[3] = {i, j, k};
                        Vec3 d[3];
                        for (int a = 0; a < 3; ++a) {
                            const std::size_t st = stride[a];
                            if (c[a] == 0)
                                d[a] = (p[q + st] * 4.0f - p[q] * 3.0f - p[q + 2 * st]) * inv2h;
                            else if (c[a] == n[a] - 1)
                                d[a] = (p[q] * 3.0f - p[q - st] * 4.0f + p[q - 2 * st]) * inv2h;
                            else
                                d[a] = (p[q + st] - p[q - st]) * inv2h;
                        }
                        u[q] = {d[1].z - d[2].y, d[2].x - d[0].z, d[0].y - d[1].x};
                    }
            }
        }, 1);
    }

    void velocityAt(std::span<const Vec3> points, std::span<Vec3> out) const override {
        if (out.size() != points.size()) throw Error("velocityAt: output size differs from point count");
        if (velocity_.empty()) {
            std::fill(out.begin(), out.end(), Vec3{});
            return;
        }
        const Box b = velocity_.shape().bounds();
        parallelFor(points.size(), [&](std::size_t s, std::size_t e) {
            for (std::size_t i = s; i < e; ++i) {
                const Vec3 p = points[i];
                const bool inside = p.x >= b.min.x && p.x <= b.max.x && p.y >= b.min.y && p.y <= b.max.y &&
                                    p.z >= b.min.z && p.z <= b.max.z;
                out[i] = inside ? velocity_.sample(p) : tree_.velocity(p);
            }
        }, 256);
    }

    void fillGrid(const GridShape& shape, UniformGrid<Vec3>& out) const override {
        fillGridByPoints(*this, shape, out);
    }

    const char* name() const override { return "poisson"; }
    const MultigridReport& report() const { return report_; }

private:
    template <class F>
    static void forBoundary(const GridShape& s, F&& f) {
        // Every point with a coordinate on the first or last index, each visited once.
        parallelFor(std::size_t(s.nz), [&](std::size_t b, std::size_t e) {
            for (std::size_t kk = b; kk < e; ++kk) {
                const int k = int(kk);
                const bool kEdge = k == 0 || k == s.nz - 1;
                for (int j = 0; j < s.ny; ++j) {
                    const bool jEdge = kEdge || j == 0 || j == s.ny - 1;
                    if (jEdge) {
                        for (int i = 0; i < s.nx; ++i) f(i, j, k);
                    } else {
                        f(0, j, k);
                        f(s.nx - 1, j, k);
                    }
                }
            }
        }, 1);
    }

    // Per-axis variance of the kernel's smoothing function, in units of sigma^2: the splat
    // spreads each vorton with a Gaussian of this variance, so the grid vorticity is the
    // smoothed field the kernel stands for (exactly so for the Gaussian kernel).
    static float splatVariance(KernelKind k) {
        switch (k) {
            case KernelKind::WinckelmansLeonard: return 0.5f;  // int rho^2 zeta d^3rho / 3
            case KernelKind::TopHat: return 0.2f;              // uniform ball: 1/5
            case KernelKind::Gaussian:
            default: return 1.0f;
        }
    }

    // Splat of strengths into vorticity at grid points (1/s): each vorton is spread by a
    // separable Gaussian (standard deviation from its core, at least 0.6 h so that the grid
    // resolves it), truncated at 3 deviations and normalised per axis so the sum of weights
    // is exactly 1 and total vorticity is conserved. Vortons are binned by their nearest
    // z-plane; each plane gathers from the bins within reach, in vorton order, so the sums do
    // not depend on the thread count.
    void splat(const PackedVortons& v, UniformGrid<Vec3>& omega) const {
        const GridShape& s = omega.shape();
        const std::size_t n = v.size();
        const float h = s.spacing.x;
        const float var = splatVariance(settings_.kernel);
        std::vector<float> dev(n);
        std::vector<int> reach(n), kc(n);
        int reachMax = 0;
        for (std::size_t q = 0; q < n; ++q) {
            dev[q] = std::max(std::sqrt(var) * v.sigma[q], 0.6f * h);
            reach[q] = std::min(int(std::ceil(3.0f * dev[q] / h)), 64);
            reachMax = std::max(reachMax, reach[q]);
            kc[q] = std::clamp(int(std::lround((v.pz[q] - s.origin.z) / h)), 0, s.nz - 1);
        }
        std::vector<std::uint32_t> start(std::size_t(s.nz) + 1, 0), order(n);
        for (std::size_t q = 0; q < n; ++q) ++start[std::size_t(kc[q]) + 1];
        for (int k = 0; k < s.nz; ++k) start[std::size_t(k) + 1] += start[std::size_t(k)];
        {
            std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
            for (std::size_t q = 0; q < n; ++q) order[fill[std::size_t(kc[q])]++] = std::uint32_t(q);
        }
        const float invVol = 1.0f / s.cellVolume();
        // Normalised 1-D weights on axis points [c - r, c + r] clipped to [0, count).
        auto weights = [](float x, float origin, float h, int count, float dev, int r, int& first, float* w) {
            const int c = int(std::lround((x - origin) / h));
            first = std::max(c - r, 0);
            const int last = std::min(c + r, count - 1);
            float sum = 0.0f;
            const float inv = 1.0f / (2.0f * dev * dev);
            for (int i = first; i <= last; ++i) {
                const float d = origin + h * float(i) - x;
                w[i - first] = std::exp(-d * d * inv);
                sum += w[i - first];
            }
            const int m = last - first + 1;
            for (int i = 0; i < m; ++i) w[i] = sum > 0.0f ? w[i] / sum : 0.0f;
            return m;
        };
        parallelFor(std::size_t(s.nz), [&](std::size_t b, std::size_t e) {
            std::vector<float> wx(129), wy(129), wz(129);
            for (std::size_t kk = b; kk < e; ++kk) {
                const int k = int(kk);
                const int bin0 = std::max(k - reachMax, 0), bin1 = std::min(k + reachMax, s.nz - 1);
                for (std::uint32_t o = start[std::size_t(bin0)]; o < start[std::size_t(bin1) + 1]; ++o) {
                    const std::uint32_t q = order[o];
                    if (std::abs(kc[q] - k) > reach[q]) continue;
                    int fz, fx, fy;
                    const int mz = weights(v.pz[q], s.origin.z, h, s.nz, dev[q], reach[q], fz, wz.data());
                    if (k < fz || k >= fz + mz) continue;
                    const float w3 = wz[std::size_t(k - fz)] * invVol;
                    const int mx = weights(v.px[q], s.origin.x, h, s.nx, dev[q], reach[q], fx, wx.data());
                    const int my = weights(v.py[q], s.origin.y, h, s.ny, dev[q], reach[q], fy, wy.data());
                    const Vec3 a = Vec3{v.ax[q], v.ay[q], v.az[q]} * w3;
                    for (int jj = 0; jj < my; ++jj) {
                        const Vec3 ay = a * wy[std::size_t(jj)];
                        Vec3* row = &omega.at(fx, fy + jj, k);
                        for (int ii = 0; ii < mx; ++ii) row[ii] += ay * wx[std::size_t(ii)];
                    }
                }
            }
        }, 1);
    }

    VelocitySettings settings_;
    Treecode tree_;
    UniformGrid<Vec3> velocity_;
    MultigridReport report_;
};

}  // namespace

std::unique_ptr<VelocitySolver> makePoissonSolver(const VelocitySettings& s) {
    return std::make_unique<PoissonSolver>(s);
}

}  // namespace pyro::velocity_detail
