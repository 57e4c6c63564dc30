// Advect stage: move vortons and tracers through the velocity grid (plus wind), by forward
// Euler or the midpoint rule, and tracers optionally by Adams-Bashforth 2 (TracerAdvection).
// Tracers are sampled, moved, aged and kept out of bodies in this one pass; vortons use the
// velocity the velocity stage sampled for the first evaluation. The fastest particle's speed
// is kept for the next frame's CFL substep count.
//
// Adams-Bashforth 2 for the tracers, with the step ratio r = dt_n / dt_(n-1):
//   x_(n+1) = x_n + dt_n ((1 + r/2) u_n - (r/2) u_(n-1)),  u_n = u(x_n, t_n),
// where u_(n-1) is the start velocity the tracer stored in its last substep. It is the
// integral over [t_n, t_n + dt_n] of the line through (t_(n-1), u_(n-1)) and (t_n, u_n), so
// it is second order in dt for a field that changes in time (the midpoint rule here samples
// the grid of t_n twice, freezing the field over the substep), with one grid sample per
// tracer and substep instead of two. On a rotation (imaginary eigenvalue i w) both schemes
// gain |g| - 1 = O((w dt)^4) per substep: the same weak growth. A tracer that has not moved
// yet (age 0) has no u_(n-1) and takes a midpoint step; so does every tracer when the substep
// is more than twice the last (the extrapolation would amplify u_n - u_(n-1) by more than 2),
// and a tracer whose velocity jumped since its last substep (the guard below).
//
// When the velocity stage computed only the grid points around the particles, a midpoint more
// than a cell away from its particle may fall outside them: such particles are left for a
// second pass that runs after the rest of the grid has been computed (rare: the CFL limit asks
// for half a cell per substep).
#include <cmath>
#include <cstring>
#include <span>

#include <tbb/enumerable_thread_specific.h>

#include "pyrograph/core/lanes8.h"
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
    // Per-axis speed (m/s) below which the midpoint x + u0 dt/2 stays within 0.99 of a cell of
    // x, i.e. inside the computed points; infinite when every point is computed.
    float reach;
    // Tracers by Adams-Bashforth 2: move velocity now * u_n - previous * u_(n-1), for tracers
    // whose |u_n - u_(n-1)|^2 is at most jump2 (the rest take a midpoint step).
    bool extrapolate;
    float now, previous, jump2;

    Vec3 field(Vec3 p, Vec3 wind) const { return haveGrid ? grid(p) + wind : wind; }
    Vec3 moveVelocity(Vec3 x, Vec3 u0) const { return midpoint ? field(x + u0 * (0.5f * dt), windHalf) : u0; }
    // False when the midpoint may lie outside the computed points (a non-finite u0 counts as
    // covered: the kill stage removes that particle).
    bool covered(Vec3 u0) const {
        return !(std::fabs(u0.x) >= reach || std::fabs(u0.y) >= reach || std::fabs(u0.z) >= reach);
    }
    // A tracer's move velocity from its start velocity u0, the start velocity uPrev it stored in
    // its last substep and its age (s); and whether that needs no grid point beyond its own cell.
    bool extrapolates(Vec3 u0, Vec3 uPrev, float age) const {
        return extrapolate && age > 0.0f && lengthSquared(u0 - uPrev) <= jump2;
    }
    Vec3 tracerVelocity(Vec3 x, Vec3 u0, Vec3 uPrev, float age) const {
        return extrapolates(u0, uPrev, age) ? u0 * now - uPrev * previous : moveVelocity(x, u0);
    }
    bool tracerCovered(Vec3 u0, Vec3 uPrev, float age) const { return extrapolates(u0, uPrev, age) || covered(u0); }
};

// Largest step ratio dt_n / dt_(n-1) the tracers' Adams-Bashforth step takes (above it, the
// midpoint rule): beyond 2 the extrapolation weights (1 + r/2, r/2) amplify the difference of
// the two samples, and their errors, more than twofold.
constexpr float kMaxStepRatio = 2.0f;

// The guard on the extrapolation (kMaxExtrapolationCells, description.h): a tracer may move
// at most that many cells beyond where its start velocity alone would, dt (r/2) |u_n - u_(n-1)|
// <= 0.02 h. A tracer whose velocity changed faster since its last substep (it turns sharply, or
// passes through the unresolved swirl of a vorton) takes a midpoint step instead. The bound keeps
// the extrapolated speed, which the CFL count takes, within 4% of the speed the CFL budget allows
// per substep (cfl 0.5: half a cell), so the extrapolation's overshoot no longer adds substeps:
// over five campfire seeds at 2,000 vortons, 1.04 substeps per frame against 1.21 without the
// guard and 1.01 under the midpoint rule (0.05 cells gave 1.06, 0.1 the guard-free 1.21). In a
// smooth flow u_n - u_(n-1) = O(dt), so as dt falls every tracer extrapolates and the scheme
// keeps its second order.

