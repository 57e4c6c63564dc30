// Poisson (vector potential) velocity solver. Interim: until the multigrid lands this
// evaluates velocity with the treecode it will take its boundary values from.
#include "velocity/solvers.h"

namespace pyro::velocity_detail {

std::unique_ptr<VelocitySolver> makePoissonSolver(const VelocitySettings& s) {
    return makeTreecodeSolver(s);
}

}  // namespace pyro::velocity_detail
