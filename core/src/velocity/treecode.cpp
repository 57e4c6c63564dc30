// Barnes-Hut treecode: octree over Morton-sorted vortons, far field by monopole + dipole.
//
// Far from a cluster of vortons with strengths alpha_i at x_i, expand the Biot-Savart law
// u(x) = sum_i grad G(x - x_i) x alpha_i  (G = 1/(4 pi r)) about the cluster centre c,
// with R = x - c and d_i = x_i - c:
//     u ~= grad G(R) x A  -  eps_mnk (d_n d_j G)(R) M_jk,   A = sum alpha_i,  M_jk = sum d_ij alpha_ik.
// With signed vector strengths the first moment M does not vanish about any centre, so the
// dipole term is kept: the error then falls as (size/distance)^2. The monopole uses the
// regularised kernel with the cluster's strength-weighted core radius.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <tbb/parallel_sort.h>

#include "pyrograph/core/errors.h"
#include "pyrograph/core/parallel.h"
#include "velocity/kernels.h"
#include "velocity/solvers.h"

namespace pyro::velocity_detail {
namespace {

// Spreads the low 21 bits of v so that there are two zero bits between each.
std::uint64_t spreadBits(std::uint64_t v) {
    v &= 0x1fffffULL;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

// How far (in core radii) a target must be from a cluster's vortons before their kernels
// are replaced by the singular law: beyond it the smoothing changes velocity by < ~1e-5
// (Gaussian) or is exactly singular (top-hat). The WL kernel's algebraic tail (1 - K ~
// 15/(8 rho^4)) is covered by the regularised monopole.
float coreClearance(KernelKind k) {
    switch (k) {
        case KernelKind::TopHat: return 1.0f;
        case KernelKind::WinckelmansLeonard: return 5.0f;
        case KernelKind::Gaussian:
        default: return 5.0f;
    }
}

}  // namespace

void Treecode::build(const VortonSource& src, KernelKind kernel, float theta, int leafSize) {
    kernel_ = kernel;
    nodes_.clear();
    leafSize = std::max(leafSize, 1);
    const std::vector<std::uint32_t> valid = finiteVortons(src);
    const std::size_t n = valid.size();
    if (n == 0) {
        sorted_.clear();
        return;
    }
    if (n >= std::numeric_limits<std::uint32_t>::max() / 2) throw Error("Treecode: too many vortons");

    // 1. Morton codes in the bounding box (21 bits per axis), sorted with the index as a
    //    tie-break so the order is unique and independent of the thread count.
    Box box;
    for (std::uint32_t i : valid) box.include(src.position[i]);
    const Vec3 ext = box.extent();
    const float longest = std::max({ext.x, ext.y, ext.z, 1e-30f});
    const double scale = double((1u << 21) - 1) / double(longest);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(n);
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const Vec3 p = src.position[valid[i]];
            auto q = [&](float v, float lo) {
                const double t = std::clamp(double(v - lo) * scale, 0.0, double((1u << 21) - 1));
                return std::uint64_t(t);
            };
            const std::uint64_t code =
                spreadBits(q(p.x, box.min.x)) | spreadBits(q(p.y, box.min.y)) << 1 | spreadBits(q(p.z, box.min.z)) << 2;
            keys[i] = {code, valid[i]};
        }
    });
    tbb::parallel_sort(keys.begin(), keys.end());
    std::vector<std::uint32_t> order(n);
    std::vector<std::uint64_t> codes(n);
    for (std::size_t i = 0; i < n; ++i) {
        codes[i] = keys[i].first;
        order[i] = keys[i].second;
    }
    sorted_.assign(src, order);

    // 2. Topology in depth-first pre-order: split a range at the highest Morton digit where
    //    its first and last codes differ, so single-child chains never appear.
    nodes_.reserve(2 * n / std::size_t(leafSize) + 16);
    auto makeNode = [&](auto&& self, std::uint32_t b, std::uint32_t e) -> void {
        const std::uint32_t id = std::uint32_t(nodes_.size());
        nodes_.push_back(Node{});
        nodes_[id].begin = b;
        nodes_[id].end = e;
        const std::uint64_t diff = codes[b] ^ codes[e - 1];
        if (e - b <= std::uint32_t(leafSize) || diff == 0) {
            nodes_[id].leaf = 1;
        } else {
            const int highBit = 63 - std::countl_zero(diff);
            const int shift = (highBit / 3) * 3;
            std::uint32_t start = b;
            while (start < e) {
                const std::uint64_t digit = (codes[start] >> shift) & 7u;
                const std::uint64_t prefix = codes[start] >> shift;
                const auto it = std::upper_bound(codes.begin() + start, codes.begin() + e, prefix,
                                                 [shift](std::uint64_t p, std::uint64_t c) { return p < (c >> shift); });
                (void)digit;
                const std::uint32_t stop = std::uint32_t(it - codes.begin());
                self(self, start, stop);
                start = stop;
            }
        }
        nodes_[id].next = std::uint32_t(nodes_.size());
    };
    makeNode(makeNode, 0, std::uint32_t(n));

    // 3. Node data from each node's vorton range, all nodes in parallel (double sums).
    const float clearance = coreClearance(kernel);
    const PackedVortons& v = sorted_;
    parallelFor(nodes_.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t id = b; id < e; ++id) {
            Node& nd = nodes_[id];
            double w = 0, wx = 0, wy = 0, wz = 0, gx = 0, gy = 0, gz = 0, ws = 0;
            double sx = 0, sy = 0, sz = 0;
            float sigmaMax = 0.0f;
            for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
                const double a = std::sqrt(double(v.ax[i]) * v.ax[i] + double(v.ay[i]) * v.ay[i] + double(v.az[i]) * v.az[i]);
                w += a;
                wx += a * v.px[i];
                wy += a * v.py[i];
                wz += a * v.pz[i];
                ws += a * v.sigma[i];
                gx += v.px[i];
                gy += v.py[i];
                gz += v.pz[i];
                sx += v.ax[i];
                sy += v.ay[i];
                sz += v.az[i];
                sigmaMax = std::max(sigmaMax, v.sigma[i]);
            }
            const double count = double(nd.end - nd.begin);
            double cx, cy, cz, sigmaEff;
            if (w > 0) {
                cx = wx / w; cy = wy / w; cz = wz / w;
                sigmaEff = ws / w;
            } else {
                cx = gx / count; cy = gy / count; cz = gz / count;
                sigmaEff = sigmaMax;
            }
            double m[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
            double r2max = 0;
            for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
                const double d[3] = {v.px[i] - cx, v.py[i] - cy, v.pz[i] - cz};
                const double a[3] = {v.ax[i], v.ay[i], v.az[i]};
                for (int j = 0; j < 3; ++j)
                    for (int k = 0; k < 3; ++k) m[3 * j + k] += d[j] * a[k];
                r2max = std::max(r2max, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            }
            const float radius = float(std::sqrt(r2max));
            nd.cx = float(cx); nd.cy = float(cy); nd.cz = float(cz);
            nd.ax = float(sx); nd.ay = float(sy); nd.az = float(sz);
            const float se = std::max(float(sigmaEff), kMinSigma);
            nd.invSigma2 = 1.0f / (se * se);
            nd.coef = kInv4Pi / (se * se * se);
            nd.invSigma = 1.0f / se;
            for (int j = 0; j < 9; ++j) nd.m[j] = float(m[j]);
            nd.vx = float(m[5] - m[7]);  // M_yz - M_zy
            nd.vy = float(m[6] - m[2]);  // M_zx - M_xz
            nd.vz = float(m[1] - m[3]);  // M_xy - M_yx
            if (theta <= 0.0f) {
                nd.accept2 = std::numeric_limits<float>::infinity();
            } else {
                const float dist = std::max(radius / theta, radius + clearance * sigmaMax);
                nd.accept2 = dist * dist;
            }
        }
    }, 64);
}

