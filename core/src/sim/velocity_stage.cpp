// Velocity stage: vorticity -> velocity on a grid spanning every particle and body ->
// velocity at each vorton (plus wind). Tracers sample the same grid when they are advected.
#include <algorithm>
#include <cmath>
#include <string>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {

void velocityStage(State& s, float /*dt*/) {
    bool overBudget = false;
    const GridShape shape = domainGridShape(s, &overBudget);
    if (overBudget)
        s.warn("velocity grid: gridResolution " + std::to_string(s.desc.solver.gridResolution) +
               " needs more than 128^3 points; the grid is lowered to that budget");
    Vortons& v = s.vortons;
    if (v.size() > 0 && s.solver) {
        VortonSource src{v.position, v.vorticity, v.radius, v.volume};
        s.solver->update(src);
        s.solver->fillGrid(shape, s.velocityGrid);
    } else {
        s.velocityGrid.reset(shape, Vec3{});
    }
    s.gradientValid = false;
    s.gridSpacing = shape.spacing.x;
    const Vec3 wind = s.windAt(s.time);
    const std::vector<Vec3>& g = s.velocityGrid.values();
    // The CFL speed is taken from the particles as they move (advect stage); here the grid is
    // only checked for non-finite values (NaN or Inf anywhere makes the sum non-finite).
    const int finite = parallelReduce(
        g.size(), 1,
        [&](std::size_t b, std::size_t e) {
            float sum = 0.0f;
            for (std::size_t i = b; i < e; ++i) sum += 0.0f * (g[i].x + g[i].y + g[i].z);
            return sum == 0.0f ? 1 : 0;
        },
        [](int a, int b) { return a & b; }, 4096);
    if (!finite) s.warn("velocity: non-finite velocity on the grid");
    const UniformGrid<Vec3>& grid = s.velocityGrid;
    parallelFor(v.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) v.velocity[i] = grid.sample(v.position[i]) + wind;
    }, kVortonGrain);
}

}  // namespace pyro::sim
