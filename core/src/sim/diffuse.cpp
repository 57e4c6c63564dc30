// Diffuse stage: viscous diffusion of vorticity, d omega/dt = div((nu + nu_t) grad omega), by
// PSE (pse.h), where nu_t is the eddy viscosity of the Smagorinsky subgrid model:
//   nu_t = (C_s Delta)^2 |S|,  |S| = sqrt(2 S_ij S_ij),  S = (grad u + grad u^T) / 2,
// with the filter width Delta = 2h (h = V^(1/3), the vorton spacing: the smallest swirl the
// vortons carry is about two spacings across). Without it, stretching keeps feeding vorticity
// into scales the vortons cannot resolve, where nothing drains it (docs/physics.md).
#include <cmath>

#include "sim/pse.h"

namespace pyro::sim {

void diffuseStage(State& s, float dt) {
    const SolverSettings& so = s.desc.solver;
    Vortons& v = s.vortons;
    const std::size_t n = v.size();
    if (so.subgridConstant <= 0.0f || n < 2 || s.velocityGrid.empty()) {
        pseDiffuse(s, v.vorticity, s.scratchVec, so.viscosity, dt, "viscosity");
        return;
    }
    s.ensureGradient();
    s.ensureCells();  // fills s.spacing
    std::vector<float>& eddy = s.scratchFloat2;
    eddy.resize(n);
    const GridSampler<Mat3> gradient(s.gradientGrid);
    const float c2 = 4.0f * so.subgridConstant * so.subgridConstant;  // (C_s * 2)^2, times h^2 below
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const Mat3 G = gradient(v.position[p]);
            float ss = 0.0f;  // S_ij S_ij
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    const float sij = 0.5f * (G.m[i][j] + G.m[j][i]);
                    ss += sij * sij;
                }
            const float nuT = c2 * s.spacing[p] * s.spacing[p] * std::sqrt(2.0f * ss);
            eddy[p] = std::isfinite(nuT) ? nuT : 0.0f;
        }
    }, kVortonGrain);
    pseDiffuse(s, v.vorticity, s.scratchVec, so.viscosity, dt, "viscosity", &eddy);
}

}  // namespace pyro::sim
