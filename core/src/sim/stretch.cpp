// Stretch stage: vortex stretching and tilting in the transpose form
//   d omega / dt = (grad u)^T . omega,
// which, summed over vortons with the exact pairwise gradient, conserves total vorticity.
//
// With the direct velocity method the gradient is evaluated pairwise from the regularised
// kernel: each pair's contributions to the two vortons are exact negatives, so the total
// strength sum(omega V) changes only by round-off. With the treecode and Poisson methods the
// gradient comes from central differences on the velocity grid (fast; conserves the total
// only to the grid's truncation error).
#include <algorithm>
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "pyrograph/core/velocity.h"
#include "sim/state.h"

namespace pyro::sim {
namespace {

constexpr float kFourPi = 12.5663706144f;

Mat3 sampleGradient(const UniformGrid<Mat3>& g, Vec3 p) {
    const GridShape& sh = g.shape();
    int i, j, k;
    Vec3 t;
    sh.locate(p, i, j, k, t);
    Mat3 out;
    for (int c = 0; c < 8; ++c) {
        const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
        const float w = (di ? t.x : 1 - t.x) * (dj ? t.y : 1 - t.y) * (dk ? t.z : 1 - t.z);
        const Mat3& m = g.at(i + di, j + dj, k + dk);
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) out.m[a][b] += w * m.m[a][b];
    }
    return out;
}

// d/ds of the kernel factor K(s/sigma), by a central difference of the velocity module's K.
float kernelSlope(KernelKind kind, float rho) {
    const float h = 1e-3f * std::max(rho, 1.0f);
    const float lo = std::max(rho - h, 0.0f);
    return (kernelFactor(kind, rho + h) - kernelFactor(kind, lo)) / (rho + h - lo);
}

void stretchPairwise(State& s, float dt) {
    Vortons& v = s.vortons;
    const std::size_t n = v.size();
    const KernelKind kind = s.desc.solver.kernel;
    s.scratchVec.resize(n);
    std::vector<Vec3>& dAlpha = s.scratchVec;
    parallelFor(
        n,
        [&](std::size_t b, std::size_t e) {
            for (std::size_t p = b; p < e; ++p) {
                const Vec3 xp = v.position[p];
                const Vec3 ap = v.vorticity[p] * v.volume[p];
                const float sp2 = v.radius[p] * v.radius[p];
                Vec3 acc;
                for (std::size_t q = 0; q < n; ++q) {
                    if (q == p) continue;
                    const Vec3 r = xp - v.position[q];
                    const float r2 = lengthSquared(r);
                    if (!(r2 > 0.0f)) continue;
                    const Vec3 c = cross(ap, v.vorticity[q] * v.volume[q]);
                    // Symmetric core radius so that the pair terms are exact negatives.
                    const float sigma = std::sqrt(0.5f * (sp2 + v.radius[q] * v.radius[q]));
                    const float d = std::sqrt(r2);
                    const float rho = d / sigma;
                    const float K = kernelFactor(kind, rho);
                    const float dK = kernelSlope(kind, rho) / sigma;  // dK/ds
                    // u_q(x) = g(|r|) alpha_q x r, g(s) = K/(4 pi s^3); grad_r[(r.c) g] = c g + (r.c) g'(s)/s r
                    const float g = K / (kFourPi * r2 * d);
                    const float gPrimeOverS = (dK / (kFourPi * r2 * d) - 3.0f * K / (kFourPi * r2 * r2)) / d;
                    acc += c * g + r * (dot(r, c) * gPrimeOverS);
                }
                dAlpha[p] = acc;
            }
        },
        64);
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const float V = std::max(v.volume[p], 1e-30f);
            const Vec3 w = v.vorticity[p] + dAlpha[p] * (dt / V);
            if (isFinite(w)) v.vorticity[p] = w;
        }
    });
}

}  // namespace

void stretchStage(State& s, float dt) {
    Vortons& v = s.vortons;
    if (v.size() == 0) return;
    if (s.desc.solver.velocityMethod == VelocityMethod::Direct) {
        stretchPairwise(s, dt);
        return;
    }
    if (s.velocityGrid.empty()) return;
    if (!s.gradientValid) {
        velocityGradient(s.velocityGrid, s.gradientGrid);
        s.gradientValid = true;
    }
    const UniformGrid<Mat3>& grad = s.gradientGrid;
    parallelFor(v.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const Mat3 G = sampleGradient(grad, v.position[p]);
            const Vec3 w = v.vorticity[p] + G.transposeTimes(v.vorticity[p]) * dt;
            if (isFinite(w)) v.vorticity[p] = w;
        }
    });
}

}  // namespace pyro::sim
