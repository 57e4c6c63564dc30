// Barnes-Hut treecode: octree over Morton-sorted vortons, far field by monopole + dipole.
//
// Far from a cluster of vortons with strengths alpha_i at x_i, expand the Biot-Savart law
// u(x) = sum_i grad G(x - x_i) x alpha_i  (G = 1/(4 pi r)) about the cluster centre c,
// with R = x - c and d_i = x_i - c:
//     u ~= grad G(R) x A  -  eps_mnk (d_n d_j G)(R) M_jk,   A = sum alpha_i,  M_jk = sum d_ij alpha_ik.
// With signed vector strengths the first moment M does not vanish about any centre, so the
// dipole term is kept: the error then falls as (size/distance)^2. Both terms use the
// regularised kernel G_sigma with the cluster's strength-weighted core radius, whose Taylor
// series converges for |d_i| < |R| like the singular one's, so a cluster may be used near
// (even around) a target as long as the opening-angle test passes. Where core radii in a
// cluster differ, or the kernel has a kink (top-hat), the cluster is only used once the
// target is clear of every core, where all kernels agree with the singular law.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <tbb/enumerable_thread_specific.h>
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

// Morton code of p in a box with corner lo, `scale` cells per metre along every axis (21 bits).
std::uint64_t mortonCode(Vec3 p, Vec3 lo, double scale) {
    auto q = [&](float v, float l) {
        const double t = std::clamp(double(v - l) * scale, 0.0, double((1u << 21) - 1));
        return std::uint64_t(t);
    };
    return spreadBits(q(p.x, lo.x)) | spreadBits(q(p.y, lo.y)) << 1 | spreadBits(q(p.z, lo.z)) << 2;
}

// (Morton code, index) of the points position[i], i in `indices` (finite points), in their
// bounding box at 21 bits per axis, sorted: the index breaks ties, so the order is unique and
// independent of the thread count.
std::vector<std::pair<std::uint64_t, std::uint32_t>> sortedMortonKeys(std::span<const Vec3> position,
                                                                       std::span<const std::uint32_t> indices) {
    const Box box = parallelReduce(indices.size(), Box{}, [&](std::size_t b, std::size_t e) {
        Box part;
        for (std::size_t k = b; k < e; ++k) part.include(position[indices[k]]);
        return part;
    }, [](Box a, const Box& b) { a.include(b); return a; });
    const Vec3 ext = box.extent();
    const double scale = double((1u << 21) - 1) / double(std::max({ext.x, ext.y, ext.z, 1e-30f}));
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(indices.size());
    parallelFor(indices.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) keys[k] = {mortonCode(position[indices[k]], box.min, scale), indices[k]};
    });
    tbb::parallel_sort(keys.begin(), keys.end());
    return keys;
}

// Distance (in core radii) a target must keep from a cluster's vortons before the cluster's
// expansion may replace them, when one core radius cannot stand for all: beyond 5 sigma the
// Gaussian kernel is the singular law to 1e-5 and WL to 3e-3 (covered by the regularised
// monopole); the top-hat is exactly singular outside one radius.
float coreClearance(KernelKind k, float sigmaMin, float sigmaMax) {
    if (k == KernelKind::TopHat) return 1.0f;
    return sigmaMax - sigmaMin > 0.02f * sigmaMin ? 4.0f : 0.0f;
}

}  // namespace

void Treecode::build(const VortonSource& src, KernelKind kernel, float theta, int leafSize) {
    kernel_ = kernel;
    theta_ = theta;
    nodes_.clear();
    leafSize = std::max(leafSize, 1);
    const std::vector<std::uint32_t> valid = finiteVortons(src);
    const std::size_t n = valid.size();
    if (n == 0) {
        sorted_.clear();
        return;
    }
    if (n >= std::numeric_limits<std::uint32_t>::max() / 2) throw Error("Treecode: too many vortons");

    // 1. The vortons in Morton order.
    const std::vector<std::pair<std::uint64_t, std::uint32_t>> keys = sortedMortonKeys(src.position, valid);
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

    // 3. Node data, bottom-up: a leaf's sums and moments come from its vortons, an internal
    //    node's from its children's, moved to its own centre (each vorton is read once, not once
    //    per level: 1.5x faster on one thread at 4,096 vortons); then every node's float data,
    //    all nodes in parallel. Sums in double; the results are the per-node sums' to rounding
    //    (200-frame campfire dumps are byte-identical).
    //    Pre-order: a node's children follow it, so a reverse scan of a subtree's ids meets
    //    every child before its parent. The tree is cut into subtrees (the largest node is split
    //    into its children until there are kSubtrees), each summed by one task; the nodes above
    //    them follow, serially.
    const PackedVortons& v = sorted_;
    std::vector<NodeSums>& sums = sums_;
    sums.resize(nodes_.size());
    auto sumNode = [&](std::size_t id) {
        if (nodes_[id].leaf) sumLeaf(v, nodes_[id].begin, nodes_[id].end, sums[id]);
        else sumChildren(nodes_, id, sums);
    };
    constexpr std::size_t kSubtrees = 32;
    std::vector<std::uint32_t>& cut = subtrees_;
    std::vector<std::uint32_t>& above = aboveSubtrees_;
    cut.assign(1, 0);
    above.clear();
    while (cut.size() < kSubtrees) {
        std::size_t largest = cut.size();
        for (std::size_t t = 0; t < cut.size(); ++t)
            if (!nodes_[cut[t]].leaf && (largest == cut.size() || nodes_[cut[t]].end - nodes_[cut[t]].begin >
                                                                      nodes_[cut[largest]].end - nodes_[cut[largest]].begin))
                largest = t;
        if (largest == cut.size()) break;  // only leaves left
        const std::uint32_t id = cut[largest];
        above.push_back(id);
        cut.erase(cut.begin() + std::ptrdiff_t(largest));
        for (std::uint32_t ch = id + 1; ch < nodes_[id].next; ch = nodes_[ch].next) cut.push_back(ch);
    }
    parallelFor(cut.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t t = b; t < e; ++t)
            for (std::size_t id = nodes_[cut[t]].next; id-- > cut[t];) sumNode(id);
    }, 1);
    std::sort(above.begin(), above.end());
    for (std::size_t t = above.size(); t-- > 0;) sumNode(above[t]);
    parallelFor(nodes_.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t id = b; id < e; ++id) {
            Node& nd = nodes_[id];
            const NodeSums& ns = sums[id];
            // The radius of the sphere around the centre that holds the node's vortons (exact,
            // so the opening test is the per-vorton one).
            double r2max = 0;
            for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
                const double dx = v.px[i] - ns.c[0], dy = v.py[i] - ns.c[1], dz = v.pz[i] - ns.c[2];
                r2max = std::max(r2max, dx * dx + dy * dy + dz * dz);
            }
            finishNode(ns, r2max, kernel, theta, nd);
        }
    }, 16);
}

