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
    // V_q grad W = V_q (2 C_W / eps^5) exp(-r^2/eps^2) d, and the PSE row weight of the pair is
    // V_q C exp(-r^2/eps^2)/eps^5, so each term is d * weight * 2 C_W / C.
    const float toGradient = 2.0f * smoothingNormalisation() / pseNormalisation();
    const Vec3 gain = f.gravity * (f.buoyancyScale * dt / rho0);
    std::vector<Vec3>& dOmega = s.scratchVec;
    dOmega.resize(n);
    if (s.pseValid || s.pseRowsWanted()) {
        // Heat diffusion needs the rows in this substep anyway: build them once and read them.
        s.ensurePseWeights();
        if (s.pseRows() == 0) return;  // no neighbours: no gradient
        parallelFor(s.pseRows(), [&](std::size_t b, std::size_t e) {
            s.forEachPseRow(b, e, [&](std::uint32_t p, std::uint32_t k0, std::uint32_t k1) {
                const Vec3 xp = v.position[p];
                Vec3 grad;
                for (std::uint32_t k = k0; k < k1; ++k) {
                    const std::uint32_t q = s.pseIndex[k];
                    grad += (v.position[q] - xp) * (dev[q] * s.pseWeight[k]);
                }
                dOmega[p] = cross(grad * toGradient, gain);
            });
        }, kVortonGrain);
    } else {
        // Buoyancy is the only neighbour sum of this substep: one pass over the neighbours, the
        // same weights in the same order as the rows would hold, nothing stored.
        s.ensureCells();
        parallelFor(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t p = b; p < e; ++p) {
                const Vec3 xp = v.position[p];
                Vec3 grad;
                s.forEachPseNeighbour(p, [&](std::uint32_t q, float w) { grad += (v.position[q] - xp) * (dev[q] * w); });
                dOmega[p] = cross(grad * toGradient, gain);
            }
        }, kVortonGrain);
    }
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const Vec3 w = v.vorticity[p] + dOmega[p];
            if (isFinite(w)) v.vorticity[p] = w;
        }
    });
}

}  // namespace pyro::sim
