// Shared pieces of the velocity solvers: vorton packing, settings validation, grid filling,
// the factory and the velocity gradient.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "pyrograph/core/errors.h"
#include "pyrograph/core/parallel.h"
#include "velocity/kernels.h"
#include "velocity/solvers.h"

namespace pyro {
namespace velocity_detail {

void PackedVortons::clear() { resize(0); }

void PackedVortons::resize(std::size_t n) {
    for (auto* a : {&px, &py, &pz, &ax, &ay, &az, &invSigma2, &coef, &sigma}) a->resize(n);
}

std::vector<std::uint32_t> finiteVortons(const VortonSource& src) {
    const std::size_t n = src.position.size();
    if (src.vorticity.size() != n || src.radius.size() != n || src.volume.size() != n)
        throw Error("VortonSource: position, vorticity, radius and volume must have equal lengths (got " +
                    std::to_string(n) + ", " + std::to_string(src.vorticity.size()) + ", " +
                    std::to_string(src.radius.size()) + ", " + std::to_string(src.volume.size()) + ")");
    auto finite = [&](std::size_t i) {
        return isFinite(src.position[i]) && isFinite(src.vorticity[i]) && std::isfinite(src.radius[i]) &&
               std::isfinite(src.volume[i]);
    };
    // Usually every vorton is finite: they are counted first, and then the indices are 0 .. n-1,
    // with no push per vorton.
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n; ++i) bad += !finite(i);
    std::vector<std::uint32_t> idx(n - bad);
    if (bad == 0) {
        std::iota(idx.begin(), idx.end(), std::uint32_t{0});
        return idx;
    }
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (finite(i)) idx[k++] = std::uint32_t(i);
    return idx;
}

void PackedVortons::assign(const VortonSource& src, std::span<const std::uint32_t> order) {
    std::vector<std::uint32_t> own;
    if (order.empty()) {
        own = finiteVortons(src);
        order = own;
    }
    resize(order.size());
    parallelFor(order.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const std::size_t s = order[i];
            const Vec3 p = src.position[s];
            const Vec3 a = src.vorticity[s] * src.volume[s];
            const float sg = std::max(src.radius[s], kMinSigma);
            px[i] = p.x; py[i] = p.y; pz[i] = p.z;
            ax[i] = a.x; ay[i] = a.y; az[i] = a.z;
            sigma[i] = sg;
            invSigma2[i] = 1.0f / (sg * sg);
            coef[i] = kInv4Pi / (sg * sg * sg);
        }
    }, 512);
}

Box PackedVortons::bounds() const {
    Box b;
    for (std::size_t i = 0; i < size(); ++i) b.include(Vec3{px[i], py[i], pz[i]});
    return b;
}

float PackedVortons::maxSigma() const {
    float m = 0.0f;
    for (float s : sigma) m = std::max(m, s);
    return m;
}

void validate(const VelocitySettings& s) {
    if (!std::isfinite(s.theta) || s.theta < 0.0f || s.theta > 2.0f)
        throw InvalidDescriptionError("velocity.theta", "opening angle must be finite and in [0, 2]");
    if (s.gridResolution < 4 || s.gridResolution > 1025)
        throw InvalidDescriptionError("velocity.gridResolution", "must be in [4, 1025] points per axis");
    switch (s.kernel) {
        case KernelKind::Gaussian:
        case KernelKind::WinckelmansLeonard:
        case KernelKind::TopHat: break;
        default: throw InvalidDescriptionError("velocity.kernel", "unknown kernel");
    }
}

void fillGridByPoints(const VelocitySolver& solver, const GridShape& shape, UniformGrid<Vec3>& out) {
    out.reset(shape);
    const std::size_t n = shape.pointCount();
    if (n == 0) return;
    std::vector<Vec3> pts(n);
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t idx = b; idx < e; ++idx) {
            const std::size_t i = idx % std::size_t(shape.nx);
            const std::size_t jk = idx / std::size_t(shape.nx);
            const std::size_t j = jk % std::size_t(shape.ny);
            const std::size_t k = jk / std::size_t(shape.ny);
            pts[idx] = shape.position(int(i), int(j), int(k));
        }
    });
    solver.velocityAt(pts, std::span<Vec3>(out.values()));
}