// Sums of leaf vortons [b, e): strength weights, centre (|alpha|-weighted, or the centroid when
// every strength is zero), and the moments about that centre.
void Treecode::sumLeaf(const PackedVortons& v, std::uint32_t b, std::uint32_t e, NodeSums& ns) {
    ns = NodeSums{};
    for (std::uint32_t i = b; i < e; ++i) {
        const double a = std::sqrt(double(v.ax[i]) * v.ax[i] + double(v.ay[i]) * v.ay[i] + double(v.az[i]) * v.az[i]);
        ns.w += a;
        ns.wp[0] += a * v.px[i];
        ns.wp[1] += a * v.py[i];
        ns.wp[2] += a * v.pz[i];
        ns.ws += a * v.sigma[i];
        ns.g[0] += v.px[i];
        ns.g[1] += v.py[i];
        ns.g[2] += v.pz[i];
        ns.A[0] += v.ax[i];
        ns.A[1] += v.ay[i];
        ns.A[2] += v.az[i];
        ns.sigmaMax = std::max(ns.sigmaMax, v.sigma[i]);
        ns.sigmaMin = std::min(ns.sigmaMin, v.sigma[i]);
        ns.tight.include(Vec3{v.px[i], v.py[i], v.pz[i]});
    }
    ns.count = e - b;
    ns.setCentre();
    for (std::uint32_t i = b; i < e; ++i) {
        const double d[3] = {v.px[i] - ns.c[0], v.py[i] - ns.c[1], v.pz[i] - ns.c[2]};
        const double a[3] = {v.ax[i], v.ay[i], v.az[i]};
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) ns.m[3 * j + k] += d[j] * a[k];
        const double dd[6] = {d[0] * d[0], d[0] * d[1], d[0] * d[2], d[1] * d[1], d[1] * d[2], d[2] * d[2]};
        for (int p = 0; p < 6; ++p)
            for (int k = 0; k < 3; ++k) ns.q[3 * p + k] += dd[p] * a[k];
    }
}

// Sums of internal node `id` from its children's. Moments move to the new centre c exactly
// (in exact arithmetic): with s = c_child - c, d = d_child + s, so
//   M_jk = M'_jk + s_j A_k,   Q_jlk = Q'_jlk + s_j M'_lk + s_l M'_jk + s_j s_l A_k.
void Treecode::sumChildren(const std::vector<Node>& nodes, std::size_t id, std::vector<NodeSums>& sums) {
    NodeSums& ns = sums[id];
    ns = NodeSums{};
    const std::uint32_t end = nodes[id].next;
    for (std::uint32_t ch = std::uint32_t(id) + 1; ch < end; ch = nodes[ch].next) {
        const NodeSums& cs = sums[ch];
        ns.w += cs.w;
        ns.ws += cs.ws;
        for (int j = 0; j < 3; ++j) {
            ns.wp[j] += cs.wp[j];
            ns.g[j] += cs.g[j];
            ns.A[j] += cs.A[j];
        }
        ns.count += cs.count;
        ns.sigmaMax = std::max(ns.sigmaMax, cs.sigmaMax);
        ns.sigmaMin = std::min(ns.sigmaMin, cs.sigmaMin);
        ns.tight.include(cs.tight);
    }
    ns.setCentre();
    static constexpr int kPair[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    for (std::uint32_t ch = std::uint32_t(id) + 1; ch < end; ch = nodes[ch].next) {
        const NodeSums& cs = sums[ch];
        const double sh[3] = {cs.c[0] - ns.c[0], cs.c[1] - ns.c[1], cs.c[2] - ns.c[2]};
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) ns.m[3 * j + k] += cs.m[3 * j + k] + sh[j] * cs.A[k];
        for (int p = 0; p < 6; ++p) {
            const int j = kPair[p][0], l = kPair[p][1];
            for (int k = 0; k < 3; ++k)
                ns.q[3 * p + k] += cs.q[3 * p + k] + sh[j] * cs.m[3 * l + k] + sh[l] * cs.m[3 * j + k] + sh[j] * sh[l] * cs.A[k];
        }
    }
}

void Treecode::NodeSums::setCentre() {
    for (int j = 0; j < 3; ++j) c[j] = w > 0 ? wp[j] / w : g[j] / double(count);
}

