// Internal declarations shared by the velocity solvers (not part of the public API).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "pyrograph/core/velocity.h"
#include "velocity/kernels.h"

namespace pyro::velocity_detail {

// Vortons as flat float arrays, the layout every inner loop reads. Strength alpha = omega * V.
struct PackedVortons {
    std::vector<float> px, py, pz;  // position, m
    std::vector<float> ax, ay, az;  // strength alpha, m^3/s
    std::vector<float> invSigma2;   // 1 / sigma^2, 1/m^2
    std::vector<float> coef;        // 1 / (4 pi sigma^3), 1/m^3
    std::vector<float> sigma;       // m
    std::size_t size() const { return px.size(); }
    void clear();
    void resize(std::size_t n);
    // Copies the finite vortons of `src` (those with finite position, vorticity, radius and
    // volume) in order; `order`, when given, lists source indices in the order to store them.
    // Throws pyro::Error if the spans of `src` differ in length.
    void assign(const VortonSource& src, std::span<const std::uint32_t> order = {});
    Box bounds() const;
    float maxSigma() const;
};

// Indices of the finite vortons of src, in order. Throws pyro::Error on span-size mismatch.
std::vector<std::uint32_t> finiteVortons(const VortonSource& src);

// Velocity at x from vortons [begin, end) by direct summation with kernel Kern (m/s).
template <class Kern>
inline Vec3 directVelocity(const Kern& kern, const PackedVortons& v, std::size_t begin, std::size_t end, Vec3 x) {
    float ux = 0.0f, uy = 0.0f, uz = 0.0f;
    const float* px = v.px.data();
    const float* py = v.py.data();
    const float* pz = v.pz.data();
    const float* ax = v.ax.data();
    const float* ay = v.ay.data();
    const float* az = v.az.data();
    const float* is2 = v.invSigma2.data();
    const float* cf = v.coef.data();
    for (std::size_t j = begin; j < end; ++j) {
        const float rx = x.x - px[j], ry = x.y - py[j], rz = x.z - pz[j];
        const float r2 = rx * rx + ry * ry + rz * rz;
        const float s = kern.q(r2 * is2[j]) * cf[j];
        ux += s * (ay[j] * rz - az[j] * ry);
        uy += s * (az[j] * rx - ax[j] * rz);
        uz += s * (ax[j] * ry - ay[j] * rx);
    }
    return {ux, uy, uz};
}

// Vector potential psi at x from vortons [begin, end) (m^2/s): psi = sum alpha g(rho)/(4 pi sigma).
template <class Kern>
inline Vec3 directPotential(const Kern& kern, const PackedVortons& v, std::size_t begin, std::size_t end, Vec3 x) {
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;
    for (std::size_t j = begin; j < end; ++j) {
        const float rx = x.x - v.px[j], ry = x.y - v.py[j], rz = x.z - v.pz[j];
        const float r2 = rx * rx + ry * ry + rz * rz;
        const float invS = 1.0f / v.sigma[j];
        const float s = kern.g(r2 * v.invSigma2[j]) * kInv4Pi * invS;
        sx += s * v.ax[j];
        sy += s * v.ay[j];
        sz += s * v.az[j];
    }
    return {sx, sy, sz};
}

// Barnes-Hut octree over vortons sorted by Morton code. Nodes are stored in depth-first
// pre-order with a skip index, so a traversal is a forward scan without a stack; each node's
// vortons are one contiguous range of the sorted arrays.
class Treecode {
public:
    struct Node {
        float cx, cy, cz;   // expansion centre: |alpha|-weighted centroid, m
        float accept2;      // far-field expansion used when |x - c|^2 > accept2, m^2
        float ax, ay, az;   // total strength A = sum alpha, m^3/s
        float invSigma2;    // monopole core: 1/sigma_eff^2
        float coef;         // 1/(4 pi sigma_eff^3)
        float invSigma;     // 1/sigma_eff
        float coef2;        // 1/(4 pi sigma_eff^5): scales dq/d(rho^2) into dF/d(r^2)
        float m[9];         // first moment M_jk = sum (x_i - c)_j alpha_k, m^4/s
        float vx, vy, vz;   // axial vector of M: v_m = eps_mnk M_nk
        float coef3;        // 1/(4 pi sigma_eff^7): scales d2q/d(rho^2)^2 into F''
        float q[18];        // second moment Q_jlk = sum d_j d_l alpha_k, (j<=l) pairs xx,xy,xz,yy,yz,zz; m^5/s
        float tx, ty, tz;   // trace tr_k = sum |d|^2 alpha_k
        std::uint32_t begin, end;  // vorton range
        std::uint32_t next;        // index of the next node after this subtree
        std::uint32_t leaf;        // 1 for a leaf
    };

