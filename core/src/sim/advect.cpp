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
    // Tracers go in batches: first every start velocity of the batch, then every midpoint
    // sample. The samples of a phase are independent, so the processor overlaps several
    // (each is a chain of dependent loads and interpolations); tracer by tracer, the midpoint
    // sample waits for the start sample. 1.5x faster per tracer in a micro-benchmark.
    const float tracerMax2 = parallelReduce(t.size(), 0.0f, [&](std::size_t b, std::size_t e) {
        const Mover m = mover;
        constexpr std::size_t kBatch = 16;
        Vec3 u0[kBatch], u[kBatch];
        float top = 0.0f;
        for (std::size_t b0 = b; b0 < e; b0 += kBatch) {
            const std::size_t n = std::min(kBatch, e - b0);
            for (std::size_t l = 0; l < n; ++l) u0[l] = m.field(position[b0 + l], m.wind0);
            for (std::size_t l = 0; l < n; ++l) u[l] = m.moveVelocity(position[b0 + l], u0[l]);
            for (std::size_t l = 0; l < n; ++l) {
                const std::size_t p = b0 + l;
                top = std::max(top, speed2(u[l]));
                Vec3 x = position[p] + u[l] * m.dt;
                for (const BodyState& body : bodies) {  // no flow through bodies
                    const Vec3 r = x - body.position;
                    const float d2 = lengthSquared(r);
                    if (d2 < body.radius * body.radius) {
                        const float d = std::sqrt(d2);
                        x = body.position + (d > 0.0f ? r / d : Vec3{0, 1, 0}) * body.radius;
                    }
                }
                position[p] = x;
                velocity[p] = u0[l];
                age[p] += m.dt;
            }
        }
        return top;
    }, fastest);
    s.maxSpeed = std::sqrt(std::max(vortonMax2, tracerMax2));
    s.positionsChanged();
}

}  // namespace pyro::sim