// A node's float data from its sums and the radius of its vortons about the centre (m^2).
void Treecode::finishNode(const NodeSums& ns, double r2max, KernelKind kernel, float theta, Node& nd) {
    const double sigmaEff = ns.w > 0 ? ns.ws / ns.w : ns.sigmaMax;
    const float radius = float(std::sqrt(r2max));
    const double* m = ns.m;
    const double* q2 = ns.q;
    nd.cx = float(ns.c[0]); nd.cy = float(ns.c[1]); nd.cz = float(ns.c[2]);
    nd.ax = float(ns.A[0]); nd.ay = float(ns.A[1]); nd.az = float(ns.A[2]);
    const float se = std::max(float(sigmaEff), kMinSigma);
    nd.invSigma2 = 1.0f / (se * se);
    nd.coef = kInv4Pi / (se * se * se);
    nd.invSigma = 1.0f / se;
    nd.coef2 = nd.coef * nd.invSigma2;
    for (int j = 0; j < 9; ++j) nd.m[j] = float(m[j]);
    for (int j = 0; j < 18; ++j) nd.q[j] = float(q2[j]);
    nd.tx = float(q2[0] + q2[9] + q2[15]);
    nd.ty = float(q2[1] + q2[10] + q2[16]);
    nd.tz = float(q2[2] + q2[11] + q2[17]);
    nd.coef3 = nd.coef2 * nd.invSigma2;
    nd.vx = float(m[5] - m[7]);  // M_yz - M_zy
    nd.vy = float(m[6] - m[2]);  // M_zx - M_xz
    nd.vz = float(m[1] - m[3]);  // M_xy - M_yx
    if (theta <= 0.0f) {
        nd.accept2 = std::numeric_limits<float>::infinity();
    } else {
        const float clearance = coreClearance(kernel, ns.sigmaMin, ns.sigmaMax);
        // Barnes-Hut opening angle: cluster size / distance < theta, the size being the
        // longest side of the cluster's tight bounding box; never inside the sphere
        // around c that holds the cluster, where the expansion diverges.
        const Vec3 ext = ns.tight.extent();
        const float side = std::max({ext.x, ext.y, ext.z});
        const float dist = std::max({side / theta, 1.01f * radius, radius + clearance * ns.sigmaMax});
        nd.accept2 = dist * dist;
    }
}

// Far-field velocity of cluster nd at offset R = (rx, ry, rz) from its centre, added to u.
template <class Kern>
inline void addFarVelocity(const Kern& kern, const Treecode::Node& nd, float rx, float ry, float rz, float r2,
                           float& ux, float& uy, float& uz) {
    // u ~= F (A x R) + F v + 2 F' (R x w),  F = K/(4 pi r^3) of the cluster core,
    // F' = dF/d(r^2), w = M^T R, v the axial vector of M.
    const float y = r2 * nd.invSigma2;
    const float f = kern.q(y) * nd.coef;
    const float f2 = 2.0f * kern.dq(y) * nd.coef2;
    const float wx = nd.m[0] * rx + nd.m[3] * ry + nd.m[6] * rz;
    const float wy = nd.m[1] * rx + nd.m[4] * ry + nd.m[7] * rz;
    const float wz = nd.m[2] * rx + nd.m[5] * ry + nd.m[8] * rz;
    ux += f * (nd.ay * rz - nd.az * ry + nd.vx) + f2 * (ry * wz - rz * wy);
    uy += f * (nd.az * rx - nd.ax * rz + nd.vy) + f2 * (rz * wx - rx * wz);
    uz += f * (nd.ax * ry - nd.ay * rx + nd.vz) + f2 * (rx * wy - ry * wx);
    // Quadrupole: -2F' axial(P) - F' (R x tr) - 2F'' (R x S), P_nk = sum_l Q_nlk R_l,
    // S_k = sum_n R_n P_nk.
    const float* Q = nd.q;
    float P[9];
    for (int k = 0; k < 3; ++k) {
        P[0 + k] = Q[0 + k] * rx + Q[3 + k] * ry + Q[6 + k] * rz;    // n = x: Q_xx, Q_xy, Q_xz
        P[3 + k] = Q[3 + k] * rx + Q[9 + k] * ry + Q[12 + k] * rz;   // n = y: Q_yx, Q_yy, Q_yz
        P[6 + k] = Q[6 + k] * rx + Q[12 + k] * ry + Q[15 + k] * rz;  // n = z: Q_zx, Q_zy, Q_zz
    }
    const float Sx = rx * P[0] + ry * P[3] + rz * P[6];
    const float Sy = rx * P[1] + ry * P[4] + rz * P[7];
    const float Sz = rx * P[2] + ry * P[5] + rz * P[8];
    const float f1 = 0.5f * f2;  // F'
    const float f3 = 2.0f * kern.d2q(y) * nd.coef3;  // 2 F''
    const float ax = P[5] - P[7], ay = P[6] - P[2], az = P[1] - P[3];
    ux -= 2.0f * f1 * ax + f1 * (ry * nd.tz - rz * nd.ty) + f3 * (ry * Sz - rz * Sy);
    uy -= 2.0f * f1 * ay + f1 * (rz * nd.tx - rx * nd.tz) + f3 * (rz * Sx - rx * Sz);
    uz -= 2.0f * f1 * az + f1 * (rx * nd.ty - ry * nd.tx) + f3 * (rx * Sy - ry * Sx);
}