// The tracers' mover for a substep of dt seconds: the vortons' one, or under Adams-Bashforth 2
// the midpoint rule for tracers without a last velocity (or whose velocity jumped) and the
// extrapolation for the rest. Records dt as the tracers' last step.
Mover tracerMover(State& s, Mover m, float dt, float cellReach) {
    const float last = s.tracerLastDt;
    s.tracerLastDt = dt;
    m.extrapolate = false;
    if (s.desc.solver.tracerAdvection != TracerAdvection::AdamsBashforth2) return m;
    m.midpoint = true;
    m.reach = cellReach;
    const float r = last > 0.0f ? dt / last : INFINITY;
    if (r <= kMaxStepRatio) {
        m.extrapolate = true;
        m.now = 1.0f + 0.5f * r;
        m.previous = 0.5f * r;
        const float jump = s.velocityGrid.empty() ? INFINITY
                                                  : kMaxExtrapolationCells * s.velocityGrid.shape().spacing.x / (dt * m.previous);
        m.jump2 = jump * jump;
    }
    return m;
}

// Squared speed, with a non-finite one counted as zero: such a particle is removed by the kill
// stage and must not drive the substep count.
inline float speed2(Vec3 u) {
    const float q = lengthSquared(u);
    return q < 3.0e38f ? q : 0.0f;
}

auto fastest = [](float a, float b) { return std::max(a, b); };

// Moves tracer p with start velocity u0 and move velocity u, keeping it out of the bodies;
// returns its squared speed.
struct TracerPlacer {
    std::span<const BodyState> bodies;
    Vec3* position;
    Vec3* velocity;
    float* age;

    float operator()(const Mover& m, std::size_t p, Vec3 u0, Vec3 u) const {
        Vec3 x = position[p] + u * m.dt;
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
        return speed2(u);
    }
};

// The Adams-Bashforth batch of the advection when every one of its K tracers extrapolates and
// no body is in the scene: the move is then the same expression on every float of the batch's
// positions, so it runs on them as flat arrays of 3K floats (vector code), where the tracer by
// tracer loop works on one Vec3 at a time. At 1,000 vortons and 50,000 tracers the advect
// stage took 263-278 us before and 202-212 after (2 threads, three alternating
// runs); the guard's test and the squared speeds 8 at a time (below) took it to 193-198 us.

// Mover::extrapolates for every tracer of the batch (m.extrapolate is known to be set), on the
// batch's flat floats 8 tracers at a time.
template <std::size_t K>
bool allExtrapolate(const Mover& m, const Vec3 (&u0)[K], const Vec3* uPrev, const float* age) {
    static_assert(sizeof(Vec3) == 3 * sizeof(float), "Vec3 arrays are read as flat floats");
    static_assert(K % 8 == 0);
    const float* in = &u0[0].x;
    const float* prev = &uPrev[0].x;
    float d[3 * K];
    for (std::size_t i = 0; i < 3 * K; ++i) d[i] = in[i] - prev[i];
    const lanes8::F8 zero{}, jump2 = zero + m.jump2;
    lanes8::I8 ok = (zero == zero);
    for (std::size_t l = 0; l < K; l += 8) {
        lanes8::F8 d2;
        lanes8::lengthSquaredXyz(d + 3 * l, d2);
        ok &= (lanes8::load(age + l) > zero) & (d2 <= jump2);
    }
    return lanes8::allOf(ok);
}