template <class Kern>
Vec3 Treecode::velocityT(Vec3 x) const {
    float ux = 0.0f, uy = 0.0f, uz = 0.0f;
    const Node* nodes = nodes_.data();
    const std::uint32_t count = std::uint32_t(nodes_.size());
    std::uint32_t i = 0;
    while (i < count) {
        const Node& nd = nodes[i];
        const float rx = x.x - nd.cx, ry = x.y - nd.cy, rz = x.z - nd.cz;
        const float r2 = rx * rx + ry * ry + rz * rz;
        if (r2 > nd.accept2) {
            // Monopole, regularised with the cluster core.
            const float s = Kern::q(r2 * nd.invSigma2) * nd.coef;
            ux += s * (nd.ay * rz - nd.az * ry);
            uy += s * (nd.az * rx - nd.ax * rz);
            uz += s * (nd.ax * ry - nd.ay * rx);
            // Dipole: -(3 R x w - r^2 v) / (4 pi r^5), w = M^T R.
            const float invR2 = 1.0f / r2;
            const float invR5 = invR2 * invR2 * std::sqrt(invR2) * kInv4Pi;
            const float wx = nd.m[0] * rx + nd.m[3] * ry + nd.m[6] * rz;
            const float wy = nd.m[1] * rx + nd.m[4] * ry + nd.m[7] * rz;
            const float wz = nd.m[2] * rx + nd.m[5] * ry + nd.m[8] * rz;
            ux -= invR5 * (3.0f * (ry * wz - rz * wy) - r2 * nd.vx);
            uy -= invR5 * (3.0f * (rz * wx - rx * wz) - r2 * nd.vy);
            uz -= invR5 * (3.0f * (rx * wy - ry * wx) - r2 * nd.vz);
            i = nd.next;
        } else if (nd.leaf) {
            const Vec3 u = directVelocity<Kern>(sorted_, nd.begin, nd.end, x);
            ux += u.x;
            uy += u.y;
            uz += u.z;
            i = nd.next;
        } else {
            ++i;
        }
    }
    return {ux, uy, uz};
}

