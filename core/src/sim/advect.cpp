// Advect stage: move vortons and tracers through the velocity grid (plus wind), by forward
// Euler or the midpoint rule. Tracers are sampled, moved, aged and kept out of bodies in this
// one pass; vortons use the velocity the velocity stage sampled for the first evaluation.
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {

void advectStage(State& s, float dt) {
    const UniformGrid<Vec3>& grid = s.velocityGrid;
    const bool haveGrid = !grid.empty();
    const bool midpoint = s.desc.solver.advection == AdvectionScheme::Midpoint;
    const Vec3 wind0 = s.windAt(s.time), windHalf = s.windAt(s.time + 0.5 * dt);
    const UniformGrid<Vec3> none(GridShape{Vec3{}, Vec3{1, 1, 1}, 2, 2, 2});
    const GridSampler<Vec3> velocity(haveGrid ? grid : none);
    auto field = [&](Vec3 p, Vec3 wind) { return haveGrid ? velocity(p) + wind : wind; };
    auto move = [&](Vec3 x, Vec3 u0) {
        if (!midpoint) return x + u0 * dt;
        const Vec3 xm = x + u0 * (0.5f * dt);
        return x + field(xm, windHalf) * dt;
    };
    Vortons& v = s.vortons;
    parallelFor(v.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            v.position[p] = move(v.position[p], v.velocity[p]);
            v.age[p] += dt;
        }
    });
    Tracers& t = s.tracers;
    const std::vector<BodyState>& bodies = s.bodies;
    parallelFor(t.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const Vec3 u0 = field(t.position[p], wind0);
            Vec3 x = move(t.position[p], u0);
            for (const BodyState& body : bodies) {  // no flow through bodies
                const Vec3 r = x - body.position;
                const float d2 = lengthSquared(r);
                if (d2 < body.radius * body.radius) {
                    const float d = std::sqrt(d2);
                    x = body.position + (d > 0.0f ? r / d : Vec3{0, 1, 0}) * body.radius;
                }
            }
            t.position[p] = x;
            t.velocity[p] = u0;
            t.age[p] += dt;
        }
    });
    s.positionsChanged();
}

}  // namespace pyro::sim