// The batch's squared speeds go into the running maximum top8, lane by lane (the chunk's
// maximum is the largest lane at its end).
template <std::size_t K>
void extrapolateBatch(const Mover& m, const Vec3 (&u0)[K], Vec3* position, Vec3* velocity, float* age,
                      lanes8::F8& top8) {
    static_assert(sizeof(Vec3) == 3 * sizeof(float), "Vec3 arrays are read as flat floats");
    const float* __restrict in = &u0[0].x;
    float* __restrict x = &position[0].x;
    float* __restrict uPrev = &velocity[0].x;
    float u[3 * K];
    for (std::size_t i = 0; i < 3 * K; ++i) {
        // The same expressions as Mover::tracerVelocity and TracerPlacer. Written in this
        // order, GCC fuses the same products into FMAs as in the scalar path (x86-64-v3), so
        // both paths give the same floats: the dumps are byte-identical with and without it.
        const float back = uPrev[i] * m.previous;
        u[i] = in[i] * m.now - back;
        x[i] = x[i] + u[i] * m.dt;
        uPrev[i] = in[i];
    }
    const lanes8::F8 zero{}, huge = zero + 3.0e38f, dt8 = zero + m.dt;
    static_assert(K % 8 == 0);
    for (std::size_t l = 0; l < K; l += 8) lanes8::store(age + l, lanes8::load(age + l) + dt8);  // (GCC left it scalar)
    for (std::size_t l = 0; l < K; l += 8) {  // speed2()
        lanes8::F8 q;
        lanes8::lengthSquaredXyz(u + 3 * l, q);
        q = q < huge ? q : zero;
        top8 = top8 < q ? q : top8;
    }
}

}  // namespace

