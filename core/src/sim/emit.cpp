// Emit stage and initial shapes: new vortons and tracers from emitters (rates per second with
// fractional carry-over) and from the description's initial shapes.
#include <algorithm>
#include <cmath>
#include <string>

#include "pyrograph/core/parallel.h"
#include "sim/random.h"
#include "sim/state.h"

namespace pyro::sim {
namespace {

constexpr float kPi = 3.14159265358979f;

struct NewVorton {
    Vec3 position, vorticity;
    float radius, volume, temperature, fuel, flame, smoke;
};

float oxygenOf(const State& s, float fuel, float flame, float smoke) {
    return s.desc.combustion.ambientOxygen * std::max(0.0f, 1.0f - fuel - flame - smoke);
}

// Vorton i (a slot that exists) becomes n.
void setVorton(State& s, std::size_t i, const NewVorton& n) {
    Vortons& v = s.vortons;
    v.position[i] = n.position;
    v.vorticity[i] = n.vorticity;
    v.velocity[i] = Vec3{};
    v.radius[i] = n.radius;
    v.volume[i] = n.volume;
    v.temperature[i] = std::max(n.temperature, kMinTemperature);
    v.fuel[i] = n.fuel;
    v.flame[i] = n.flame;
    v.smoke[i] = n.smoke;
    v.oxygen[i] = oxygenOf(s, n.fuel, n.flame, n.smoke);
    v.age[i] = 0.0f;
}

// Tracer i (a slot that exists) becomes a new tracer at p.
void setTracer(State& s, std::size_t i, Vec3 p, Vec3 vel, float temperature, float fuel, float flame, float smoke,
               float size) {
    Tracers& t = s.tracers;
    const float T = std::max(temperature, kMinTemperature);
    t.position[i] = p;
    t.velocity[i] = vel;
    t.density[i] = s.desc.fluid.ambientDensity * s.desc.fluid.ambientTemperature / T;
    t.temperature[i] = T;
    t.fuel[i] = fuel;
    t.flame[i] = flame;
    t.smoke[i] = smoke;
    t.age[i] = 0.0f;
    t.radius[i] = size;
}

// How many of `wanted` new particles fit under the cap `max` with `size` there already; when
// not all do, a warning names the cap.
std::size_t room(State& s, std::size_t size, std::size_t max, std::uint64_t wanted, const char* cap, const char* what) {
    const std::size_t free = size < max ? max - size : 0;
    if (wanted <= free) return std::size_t(wanted);
    s.warn(std::string(cap) + " (" + std::to_string(max) + ") reached: " + what + " emission stopped");
    return free;
}

bool pushVorton(State& s, const NewVorton& n) {
    if (room(s, s.vortons.size(), s.desc.solver.maxVortons, 1, "maxVortons", "vorton") == 0) return false;
    s.vortons.resize(s.vortons.size() + 1);
    setVorton(s, s.vortons.size() - 1, n);
    return true;
}

bool pushTracer(State& s, Vec3 p, Vec3 vel, float temperature, float fuel, float flame, float smoke, float size) {
    if (room(s, s.tracers.size(), s.desc.solver.maxTracers, 1, "maxTracers", "tracer") == 0) return false;
    s.tracers.resize(s.tracers.size() + 1);
    setTracer(s, s.tracers.size() - 1, p, vel, temperature, fuel, flame, smoke, size);
    return true;
}

// Particles per chunk of the emission loops: each draws and places one in about 0.1-0.2 us.
constexpr std::size_t kEmitGrain = 256;

// Emits `wanted` particles into `particles` (the vortons or the tracers), at most up to the cap
// `max`: particle k draws its numbers from serial s.emitted + k alone, in random stream
// `stream`, so make(rng, slot) fills the new slots in parallel. The serials spent are those of
// emitting one by one, which stops at the first particle over the cap after drawing it.
template <class P, class Make>
void emitInto(State& s, P& particles, std::size_t max, std::uint64_t wanted, const char* cap, const char* what,
              std::uint64_t stream, Make&& make) {
    const std::uint64_t serial = s.emitted;
    const std::size_t kept = room(s, particles.size(), max, wanted, cap, what);
    s.emitted += kept < wanted ? kept + 1 : wanted;
    const std::size_t first = particles.size();
    particles.resize(first + kept);
    const std::uint64_t seed = s.desc.solver.seed;
    parallelFor(kept, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) {
            CounterRng r(seed, serial + k, stream);
            make(r, first + k);
        }
    }, kEmitGrain);
}