    // Sorts a copy of the vortons and builds the tree (in parallel, deterministically).
    // theta <= 0 makes every evaluation exact (direct).
    void build(const VortonSource& src, KernelKind kernel, float theta, int leafSize = 16);
    Vec3 velocity(Vec3 x) const;
    Vec3 potential(Vec3 x) const;
    void velocities(std::span<const Vec3> points, std::span<Vec3> out) const;
    // Velocity at every point of `shape`, evaluated in blocks of 4x4x4 points that share one
    // tree walk (see treecode.cpp).
    void fillGrid(const GridShape& shape, UniformGrid<Vec3>& out) const;
    // The same at the points whose `wanted` entry is non-zero (others untouched); `out` must
    // already have `shape`. Blocks with no wanted point are skipped, and each computed value is
    // the one fillGrid gives there (a block's walk does not depend on which points it serves).
    void fillGridPoints(const GridShape& shape, std::span<const std::uint8_t> wanted, UniformGrid<Vec3>& out) const;
    const PackedVortons& vortons() const { return sorted_; }
    const std::vector<Node>& nodes() const { return nodes_; }
    KernelKind kernel() const { return kernel_; }
    float theta() const { return theta_; }  // the opening angle of the last build
    bool empty() const { return sorted_.size() == 0; }

private:
    // A node's sums while the tree is built (double): |alpha| weights w, w x and w sigma, the
    // plain sums of x and alpha, the core radii's range, the tight box, the centre c and the
    // moments about it (m: 9, q: 18, as in Node).
    struct NodeSums {
        double w = 0, wp[3] = {0, 0, 0}, ws = 0, g[3] = {0, 0, 0}, A[3] = {0, 0, 0};
        double c[3] = {0, 0, 0};
        double m[9] = {};
        double q[18] = {};
        std::uint32_t count = 0;
        float sigmaMax = 0.0f, sigmaMin = std::numeric_limits<float>::max();
        Box tight;
        void setCentre();
    };
    static void sumLeaf(const PackedVortons& v, std::uint32_t b, std::uint32_t e, NodeSums& ns);
    static void sumChildren(const std::vector<Node>& nodes, std::size_t id, std::vector<NodeSums>& sums);
    static void finishNode(const NodeSums& ns, double r2max, KernelKind kernel, float theta, Node& nd);
    template <class Kern> Vec3 velocityT(const Kern& kern, Vec3 x) const;
    template <class Kern> Vec3 potentialT(const Kern& kern, Vec3 x) const;

    KernelKind kernel_ = KernelKind::Gaussian;
    float theta_ = 0.5f;
    PackedVortons sorted_;
    std::vector<Node> nodes_;
    std::vector<NodeSums> sums_;  // build scratch, reused
    std::vector<std::uint32_t> subtrees_, aboveSubtrees_;  // build scratch: the node sums' tasks
};

// Validates settings, throwing InvalidDescriptionError("velocity.<field>", ...) if bad.
void validate(const VelocitySettings& s);

// Fills `out` over `shape` by evaluating solver.velocityAt at every point (parallel).
void fillGridByPoints(const VelocitySolver& solver, const GridShape& shape, UniformGrid<Vec3>& out);
// Throws Error unless `out` has `shape` and `wanted` one entry per point (fillGridPoints).
void checkGridPoints(const GridShape& shape, std::span<const std::uint8_t> wanted, const UniformGrid<Vec3>& out);

std::unique_ptr<VelocitySolver> makeDirectSolver(const VelocitySettings& s);
std::unique_ptr<VelocitySolver> makeTreecodeSolver(const VelocitySettings& s);
std::unique_ptr<VelocitySolver> makePoissonSolver(const VelocitySettings& s);

}  // namespace pyro::velocity_detail