void advectStage(State& s, float dt) {
    const UniformGrid<Vec3>& grid = s.velocityGrid;
    const bool haveGrid = !grid.empty();
    if (haveGrid) s.velocitySampler.assign(grid);
    const bool midpoint = s.desc.solver.advection == AdvectionScheme::Midpoint;
    const bool partial = haveGrid && !s.velocityComplete;
    const float cellReach = partial ? 0.99f * grid.shape().spacing.x / (0.5f * dt) : INFINITY;
    Mover mover{s.velocitySampler.view(), haveGrid, midpoint, dt, s.windAt(s.time), s.windAt(s.time + 0.5 * dt),
                midpoint ? cellReach : INFINITY, false, 1.0f, 0.0f, 0.0f};
    Mover forTracers = tracerMover(s, mover, dt, cellReach);
    tbb::enumerable_thread_specific<std::vector<std::uint32_t>> deferredVortons, deferredTracers;

    Vortons& v = s.vortons;
    auto moveVorton = [&v](const Mover& m, std::size_t p) {
        const Vec3 u = m.moveVelocity(v.position[p], v.velocity[p]);
        v.position[p] = v.position[p] + u * m.dt;
        v.age[p] += m.dt;
        return speed2(u);
    };
    float vortonMax2 = 0.0f;
    auto moveVortons = [&] {
        vortonMax2 = parallelReduce(v.size(), 0.0f, [&](std::size_t b, std::size_t e) {
            const Mover m = mover;
            float top = 0.0f;
            for (std::size_t p = b; p < e; ++p) {
                if (!m.covered(v.velocity[p])) {
                    deferredVortons.local().push_back(std::uint32_t(p));
                    continue;
                }
                top = std::max(top, moveVorton(m, p));
            }
            return top;
        }, fastest, kCheapVortonGrain);
    };

    Tracers& t = s.tracers;
    const std::vector<BodyState>& bodies = s.bodies;
    Vec3* position = t.position.data();
    Vec3* velocity = t.velocity.data();
    float* age = t.age.data();
    const TracerPlacer placeTracer{bodies, position, velocity, age};
    // Tracers go in batches: first every start velocity of the batch, then every midpoint
    // sample, each followed by its tracer's move. The start samples are independent, so the
    // processor overlaps several (each is a chain of dependent loads and interpolations);
    // tracer by tracer, the midpoint sample waits for the start sample. 1.5x faster per tracer
    // in a micro-benchmark. Under Adams-Bashforth 2 the second phase reads each tracer's stored
    // velocity instead of a second sample (except for tracers in their first substep).
    // The loop's pointers are copies local to the chunk (placeTracer holds its own), and the
    // loop over a batch makes no call: tracers to defer are marked in a bit mask and listed
    // after it, and the batch's squared speeds are kept in an array and reduced after it (a
    // batch that extrapolates whole folds them into an 8-lane maximum instead). A call in the
    // loop, even one never taken, made the compiler keep its constants and the running maximum
    // on the stack (every x86-64 vector register is caller-saved).
    float tracerMax2 = 0.0f;
    auto moveTracers = [&] {
        tracerMax2 = parallelReduce(t.size(), 0.0f, [&](std::size_t b, std::size_t e) {
            const Mover m = forTracers;
            const TracerPlacer place = placeTracer;
            const Vec3* const x0 = position;
            const Vec3* const uPrev = velocity;
            const float* const a0 = age;
            // One group of the sampler's (PaddedSampler::View::kGroup, 32 tracers), whose cells
            // are all found before the first is sampled (batches of 16 took 1.07x as long).
            constexpr std::size_t kBatch = PaddedVec3Sampler::View::kGroup;
            static_assert(kBatch % GridCells::kRun == 0 && kBatch <= 32, "a batch's deferred tracers are bits of a 32-bit mask");
            // The batch's start velocities, and one float beyond them: each is stored as its padded
            // sample (16 bytes, one store), whose fourth float the next tracer's overwrites.
            struct {
                Vec3 v[kBatch];
                float spare;
            } starts;
            static_assert(sizeof(starts) == (3 * kBatch + 1) * sizeof(float), "the spare float ends the starts");
            Vec3 (&u0)[kBatch] = starts.v;
            typedef PaddedVec3Sampler::Lane Lane;
            const Lane wind4 = {m.wind0.x, m.wind0.y, m.wind0.z, 0.0f};
            float speed2s[kBatch];
            float top = 0.0f;
            lanes8::F8 top8{};
            for (std::size_t b0 = b; b0 < e; b0 += kBatch) {
                const std::size_t n = std::min(kBatch, e - b0);
                if (m.haveGrid && n == kBatch)
                    m.grid.sampleRunsPadded(x0 + b0, kBatch, [&](std::size_t l, const Lane& u) {
                        const Lane w = u + wind4;
                        std::memcpy(static_cast<void*>(&u0[l]), &w, sizeof w);
                    });
                else
                    for (std::size_t l = 0; l < n; ++l) u0[l] = m.field(x0[b0 + l], m.wind0);
                if (n == kBatch && m.extrapolate && place.bodies.empty() && allExtrapolate(m, u0, uPrev + b0, a0 + b0)) {
                    extrapolateBatch(m, u0, place.position + b0, place.velocity + b0, place.age + b0, top8);
                    continue;
                }
                std::uint32_t late = 0;  // bit l: tracer b0 + l is deferred
                for (std::size_t l = 0; l < n; ++l) {
                    const std::size_t p = b0 + l;
                    const float a = a0[p];
                    if (!m.tracerCovered(u0[l], uPrev[p], a)) [[unlikely]] {
                        late |= 1u << l;
                        speed2s[l] = 0.0f;
                        continue;
                    }
                    speed2s[l] = place(m, p, u0[l], m.tracerVelocity(x0[p], u0[l], uPrev[p], a));
                }
                for (std::size_t l = 0; l < n; ++l) top = std::max(top, speed2s[l]);
                if (late) [[unlikely]] {
                    std::vector<std::uint32_t>& list = deferredTracers.local();
                    for (std::size_t l = 0; l < n; ++l)
                        if (late >> l & 1u) list.push_back(std::uint32_t(b0 + l));
                }
            }
            for (int l = 0; l < 8; ++l) top = std::max(top, top8[l]);
            return top;
        }, fastest);
    };
    // The two populations move at once: at 1,000 vortons the vortons' pass is one chunk, which
    // the other thread spends on tracers.
    parallelInvoke(moveVortons, moveTracers);

    // Particles whose midpoint may lie outside the computed points: complete the grid, then
    // move them exactly as the first pass would have with the whole grid.
    auto gather = [](tbb::enumerable_thread_specific<std::vector<std::uint32_t>>& lists) {
        std::vector<std::uint32_t> all;
        for (auto& l : lists) all.insert(all.end(), l.begin(), l.end());
        return all;
    };
    const std::vector<std::uint32_t> lateV = gather(deferredVortons), lateT = gather(deferredTracers);
    s.diag.farMidpoints += lateV.size() + lateT.size();
    if (!lateV.empty() || !lateT.empty()) {
        s.completeVelocityGrid();
        s.velocitySampler.assign(grid);
        mover.grid = forTracers.grid = s.velocitySampler.view();
        mover.reach = forTracers.reach = INFINITY;
        auto late = [&](const std::vector<std::uint32_t>& list, const Mover& with, auto&& move) {
            return parallelReduce(list.size(), 0.0f, [&](std::size_t b, std::size_t e) {
                const Mover m = with;
                float top = 0.0f;
                for (std::size_t i = b; i < e; ++i) top = std::max(top, move(m, list[i]));
                return top;
            }, fastest);
        };
        vortonMax2 = std::max(vortonMax2, late(lateV, mover, moveVorton));
        tracerMax2 = std::max(tracerMax2, late(lateT, forTracers, [&](const Mover& m, std::size_t p) {
            const Vec3 u0 = m.field(position[p], m.wind0);
            return placeTracer(m, p, u0, m.tracerVelocity(position[p], u0, velocity[p], age[p]));
        }));
    }
    s.maxSpeed = std::sqrt(std::max(vortonMax2, tracerMax2));
    s.positionsChanged();
}

}  // namespace pyro::sim
