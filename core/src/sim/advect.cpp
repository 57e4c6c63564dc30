// Advect stage: move vortons and tracers through the velocity grid (plus wind), by forward
// Euler or the midpoint rule. Tracers are sampled, moved, aged and kept out of bodies in this
// one pass; vortons use the velocity the velocity stage sampled for the first evaluation.
// The fastest particle's speed is kept for the next frame's CFL substep count.
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {

namespace {

// One particle's move through the velocity field: the start velocity u0 and the velocity it
// moves with over the substep (u0 under Euler, the midpoint's under the midpoint rule). Built
// per chunk, so the sampler's constants live in registers across the loop.
struct Mover {
    PaddedVec3Sampler::View grid;
    bool haveGrid, midpoint;
    float dt;
    Vec3 wind0, windHalf;

    Vec3 field(Vec3 p, Vec3 wind) const { return haveGrid ? grid(p) + wind : wind; }
    Vec3 moveVelocity(Vec3 x, Vec3 u0) const { return midpoint ? field(x + u0 * (0.5f * dt), windHalf) : u0; }
};

// Squared speed, with a non-finite one counted as zero: such a particle is removed by the kill
// stage and must not drive the substep count.
inline float speed2(Vec3 u) {
    const float q = lengthSquared(u);
    return q < 3.0e38f ? q : 0.0f;
}

}  // namespace

void advectStage(State& s, float dt) {
    const UniformGrid<Vec3>& grid = s.velocityGrid;
    const bool haveGrid = !grid.empty();
    if (haveGrid) s.velocitySampler.assign(grid);
    const Mover mover{s.velocitySampler.view(), haveGrid, s.desc.solver.advection == AdvectionScheme::Midpoint, dt,
                      s.windAt(s.time), s.windAt(s.time + 0.5 * dt)};
    // The fastest particle's squared speed is reduced as the particles move.
    auto fastest = [](float a, float b) { return std::max(a, b); };
    Vortons& v = s.vortons;
    const float vortonMax2 = parallelReduce(v.size(), 0.0f, [&](std::size_t b, std::size_t e) {
        const Mover m = mover;
        float top = 0.0f;
        for (std::size_t p = b; p < e; ++p) {
            const Vec3 u = m.moveVelocity(v.position[p], v.velocity[p]);
            top = std::max(top, speed2(u));
            v.position[p] = v.position[p] + u * m.dt;
            v.age[p] += m.dt;
        }
        return top;
    }, fastest);
    Tracers& t = s.tracers;
    const std::vector<BodyState>& bodies = s.bodies;
    Vec3* position = t.position.data();
    Vec3* velocity = t.velocity.data();
    float* age = t.age.data();
    const float tracerMax2 = parallelReduce(t.size(), 0.0f, [&](std::size_t b, std::size_t e) {
        const Mover m = mover;
        float top = 0.0f;
        for (std::size_t p = b; p < e; ++p) {
            const Vec3 x0 = position[p];
            const Vec3 u0 = m.field(x0, m.wind0);
            const Vec3 u = m.moveVelocity(x0, u0);
            top = std::max(top, speed2(u));
            Vec3 x = x0 + u * m.dt;
            for (const BodyState& body : bodies) {  // no flow through bodies
                const Vec3 r = x - body.position;
                const float d2 = lengthSquared(r);
                if (d2 < body.radius * body.radius) {
                    const float d = std::sqrt(d2);
                    x = body.position + (d > 0.0f ? r / d : Vec3{0, 1, 0}) * body.radius;
                }
            }
            position[p] = x;
            velocity[p] = u0;
            age[p] += m.dt;
        }
        return top;
    }, fastest);
    s.maxSpeed = std::sqrt(std::max(vortonMax2, tracerMax2));
    s.positionsChanged();
}

}  // namespace pyro::sim
