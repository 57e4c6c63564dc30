// Diffuse stage: viscous diffusion of vorticity, d omega/dt = nu lap omega, by PSE (pse.h).
#include "sim/pse.h"

namespace pyro::sim {

void diffuseStage(State& s, float dt) {
    pseDiffuse(s, s.vortons.vorticity, s.scratchVec, s.desc.solver.viscosity, dt, "viscosity");
}

}  // namespace pyro::sim