// A uniformly distributed point of the emitter's region, relative to its centre.
Vec3 pointInEmitter(const EmitterDesc& e, CounterRng& r) {
    switch (e.shape) {
        case EmitterShape::Sphere: return r.inBall(e.halfExtents.x);
        case EmitterShape::Box:
            return {e.halfExtents.x * r.symmetric(), e.halfExtents.y * r.symmetric(), e.halfExtents.z * r.symmetric()};
        case EmitterShape::Disc: {
            Vec3 e1, e2;
            basisAround(normalized(e.normal), e1, e2);
            const float rad = e.halfExtents.x * std::sqrt(r.uniform());
            const float phi = 2.0f * kPi * r.uniform();
            return e1 * (rad * std::cos(phi)) + e2 * (rad * std::sin(phi));
        }
    }
    return {};
}

// Radius of the emitter's cross-section seen by a flow along `dir`.
float crossRadius(const EmitterDesc& e, Vec3 dir) {
    if (e.shape != EmitterShape::Box) return std::max(e.halfExtents.x, 1e-6f);
    const Vec3 a{std::fabs(dir.x), std::fabs(dir.y), std::fabs(dir.z)};
    // Mean half-extent across the flow, weighted by how much each axis is perpendicular to it.
    const float wx = 1.0f - a.x * a.x, wy = 1.0f - a.y * a.y, wz = 1.0f - a.z * a.z;
    const float w = wx + wy + wz;
    const float r = w > 0.0f ? (wx * e.halfExtents.x + wy * e.halfExtents.y + wz * e.halfExtents.z) / w
                             : e.halfExtents.x;
    return std::max(r, 1e-6f);
}

}  // namespace

void emitStage(State& s, float dt) {
    for (std::size_t i = 0; i < s.desc.emitters.size(); ++i) {
        const EmitterDesc& e = s.desc.emitters[i];
        EmitterState& st = s.emitters[i];
        const double t = s.time;
        const bool active = t + 1e-9 >= double(e.startTime) &&
                            (e.duration < 0.0f || t < double(e.startTime) + double(e.duration) - 1e-9);
        if (!active) continue;
        st.vortonCarry += double(e.vortonRate) * dt;
        st.tracerCarry += double(e.tracerRate) * dt;
        const auto nv = std::uint64_t(std::floor(st.vortonCarry));
        const auto nt = std::uint64_t(std::floor(st.tracerCarry));
        st.vortonCarry -= double(nv);
        st.tracerCarry -= double(nt);
        const float speed = length(e.velocity);
        const Vec3 dir = speed > 0.0f ? e.velocity / speed : Vec3{};
        const float rc = crossRadius(e, dir);
        const float sigma = e.vortonRadius;
        emitInto(s, s.vortons, s.desc.solver.maxVortons, nv, "maxVortons", "vorton", 1,
                 [&](CounterRng& r, std::size_t slot) {
                     const Vec3 off = pointInEmitter(e, r);
                     // The emitter's outflow becomes the azimuthal vorticity of a jet with that plug
                     // speed: omega = 2 (v x r_perp) / R^2, whose circulation across the jet radius is |v|.
                     const Vec3 v = e.velocity + r.unitVector() * (e.jitter * speed * r.uniform());
                     const Vec3 rPerp = off - dir * dot(off, dir);
                     Vec3 omega = cross(v, rPerp) * (2.0f / (rc * rc));
                     omega += r.unitVector() * e.vorticity;
                     setVorton(s, slot, {e.center + off, omega, sigma, 8.0f * sigma * sigma * sigma, e.temperature,
                                         e.fuel, e.flame, e.smoke});
                 });
        emitInto(s, s.tracers, s.desc.solver.maxTracers, nt, "maxTracers", "tracer", 2,
                 [&](CounterRng& r, std::size_t slot) {
                     const Vec3 off = pointInEmitter(e, r);
                     const Vec3 v = e.velocity + r.unitVector() * (e.jitter * speed * r.uniform());
                     setTracer(s, slot, e.center + off, v, e.temperature, e.fuel, e.flame, e.smoke, 0.5f * sigma);
                 });
    }
    s.positionsChanged();
}

