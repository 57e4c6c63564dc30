// Buoyancy stage: baroclinic generation of vorticity in the Boussinesq approximation,
//   d omega/dt = buoyancyScale * (grad rho x g) / rho0,
// with the ideal-gas density rho = rho0 T0 / T (rho0 = ambient density at T0 = ambient
// temperature). grad rho at each vorton is the SPH estimate of the density deviation field,
//   grad rho'(x_p) = sum_q V_q rho'_q grad W_eps(x_p - x_q),   rho' = rho - rho0,
// where space without vortons holds ambient fluid (rho' = 0), so the edge of an isolated hot
// blob sees the jump to ambient density.
#include <algorithm>
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {

void buoyancyStage(State& s, float dt) {
    Vortons& v = s.vortons;
    const std::size_t n = v.size();
    const FluidSettings& f = s.desc.fluid;
    if (n == 0 || f.buoyancyScale == 0.0f || lengthSquared(f.gravity) == 0.0f) return;
    s.ensureCells();
    const float rho0 = f.ambientDensity, T0 = f.ambientTemperature;
    std::vector<float>& dev = s.scratchFloat;
    dev.resize(n);
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p)
            dev[p] = rho0 * T0 / std::max(v.temperature[p], kMinTemperature) - rho0;
    });
    const float CW = smoothingNormalisation();
    const float cut2 = kPseCutoff * kPseCutoff;
    const Vec3 gain = f.gravity * (f.buoyancyScale * dt / rho0);
    std::vector<Vec3>& dOmega = s.scratchVec;
    dOmega.resize(n);
    parallelFor(
        n,
        [&](std::size_t b, std::size_t e) {
            for (std::size_t p = b; p < e; ++p) {
                const Vec3 xp = v.position[p];
                const float hp = s.spacing[p];
                Vec3 grad;
                s.cells.forEachCandidate(xp, [&](std::uint32_t q) {
                    if (q == p || dev[q] == 0.0f) return;
                    const Vec3 d = v.position[q] - xp;  // x_q - x_p
                    const float r2 = lengthSquared(d);
                    const float eps = 0.5f * (hp + s.spacing[q]);
                    const float e2 = eps * eps;
                    if (r2 >= cut2 * e2) return;
                    // grad_x W(x_p - x_q) = -2 (x_p - x_q)/eps^2 W = 2 d / eps^2 W
                    const float W = CW * std::exp(-r2 / e2) / (e2 * eps);
                    grad += d * (v.volume[q] * dev[q] * 2.0f * W / e2);
                });
                dOmega[p] = cross(grad, gain);
            }
        },
        256);
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const Vec3 w = v.vorticity[p] + dOmega[p];
            if (isFinite(w)) v.vorticity[p] = w;
        }
    });
}

}  // namespace pyro::sim