template <class Kern>
Vec3 Treecode::velocityT(const Kern& kern, Vec3 x) const {
    float ux = 0.0f, uy = 0.0f, uz = 0.0f;
    const Node* nodes = nodes_.data();
    const std::uint32_t count = std::uint32_t(nodes_.size());
    std::uint32_t i = 0;
    while (i < count) {
        const Node& nd = nodes[i];
        const float rx = x.x - nd.cx, ry = x.y - nd.cy, rz = x.z - nd.cz;
        const float r2 = rx * rx + ry * ry + rz * rz;
        if (r2 > nd.accept2) {
            addFarVelocity(kern, nd, rx, ry, rz, r2, ux, uy, uz);
            i = nd.next;
        } else if (nd.leaf) {
            const Vec3 u = directVelocity(kern, sorted_, nd.begin, nd.end, x);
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
Vec3 Treecode::potentialT(const Kern& kern, Vec3 x) const {
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;
    const std::uint32_t count = std::uint32_t(nodes_.size());
    std::uint32_t i = 0;
    while (i < count) {
        const Node& nd = nodes_[i];
        const float rx = x.x - nd.cx, ry = x.y - nd.cy, rz = x.z - nd.cz;
        const float r2 = rx * rx + ry * ry + rz * rz;
        if (r2 > nd.accept2) {
            // psi ~= A G_sigma(R) + F w,  w = M^T R.
            const float y = r2 * nd.invSigma2;
            const float g = kern.g(y) * nd.invSigma * kInv4Pi;
            const float f = kern.q(y) * nd.coef;
            const float wx = nd.m[0] * rx + nd.m[3] * ry + nd.m[6] * rz;
            const float wy = nd.m[1] * rx + nd.m[4] * ry + nd.m[7] * rz;
            const float wz = nd.m[2] * rx + nd.m[5] * ry + nd.m[8] * rz;
            // Quadrupole: -F tr/2 - F' S, S_k = sum_jl R_j R_l Q_jlk.
            const float* Q = nd.q;
            const float xx = rx * rx, xy = 2.0f * rx * ry, xz = 2.0f * rx * rz, yy = ry * ry, yz = 2.0f * ry * rz,
                        zz = rz * rz;
            const float Sx = xx * Q[0] + xy * Q[3] + xz * Q[6] + yy * Q[9] + yz * Q[12] + zz * Q[15];
            const float Sy = xx * Q[1] + xy * Q[4] + xz * Q[7] + yy * Q[10] + yz * Q[13] + zz * Q[16];
            const float Sz = xx * Q[2] + xy * Q[5] + xz * Q[8] + yy * Q[11] + yz * Q[14] + zz * Q[17];
            const float f1 = kern.dq(y) * nd.coef2;
            sx += g * nd.ax + f * (wx - 0.5f * nd.tx) - f1 * Sx;
            sy += g * nd.ay + f * (wy - 0.5f * nd.ty) - f1 * Sy;
            sz += g * nd.az + f * (wz - 0.5f * nd.tz) - f1 * Sz;
            i = nd.next;
        } else if (nd.leaf) {
            const Vec3 p = directPotential(kern, sorted_, nd.begin, nd.end, x);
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
    return dispatchKernel(kernel_, [&](auto k) { return velocityT(k, x); });
}

Vec3 Treecode::potential(Vec3 x) const {
    return dispatchKernel(kernel_, [&](auto k) { return potentialT(k, x); });
}


// ---------------------------------------------------------------------------------------
// Target-blocked evaluation. Nearby targets share most of their tree walk, so a block of
// targets (a few grid cells, or a run of Morton-ordered points) walks the tree once with a
// block-vs-node test: a node's expansion is used for the whole block when even the block
// point nearest to the node's centre passes the node's opening test, which implies the test
// for every point of the block (so the accuracy is at least that of the per-point walk).
// The walk yields an interaction list, far nodes and near vortons gathered into flat,
// zero-padded arrays, and every point of the block then sums the list with straight-line
// lane loops (kLanes independent partial sums, combined in a fixed order) that the compiler
// turns into SIMD code. The results depend only on the block, never on the thread count.
namespace {

constexpr std::size_t kLanes = 8;

// Far-field node data, one array per field (structure of arrays), padded to kLanes with
// all-zero entries (zero moments and coefficients contribute exactly zero).
enum FarField : int {
    fCx, fCy, fCz, fAx, fAy, fAz, fIs2, fCoef, fCoef2, fCoef3,
    fM0, fV0 = fM0 + 9, fQ0 = fV0 + 3, fT0 = fQ0 + 18, fFarCount = fT0 + 3
};
// Near-field vorton data, likewise padded with zero-strength vortons.
enum NearField : int { nPx, nPy, nPz, nAx, nAy, nAz, nIs2, nCoef, nNearCount };

// Storage for `Fields` fields of one kind of list entry, in blocks of kLanes entries: field f
// of entry j at data[(j / kLanes * Fields + f) * kLanes + j % kLanes]. A lane loop over one
// block then reads every field at a constant offset from one pointer. (With one array per
// field, the far-field loop needed a pointer per field, 43, and reloaded them from the stack
// on every pass.) Appending an entry is Fields plain stores into one block; padding fills the
// last block.
template <int Fields>
struct FieldArrays {
    std::vector<float> data;
    std::size_t size = 0, padded = 0;  // entries: stored, and after pad()

    void clear() { size = padded = 0; }
    std::size_t blocks() const { return padded / kLanes; }
    // Block b: field f of its lane l at block(b)[f * kLanes + l].
    const float* block(std::size_t b) const { return data.data() + b * (std::size_t{Fields} * kLanes); }
    void append(const float (&values)[Fields]) {
        const std::size_t b = size / kLanes, l = size % kLanes;
        if (l == 0 && data.size() < (b + 1) * std::size_t{Fields} * kLanes)
            data.resize(std::max<std::size_t>(2 * data.size(), (b + 1) * std::size_t{Fields} * kLanes));
        float* d = data.data() + b * (std::size_t{Fields} * kLanes) + l;
        for (int f = 0; f < Fields; ++f) d[std::size_t(f) * kLanes] = values[f];
        ++size;
    }
    // Pads to a multiple of kLanes with pad[f] in field f.
    void pad(const float (&padValues)[Fields]) {
        padded = (size + kLanes - 1) / kLanes * kLanes;
        for (std::size_t j = size; j < padded; ++j) {
            float* d = data.data() + j / kLanes * (std::size_t{Fields} * kLanes) + j % kLanes;
            for (int f = 0; f < Fields; ++f) d[std::size_t(f) * kLanes] = padValues[f];
        }
    }
};

// One list of interactions, evaluated with one form of the kernel.
struct ListPart {
    FieldArrays<fFarCount> far;
    FieldArrays<nNearCount> near;

    void clear() {
        far.clear();
        near.clear();
    }
    void addFar(const Treecode::Node& nd) {
        far.append({nd.cx, nd.cy, nd.cz, nd.ax, nd.ay, nd.az, nd.invSigma2, nd.coef, nd.coef2, nd.coef3,
                    nd.m[0], nd.m[1], nd.m[2], nd.m[3], nd.m[4], nd.m[5], nd.m[6], nd.m[7], nd.m[8],
                    nd.vx, nd.vy, nd.vz,
                    nd.q[0], nd.q[1], nd.q[2], nd.q[3], nd.q[4], nd.q[5], nd.q[6], nd.q[7], nd.q[8],
                    nd.q[9], nd.q[10], nd.q[11], nd.q[12], nd.q[13], nd.q[14], nd.q[15], nd.q[16], nd.q[17],
                    nd.tx, nd.ty, nd.tz});
    }
    void addNear(const PackedVortons& v, std::uint32_t i) {
        near.append({v.px[i], v.py[i], v.pz[i], v.ax[i], v.ay[i], v.az[i], v.invSigma2[i], v.coef[i]});
    }
    // Pads to a multiple of kLanes with entries that contribute exactly zero: zero strengths
    // and coefficients at a far-away point with unit 1/sigma^2, so every kernel value stays
    // finite (the singular law included).
    void pad() {
        constexpr float kFarAway = 1e18f;  // m
        float farPad[fFarCount] = {};
        farPad[fCx] = farPad[fCy] = farPad[fCz] = kFarAway;
        farPad[fIs2] = 1.0f;
        far.pad(farPad);
        float nearPad[nNearCount] = {};
        nearPad[nPx] = nearPad[nPy] = nearPad[nPz] = kFarAway;
        nearPad[nIs2] = 1.0f;
        near.pad(nearPad);
    }
};

// Interactions of a target block: `core` with the regularised kernel, `outside` with the
// singular law, for interactions that stay beyond the kernel's singular range from every
// point of the block (where the regularised kernel equals the singular law). `separated`
// (grid blocks only) holds far nodes that are well separated from the block's sample lattice:
// their summed field is sampled at the lattice and interpolated (see SampleLattice).
struct InteractionList {
    ListPart core, outside, separated;
};

// Squared distance from (x, y, z) to the nearest point of the box.
inline float distance2ToBox(const Box& b, float x, float y, float z) {
    const float dx = std::max({b.min.x - x, 0.0f, x - b.max.x});
    const float dy = std::max({b.min.y - y, 0.0f, y - b.max.y});
    const float dz = std::max({b.min.z - z, 0.0f, z - b.max.z});
    return dx * dx + dy * dy + dz * dz;
}

// When a far node's field is interpolated from the block's 3x3x3 sample lattice instead of
// being summed at every point: when the lattice, seen from the node's centre at distance d
// (to the lattice's nearest point), has half-width a <= kBlockAngle * theta * d, a symmetric
// opening-angle test (the node's own is size/d < theta).
//
// Error bound. Along one axis, the quadratic through the samples at t = -1, 0, 1 (t = local
// coordinate / a) misses f at the block's points t = +-1/3 by at most
//     |w(t)| a^3 max|f^(3)| / 3!,   w(t) = (t + 1) t (t - 1),  |w(+-1/3)| = 8/27,
// and is exact at t = +-1 (those points are samples). The tensor-product interpolant adds the
// three axes' errors, the later ones amplified by the Lebesgue sum at t = 1/3,
// 1/9 + 8/9 + 2/9 = 11/9, so |e| <= (4/81) a^3 (1 + 11/9 + 121/81) M = 0.184 a^3 M, with M
// the largest third axial derivative of the node's field over the lattice box. The far field
// of a node of total strength A at distance >= d is dominated by its monopole,
// u = grad(1/(4 pi r)) x A, whose third derivatives are fourth derivatives of 1/(4 pi r):
// along an axis d^n/dz^n (1/r) = (-1)^n n! P_n(cos) / r^(n+1), |P_n| <= 1, so
// M <= 4! |A| / (4 pi d^5) while the node's own velocity there is |A| / (4 pi d^2). Hence the
// interpolation error relative to the node's contribution is at most
//     eps <= 0.184 * 24 (a/d)^3 = 4.4 (a/d)^3 <= 4.4 kBlockAngle^3 theta^3 = 0.28 theta^3
// (the dipole and quadrupole terms, smaller by the node's rho/d < theta, obey the same law
// with larger constants). That is the law of the multipole truncation itself (theta^3), so
// the interpolation keeps pace with the treecode's accuracy at every theta; a fixed
// separation would not (at theta = 0.25 a fixed d >= 5a left the fill 2.5 times less
// accurate than the per-point sums).
// Measured on the campfire at 4096 vortons, theta 0.5 (blocks of 3 h, so d >= 7.5 h): the
// fill moves by 2.2e-4 (relative L2) from the per-point sums, against the treecode's own
// 2.0e-3 from direct summation, while about half of the far nodes are interpolated (each
// sampled at 27 points instead of summed at 64). A separation of 4a moves it by 4.6e-4 (the
// (a/d)^3 law: (5/4)^3 = 2), 6a by 1.2e-4 with a third fewer nodes interpolated.
constexpr float kBlockAngle = 0.4f;

// The block's sample lattice: the box of the 4x4x4 block's nominal points (grid points that
// lie past the grid's end included, so the lattice is the same for every block) and the
// squared distance beyond which a node is well separated from it (m^2).
struct SampleLattice {
    Box box;
    float separation2 = std::numeric_limits<float>::infinity();

    SampleLattice(const Box& b, float theta) : box(b) {
        const Vec3 ext = b.extent();
        const float halfWidth = 0.5f * std::max({ext.x, ext.y, ext.z});  // m
        if (theta > 0.0f) {
            const float d = halfWidth / (kBlockAngle * theta);
            separation2 = d * d;
        }
    }
};

// Whether far node nd may be interpolated from the lattice: it is well separated from every
// lattice point, and the lattice itself passes the node's opening test and lies beyond the
// kernel's singular range (so sampling it with the singular law is what the per-point sum
// would do).
template <class Kern>
bool wellSeparated(const SampleLattice& lattice, const Treecode::Node& nd) {
    const float d2 = distance2ToBox(lattice.box, nd.cx, nd.cy, nd.cz);
    return d2 >= lattice.separation2 && d2 > nd.accept2 && d2 * nd.invSigma2 >= Kern::singularBeyond;
}

// Walks the tree once for all targets inside the box. With a lattice (grid blocks), far nodes
// well separated from it go to list.separated.
template <class Kern>
void buildInteractionList(const Treecode& tree, const Box& targets, InteractionList& list,
                          const SampleLattice* lattice = nullptr) {
    list.core.clear();
    list.outside.clear();
    list.separated.clear();
    const auto& nodes = tree.nodes();
    const PackedVortons& v = tree.vortons();
    const std::uint32_t count = std::uint32_t(nodes.size());
    std::uint32_t i = 0;
    while (i < count) {
        const Treecode::Node& nd = nodes[i];
        const float d2 = distance2ToBox(targets, nd.cx, nd.cy, nd.cz);
        if (d2 > nd.accept2) {
            if (d2 * nd.invSigma2 < Kern::singularBeyond) list.core.addFar(nd);
            else if (lattice && wellSeparated<Kern>(*lattice, nd)) list.separated.addFar(nd);
            else list.outside.addFar(nd);
            i = nd.next;
        } else if (nd.leaf) {
            for (std::uint32_t j = nd.begin; j < nd.end; ++j) {
                const float dj = distance2ToBox(targets, v.px[j], v.py[j], v.pz[j]);
                (dj * v.invSigma2[j] >= Kern::singularBeyond ? list.outside : list.core).addNear(v, j);
            }
            i = nd.next;
        } else {
            ++i;
        }
    }
    list.core.pad();
    list.outside.pad();
    list.separated.pad();
}

// Adds the velocity at x from one list part, evaluated with kernel form Kern, to the lane sums.
template <class Kern>
void accumulatePart(const ListPart& list, Vec3 x, float* uxOut, float* uyOut, float* uzOut) {
    // Local lane sums (no aliasing with the list arrays), copied back at the end.
    float ux[kLanes], uy[kLanes], uz[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) {
        ux[l] = uxOut[l];
        uy[l] = uyOut[l];
        uz[l] = uzOut[l];
    }
    for (std::size_t b = 0; b < list.far.blocks(); ++b) {
        // Every field is read at a constant offset from the block's one pointer: with arrays
        // of per-field pointers (M[9], Q[18]) GCC built the pointers in vector registers and
        // extracted each one before its load, a fifth of the loop's instructions.
        const float* E = list.far.block(b);
        for (std::size_t l = 0; l < kLanes; ++l) {
            const auto F = [E, l](int field) { return E[std::size_t(field) * kLanes + l]; };
            const auto M = [&F](int j) { return F(fM0 + j); };
            const auto Q = [&F](int j) { return F(fQ0 + j); };
            const float rx = x.x - F(fCx), ry = x.y - F(fCy), rz = x.z - F(fCz);
            const float r2 = rx * rx + ry * ry + rz * rz;
            float q0, q1, q2;
            Kern::lanesQd(r2 * F(fIs2), q0, q1, q2);
            // Same expansion as addFarVelocity: F = K/(4 pi r^3), F' = dF/d(r^2).
            const float f = q0 * F(fCoef);
            const float f1 = q1 * F(fCoef2);
            const float f3 = 2.0f * q2 * F(fCoef3);
            const float wx = M(0) * rx + M(3) * ry + M(6) * rz;
            const float wy = M(1) * rx + M(4) * ry + M(7) * rz;
            const float wz = M(2) * rx + M(5) * ry + M(8) * rz;
            float P[9];
            for (int k = 0; k < 3; ++k) {
                P[0 + k] = Q(0 + k) * rx + Q(3 + k) * ry + Q(6 + k) * rz;
                P[3 + k] = Q(3 + k) * rx + Q(9 + k) * ry + Q(12 + k) * rz;
                P[6 + k] = Q(6 + k) * rx + Q(12 + k) * ry + Q(15 + k) * rz;
            }
            const float Sx = rx * P[0] + ry * P[3] + rz * P[6];
            const float Sy = rx * P[1] + ry * P[4] + rz * P[7];
            const float Sz = rx * P[2] + ry * P[5] + rz * P[8];
            const float px = P[5] - P[7], py = P[6] - P[2], pz = P[1] - P[3];
            const float g = 2.0f * f1;
            const float Ax = F(fAx), Ay = F(fAy), Az = F(fAz);
            const float Tx = F(fT0), Ty = F(fT0 + 1), Tz = F(fT0 + 2);
            ux[l] += f * (Ay * rz - Az * ry + F(fV0)) + g * (ry * wz - rz * wy) - g * px -
                     f1 * (ry * Tz - rz * Ty) - f3 * (ry * Sz - rz * Sy);
            uy[l] += f * (Az * rx - Ax * rz + F(fV0 + 1)) + g * (rz * wx - rx * wz) - g * py -
                     f1 * (rz * Tx - rx * Tz) - f3 * (rz * Sx - rx * Sz);
            uz[l] += f * (Ax * ry - Ay * rx + F(fV0 + 2)) + g * (rx * wy - ry * wx) - g * pz -
                     f1 * (rx * Ty - ry * Tx) - f3 * (rx * Sy - ry * Sx);
        }
    }
    for (std::size_t b = 0; b < list.near.blocks(); ++b) {
        const float* E = list.near.block(b);
        const float* px = E + nPx * kLanes;
        const float* py = E + nPy * kLanes;
        const float* pz = E + nPz * kLanes;
        const float* ax = E + nAx * kLanes;
        const float* ay = E + nAy * kLanes;
        const float* az = E + nAz * kLanes;
        const float* is2 = E + nIs2 * kLanes;
        const float* cf = E + nCoef * kLanes;
        for (std::size_t l = 0; l < kLanes; ++l) {
            const float rx = x.x - px[l], ry = x.y - py[l], rz = x.z - pz[l];
            const float r2 = rx * rx + ry * ry + rz * rz;
            const float s = Kern::lanesQ(r2 * is2[l]) * cf[l];
            ux[l] += s * (ay[l] * rz - az[l] * ry);
            uy[l] += s * (az[l] * rx - ax[l] * rz);
            uz[l] += s * (ax[l] * ry - ay[l] * rx);
        }
    }
    for (std::size_t l = 0; l < kLanes; ++l) {
        uxOut[l] = ux[l];
        uyOut[l] = uy[l];
        uzOut[l] = uz[l];
    }
}

// The lane sums' total, in a fixed pairwise order (the same in every caller, so results do
// not depend on which path summed them).
inline Vec3 laneTotal(const float* ux, const float* uy, const float* uz) {
    static_assert(kLanes == 8);
    auto total = [](const float* a) {
        return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
    };
    return {total(ux), total(uy), total(uz)};
}

// Velocity at x from an interaction list (m/s).
template <class Kern>
Vec3 evaluateList(const InteractionList& list, Vec3 x) {
    float ux[kLanes] = {}, uy[kLanes] = {}, uz[kLanes] = {};
    accumulatePart<Kern>(list.core, x, ux, uy, uz);
    accumulatePart<SingularLanes>(list.outside, x, ux, uy, uz);
    return laneTotal(ux, uy, uz);
}

// The sum of one list part at x, with the singular law (m/s).
Vec3 sumSingularPart(const ListPart& part, Vec3 x) {
    float ux[kLanes] = {}, uy[kLanes] = {}, uz[kLanes] = {};
    accumulatePart<SingularLanes>(part, x, ux, uy, uz);
    return laneTotal(ux, uy, uz);
}

// Lagrange weights of the lattice samples at t = -1, 0, 1 for the block's four points along
// an axis, at t = -1, -1/3, 1/3, 1: L_-1 = t (t - 1) / 2, L_0 = 1 - t^2, L_1 = t (t + 1) / 2.
constexpr float kLatticeWeight[4][3] = {
    {1.0f, 0.0f, 0.0f}, {2.0f / 9.0f, 8.0f / 9.0f, -1.0f / 9.0f}, {-1.0f / 9.0f, 8.0f / 9.0f, 2.0f / 9.0f}, {0.0f, 0.0f, 1.0f}};

// The separated nodes' velocity at the block's 4x4x4 nominal points (m/s): sampled at the
// 3x3x3 lattice, then interpolated with the tensor-product quadratic, one axis at a time.
// Depends only on the block (its list and lattice), never on which points are wanted.
struct SeparatedField {
    Vec3 u[4][4][4];  // [k][j][i], block-local point indices

    void compute(const ListPart& part, const SampleLattice& lattice) {
        const Box& b = lattice.box;
        const Vec3 c = b.center();
        const float xs[3] = {b.min.x, c.x, b.max.x}, ys[3] = {b.min.y, c.y, b.max.y}, zs[3] = {b.min.z, c.z, b.max.z};
        Vec3 s[3][3][3];  // [z][y][x] samples
        for (int z = 0; z < 3; ++z)
            for (int y = 0; y < 3; ++y)
                for (int x = 0; x < 3; ++x) s[z][y][x] = sumSingularPart(part, Vec3{xs[x], ys[y], zs[z]});
        Vec3 sx[3][3][4];  // interpolated along x
        for (int z = 0; z < 3; ++z)
            for (int y = 0; y < 3; ++y)
                for (int i = 0; i < 4; ++i) sx[z][y][i] = blend(kLatticeWeight[i], s[z][y][0], s[z][y][1], s[z][y][2]);
        Vec3 sy[3][4][4];  // then along y
        for (int z = 0; z < 3; ++z)
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) sy[z][j][i] = blend(kLatticeWeight[j], sx[z][0][i], sx[z][1][i], sx[z][2][i]);
        for (int k = 0; k < 4; ++k)  // then along z
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) u[k][j][i] = blend(kLatticeWeight[k], sy[0][j][i], sy[1][j][i], sy[2][j][i]);
    }

private:
    static Vec3 blend(const float* w, Vec3 a, Vec3 b, Vec3 c) { return a * w[0] + b * w[1] + c * w[2]; }
};

}  // namespace

// Blocks of B^3 grid points, each walking the tree once for its bounding box and then summing
// the interaction list at its points; with `wanted`, blocks without a wanted point are skipped
// and only wanted points are summed. Far nodes well separated from the block are sampled at
// the block's 3x3x3 lattice and interpolated (SeparatedField), whatever points are wanted. A
// block's list and samples depend only on the block, so every value is the same whichever
// points are asked for. One list per thread, reused (the lists grow to
// their largest size once, instead of being allocated for every task).
namespace {

template <class Kern>
void fillBlocks(const Treecode& tree, const GridShape& shape, const std::uint8_t* wanted, Vec3* values) {
    constexpr int B = 4;  // block edge, grid points
    const int bx = (shape.nx + B - 1) / B, by = (shape.ny + B - 1) / B, bz = (shape.nz + B - 1) / B;
    const std::size_t blocks = std::size_t(bx) * std::size_t(by) * std::size_t(bz);
    tbb::enumerable_thread_specific<InteractionList> lists;
    parallelFor(blocks, [&](std::size_t b, std::size_t e) {
        InteractionList& list = lists.local();
        SeparatedField separated;
        for (std::size_t blk = b; blk < e; ++blk) {
            const int i0 = int(blk % std::size_t(bx)) * B;
            const int j0 = int(blk / std::size_t(bx) % std::size_t(by)) * B;
            const int k0 = int(blk / (std::size_t(bx) * std::size_t(by))) * B;
            const int i1 = std::min(i0 + B, shape.nx), j1 = std::min(j0 + B, shape.ny), k1 = std::min(k0 + B, shape.nz);
            if (wanted) {
                bool any = false;
                for (int k = k0; k < k1 && !any; ++k)
                    for (int j = j0; j < j1 && !any; ++j)
                        for (int i = i0; i < i1 && !any; ++i) any = wanted[shape.index(i, j, k)] != 0;
                if (!any) continue;
            }
            Box box;
            box.include(shape.position(i0, j0, k0));
            box.include(shape.position(i1 - 1, j1 - 1, k1 - 1));
            Box nominal;
            nominal.include(shape.position(i0, j0, k0));
            nominal.include(shape.position(i0 + B - 1, j0 + B - 1, k0 + B - 1));
            const SampleLattice lattice(nominal, tree.theta());
            buildInteractionList<Kern>(tree, box, list, &lattice);
            const bool interpolate = list.separated.far.padded > 0;
            if (interpolate) separated.compute(list.separated, lattice);
            for (int k = k0; k < k1; ++k)
                for (int j = j0; j < j1; ++j)
                    for (int i = i0; i < i1; ++i) {
                        const std::size_t idx = shape.index(i, j, k);
                        if (wanted && !wanted[idx]) continue;
                        Vec3 u = evaluateList<Kern>(list, shape.position(i, j, k));
                        if (interpolate) u += separated.u[k - k0][j - j0][i - i0];
                        values[idx] = u;
                    }
        }
    }, 1);  // a block a chunk: blocks cost from nothing (no point wanted) to tens of microseconds
}

}  // namespace

void Treecode::fillGrid(const GridShape& shape, UniformGrid<Vec3>& out) const {
    out.reset(shape);
    if (shape.pointCount() == 0 || nodes_.empty()) return;  // reset() zeroes every point
    dispatchKernel(kernel_, [&](auto kern) { fillBlocks<decltype(kern)>(*this, shape, nullptr, out.data()); });
}

void Treecode::fillGridPoints(const GridShape& shape, std::span<const std::uint8_t> wanted, UniformGrid<Vec3>& out) const {
    checkGridPoints(shape, wanted, out);
    if (shape.pointCount() == 0) return;
    if (nodes_.empty()) {
        for (std::size_t i = 0; i < wanted.size(); ++i)
            if (wanted[i]) out.data()[i] = Vec3{};
        return;
    }
    dispatchKernel(kernel_, [&](auto kern) { fillBlocks<decltype(kern)>(*this, shape, wanted.data(), out.data()); });
}

void Treecode::velocities(std::span<const Vec3> points, std::span<Vec3> out) const {
    if (out.size() != points.size()) throw Error("velocityAt: output size differs from point count");
    if (nodes_.empty()) {
        std::fill(out.begin(), out.end(), Vec3{});
        return;
    }
    // Few points (a body's contact points): one walk each. Many: the points in Morton order,
    // in runs of kRun that share one walk and one interaction list, as the grid fill's blocks
    // do (the run's box passes a node's test only if every point in it would). Non-finite
    // points have no Morton code and take the per-point walk.
    constexpr std::size_t kRun = 16, kBlockedFrom = 256;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys;
    if (points.size() >= kBlockedFrom && points.size() < std::numeric_limits<std::uint32_t>::max()) {
        std::vector<std::uint32_t> finite;
        finite.reserve(points.size());
        for (std::size_t i = 0; i < points.size(); ++i)
            if (isFinite(points[i])) finite.push_back(std::uint32_t(i));
        keys = sortedMortonKeys(points, finite);
    }
    dispatchKernel(kernel_, [&](auto kern) {
        using Kern = decltype(kern);
        if (keys.empty()) {
            parallelFor(points.size(), [&](std::size_t b, std::size_t e) {
                for (std::size_t i = b; i < e; ++i) out[i] = velocityT(kern, points[i]);
            }, 64);
            return;
        }
        for (std::size_t i = 0; i < points.size(); ++i)
            if (!isFinite(points[i])) out[i] = velocityT(kern, points[i]);
        const std::size_t runs = (keys.size() + kRun - 1) / kRun;
        tbb::enumerable_thread_specific<InteractionList> lists;
        parallelFor(runs, [&](std::size_t b, std::size_t e) {
            InteractionList& list = lists.local();
            for (std::size_t r = b; r < e; ++r) {
                const std::size_t k0 = r * kRun, k1 = std::min(keys.size(), k0 + kRun);
                Box box;
                for (std::size_t k = k0; k < k1; ++k) box.include(points[keys[k].second]);
                buildInteractionList<Kern>(*this, box, list);
                for (std::size_t k = k0; k < k1; ++k) out[keys[k].second] = evaluateList<Kern>(list, points[keys[k].second]);
            }
        }, 4);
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
    void fillGrid(const GridShape& shape, UniformGrid<Vec3>& out) const override { tree_.fillGrid(shape, out); }
    void fillGridPoints(const GridShape& shape, std::span<const std::uint8_t> wanted,
                        UniformGrid<Vec3>& out) const override {
        tree_.fillGridPoints(shape, wanted, out);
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