void applyInitialShapes(State& s) {
    const std::uint64_t seed = s.desc.solver.seed;
    for (const InitialShapeDesc& sh : s.desc.initialShapes) {
        const Vec3 axis = normalized(sh.axis);
        Vec3 e1, e2;
        basisAround(axis, e1, e2);
        const std::uint32_t n = std::max<std::uint32_t>(sh.vortons, 0);
        const float T = sh.temperature;
        const float sigma = sh.thickness;
        switch (sh.kind) {
            case InitialShapeKind::VortexRing: {
                if (n == 0) break;
                const float seg = 2.0f * kPi * sh.radius / float(n);
                const float vol = kPi * sigma * sigma * seg;
                for (std::uint32_t k = 0; k < n; ++k) {
                    const float a = 2.0f * kPi * (float(k) + 0.5f) / float(n);
                    const Vec3 radial = e1 * std::cos(a) + e2 * std::sin(a);
                    const Vec3 tangent = cross(axis, radial);
                    const Vec3 omega = tangent * (sh.strength * seg / vol);
                    if (!pushVorton(s, {sh.center + radial * sh.radius, omega, sigma, vol, T, sh.fuel, 0, 0})) break;
                }
                for (std::uint32_t k = 0; k < sh.tracers; ++k) {
                    CounterRng r(seed, s.emitted++, 3);
                    const float a = 2.0f * kPi * r.uniform();
                    const Vec3 radial = e1 * std::cos(a) + e2 * std::sin(a);
                    const float rr = 2.0f * sigma * std::sqrt(r.uniform()), b = 2.0f * kPi * r.uniform();
                    const Vec3 p = sh.center + radial * (sh.radius + rr * std::cos(b)) + axis * (rr * std::sin(b));
                    if (!pushTracer(s, p, {}, T, sh.fuel, 0, 0, 0.5f * sigma)) break;
                }
                break;
            }
            case InitialShapeKind::VortexTube: {
                if (n == 0) break;
                const float seg = 2.0f * sh.radius / float(n);
                const float vol = kPi * sigma * sigma * seg;
                for (std::uint32_t k = 0; k < n; ++k) {
                    const Vec3 p = sh.center + axis * (-sh.radius + seg * (float(k) + 0.5f));
                    if (!pushVorton(s, {p, axis * (sh.strength / (kPi * sigma * sigma)), sigma, vol, T, sh.fuel, 0, 0}))
                        break;
                }
                for (std::uint32_t k = 0; k < sh.tracers; ++k) {
                    CounterRng r(seed, s.emitted++, 4);
                    const float rr = 2.0f * sigma * std::sqrt(r.uniform()), b = 2.0f * kPi * r.uniform();
                    const Vec3 p = sh.center + axis * (sh.radius * r.symmetric()) + e1 * (rr * std::cos(b)) +
                                   e2 * (rr * std::sin(b));
                    if (!pushTracer(s, p, {}, T, sh.fuel, 0, 0, 0.5f * sigma)) break;
                }
                break;
            }
            case InitialShapeKind::Noise: {
                if (n == 0) break;
                const float vol = 4.0f / 3.0f * kPi * sh.radius * sh.radius * sh.radius / float(n);
                const float rad = std::cbrt(vol);
                for (std::uint32_t k = 0; k < n; ++k) {
                    CounterRng r(seed, s.emitted++, 5);
                    const Vec3 p = sh.center + r.inBall(sh.radius);
                    if (!pushVorton(s, {p, r.unitVector() * sh.strength, rad, vol, T, sh.fuel, 0, 0})) break;
                }
                for (std::uint32_t k = 0; k < sh.tracers; ++k) {
                    CounterRng r(seed, s.emitted++, 6);
                    if (!pushTracer(s, sh.center + r.inBall(sh.radius), {}, T, sh.fuel, 0, 0, 0.5f * rad)) break;
                }
                break;
            }
            case InitialShapeKind::HotBall:
            case InitialShapeKind::HeavyBall: {
                if (n == 0) break;
                // A cubic lattice clipped to the ball, spaced so it holds about n vortons.
                const float R = sh.radius;
                const float h = std::cbrt(4.0f / 3.0f * kPi * R * R * R / float(n));
                const int m = int(std::ceil(R / h));
                const float temperature = T;  // hot: above ambient; heavy: below it
                for (int k = -m; k <= m; ++k)
                    for (int j = -m; j <= m; ++j)
                        for (int i = -m; i <= m; ++i) {
                            const Vec3 off{h * (float(i)), h * float(j), h * float(k)};
                            if (lengthSquared(off) > R * R) continue;
                            if (!pushVorton(s, {sh.center + off, Vec3{}, h, h * h * h, temperature, sh.fuel, 0, 0}))
                                goto ballDone;
                        }
            ballDone:
                for (std::uint32_t k = 0; k < sh.tracers; ++k) {
                    CounterRng r(seed, s.emitted++, 8);
                    if (!pushTracer(s, sh.center + r.inBall(R), {}, temperature, sh.fuel, 0, 0, 0.5f * h)) break;
                }
                break;
            }
        }
    }
    s.positionsChanged();
}

}  // namespace pyro::sim