void checkGridPoints(const GridShape& shape, std::span<const std::uint8_t> wanted, const UniformGrid<Vec3>& out) {
    const GridShape& o = out.shape();
    if (o.nx != shape.nx || o.ny != shape.ny || o.nz != shape.nz || out.values().size() != shape.pointCount())
        throw Error("fillGridPoints: the output grid does not have the given shape");
    if (wanted.size() != shape.pointCount()) throw Error("fillGridPoints: one wanted flag per grid point is needed");
}

}  // namespace velocity_detail

void VelocitySolver::fillGridPoints(const GridShape& shape, std::span<const std::uint8_t> wanted,
                                    UniformGrid<Vec3>& out) const {
    velocity_detail::checkGridPoints(shape, wanted, out);
    std::vector<std::uint32_t> index;
    for (std::size_t i = 0; i < wanted.size(); ++i)
        if (wanted[i]) index.push_back(std::uint32_t(i));
    std::vector<Vec3> pts(index.size()), vel(index.size());
    const std::size_t nx = std::size_t(shape.nx), ny = std::size_t(shape.ny);
    parallelFor(index.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const std::size_t idx = index[p];
            pts[p] = shape.position(int(idx % nx), int(idx / nx % ny), int(idx / (nx * ny)));
        }
    });
    velocityAt(pts, vel);
    Vec3* d = out.data();
    for (std::size_t p = 0; p < index.size(); ++p) d[index[p]] = vel[p];
}

std::unique_ptr<VelocitySolver> makeVelocitySolver(const VelocitySettings& settings) {
    using namespace velocity_detail;
    validate(settings);
    switch (settings.method) {
        case VelocityMethod::Direct: return makeDirectSolver(settings);
        case VelocityMethod::Treecode: return makeTreecodeSolver(settings);
        case VelocityMethod::Poisson: return makePoissonSolver(settings);
    }
    throw InvalidDescriptionError("velocity.method", "unknown velocity method");
}

void velocityGradient(const UniformGrid<Vec3>& velocity, UniformGrid<Mat3>& gradient) {
    const GridShape& s = velocity.shape();
    gradient.reshape(s);  // the loop below writes every point
    if (velocity.empty()) return;
    const int n[3] = {s.nx, s.ny, s.nz};
    const float h[3] = {s.spacing.x, s.spacing.y, s.spacing.z};
    const std::size_t stride[3] = {1, std::size_t(s.nx), std::size_t(s.nx) * std::size_t(s.ny)};
    const Vec3* u = velocity.data();
    Mat3* g = gradient.data();
    // One task per (j, k) row of points.
    parallelFor(std::size_t(s.ny) * std::size_t(s.nz), [&](std::size_t b, std::size_t e) {
        for (std::size_t row = b; row < e; ++row) {
            const int j = int(row % std::size_t(s.ny));
            const int k = int(row / std::size_t(s.ny));
            for (int i = 0; i < s.nx; ++i) {
                const int c[3] = {i, j, k};
                const std::size_t idx = s.index(i, j, k);
                Mat3 m;
                for (int a = 0; a < 3; ++a) {
                    Vec3 d;
                    if (n[a] < 2) {
                        d = Vec3{};
                    } else if (c[a] == 0) {
                        d = (u[idx + stride[a]] - u[idx]) / h[a];
                    } else if (c[a] == n[a] - 1) {
                        d = (u[idx] - u[idx - stride[a]]) / h[a];
                    } else {
                        d = (u[idx + stride[a]] - u[idx - stride[a]]) / (2.0f * h[a]);
                    }
                    m.m[0][a] = d.x;
                    m.m[1][a] = d.y;
                    m.m[2][a] = d.z;
                }
                g[idx] = m;
            }
        }
    }, 16);
}

}  // namespace pyro
