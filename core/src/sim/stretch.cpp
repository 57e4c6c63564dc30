// Stretch stage: vortex stretching and tilting in the transpose form
//   d omega / dt = (grad u)^T . omega,
// which, summed over vortons with the exact pairwise gradient, conserves total vorticity.
//
// With the direct velocity method the gradient is evaluated pairwise from the regularised
// kernel: each pair's contributions to the two vortons are exact negatives, so the total
// strength sum(omega V) changes only by round-off. With the treecode and Poisson methods the
// gradient comes from central differences on the velocity grid (fast; conserves the total
// only to the grid's truncation error), and each substep applies the exponential
// omega' = exp(dt (grad u)^T) omega (stable for compressive strain at any dt).
#include <algorithm>
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "pyrograph/core/velocity.h"
#include "sim/exponential.h"
#include "sim/state.h"

namespace pyro::sim {

namespace {

constexpr float kFourPi = 12.5663706144f;

// Largest growth of |omega| one substep of grid stretching may cause (an under-resolved strain
// would otherwise amplify vorticity without bound); a warning says when it acts.
constexpr float kMaxStretchGrowth = 2.0f;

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
    s.ensureGradient();
    const GridSampler<Mat3> grad(s.gradientGrid);  // the sampler the diffusion stage reads it with
    // The fastest flow a frame can carry stably is U = maxSubsteps cfl h_grid / timeStep; a
    // vorton of core sigma whose |omega| sigma exceeds U could not be advected, so stretching
    // may not take |omega| beyond U / sigma (nor more than double it in one substep).
    const SolverSettings& so = s.desc.solver;
    const float uLimit = float(so.maxSubsteps) * so.cfl * std::max(s.gridSpacing, 1e-6f) / so.timeStep;
    // Exponential integrator with the gradient frozen over the substep:
    // omega' = exp(dt (grad u)^T) omega, exact for the linear ODE and stable at any dt.
    const std::size_t limited = parallelReduce(
        v.size(), std::size_t{0},
        [&](std::size_t b, std::size_t e) {
            std::size_t count = 0;
            for (std::size_t p = b; p < e; ++p) {
                const Mat3 G = grad(v.position[p]);
                Mat3 A;
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) A.m[i][j] = G.m[j][i] * dt;
                const Vec3 w0 = v.vorticity[p];
                Vec3 w = expTimes(A, w0);
                const float l0 = length(w0), l1 = length(w);
                const float cap = std::max(l0, std::min(kMaxStretchGrowth * l0, uLimit / std::max(v.radius[p], 1e-6f)));
                if (l1 > cap) {
                    w *= cap / l1;
                    ++count;
                }
                if (isFinite(w)) v.vorticity[p] = w;
            }
            return count;
        },
        [](std::size_t a, std::size_t b) { return a + b; }, kVortonGrain);
    if (limited > 0) s.warn("stretch: vorticity growth limited (under-resolved strain)");
}

}  // namespace pyro::sim