template <class Kern>
Vec3 Treecode::potentialT(Vec3 x) const {
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;
    const std::uint32_t count = std::uint32_t(nodes_.size());
    std::uint32_t i = 0;
    while (i < count) {
        const Node& nd = nodes_[i];
        const float rx = x.x - nd.cx, ry = x.y - nd.cy, rz = x.z - nd.cz;
        const float r2 = rx * rx + ry * ry + rz * rz;
        if (r2 > nd.accept2) {
            // psi ~= A G(R) + M^T R / (4 pi r^3).
            const float g = Kern::g(r2 * nd.invSigma2) * nd.invSigma * kInv4Pi;
            const float invR2 = 1.0f / r2;
            const float invR3 = invR2 * std::sqrt(invR2) * kInv4Pi;
            const float wx = nd.m[0] * rx + nd.m[3] * ry + nd.m[6] * rz;
            const float wy = nd.m[1] * rx + nd.m[4] * ry + nd.m[7] * rz;
            const float wz = nd.m[2] * rx + nd.m[5] * ry + nd.m[8] * rz;
            sx += g * nd.ax + invR3 * wx;
            sy += g * nd.ay + invR3 * wy;
            sz += g * nd.az + invR3 * wz;
            i = nd.next;
        } else if (nd.leaf) {
            const Vec3 p = directPotential<Kern>(sorted_, nd.begin, nd.end, x);
            sx += p.x;
            sy += p.y;
            sz += p.z;
            i = nd.next;
        } else {
            ++i;
        }
    }
    return {sx, sy, sz};
}

Vec3 Treecode::velocity(Vec3 x) const {
    return dispatchKernel(kernel_, [&](auto k) { return velocityT<decltype(k)>(x); });
}

Vec3 Treecode::potential(Vec3 x) const {
    return dispatchKernel(kernel_, [&](auto k) { return potentialT<decltype(k)>(x); });
}

void Treecode::velocities(std::span<const Vec3> points, std::span<Vec3> out) const {
    if (out.size() != points.size()) throw Error("velocityAt: output size differs from point count");
    dispatchKernel(kernel_, [&](auto k) {
        using Kern = decltype(k);
        parallelFor(points.size(), [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) out[i] = velocityT<Kern>(points[i]);
        }, 64);
    });
}

namespace {

class TreecodeSolver final : public VelocitySolver {
public:
    explicit TreecodeSolver(const VelocitySettings& s) : settings_(s) {}
    void update(const VortonSource& vortons) override { tree_.build(vortons, settings_.kernel, settings_.theta); }
    void velocityAt(std::span<const Vec3> points, std::span<Vec3> out) const override {
        tree_.velocities(points, out);
    }
    void fillGrid(const GridShape& shape, UniformGrid<Vec3>& out) const override {
        fillGridByPoints(*this, shape, out);
    }
    const char* name() const override { return "treecode"; }

private:
    VelocitySettings settings_;
    Treecode tree_;
};

}  // namespace

std::unique_ptr<VelocitySolver> makeTreecodeSolver(const VelocitySettings& s) {
    return std::make_unique<TreecodeSolver>(s);
}

}  // namespace pyro::velocity_detail
