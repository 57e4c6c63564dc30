// Forces stage: the vorticity body forces make. For an incompressible fluid with a body force f
// per unit mass, the vorticity equation gains d omega/dt = curl f (the gradient part of f is
// held by pressure and moves nothing), so each vorton's vorticity grows by dt * curl f at its
// position, with the curl in closed form from pyrograph/core/forces.h.
#include "pyrograph/core/forces.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "common/lanes_sincos.h"
#include "pyrograph/core/lanes8.h"
#include "pyrograph/core/parallel.h"
#include "sim/random.h"
#include "sim/state.h"

namespace pyro {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

// Perlin's smootherstep t^3 (6t^2 - 15t + 10), t = (x - e0)/(e1 - e0) clamped to [0, 1], and its
// derivative in x. Its first two derivatives vanish at both ends, so an envelope made of it is
// twice differentiable and the curl built from its gradient stays smooth.
void smootherstep(float e0, float e1, float x, float& value, float& slope) {
    const float w = e1 - e0;
    const float t = std::clamp((x - e0) / w, 0.0f, 1.0f);
    value = t * t * t * (t * (6.0f * t - 15.0f) + 10.0f);
    slope = 30.0f * t * t * (1.0f - t) * (1.0f - t) / w;
}

}  // namespace

// ---- Vortex ---------------------------------------------------------------------------------

VortexForceField::VortexForceField(const VortexForceDesc& d)
    : center_(d.center),
      axis_(normalized(d.axis)),
      radius_(d.radius),
      halfHeight_(0.5f * d.height),
      strength_(d.strength) {}

[[gnu::always_inline]] inline void VortexForceField::envelope(float z, float& g, float& dg) const {
    if (halfHeight_ <= 0.0f) {
        g = 1.0f;
        dg = 0.0f;
        return;
    }
    float ease, slope;
    smootherstep(0.5f * halfHeight_, halfHeight_, std::fabs(z), ease, slope);
    g = 1.0f - ease;
    dg = z < 0.0f ? slope : -slope;
}

// Where x lies against the column: its offset across the axis, the profile's falloff there
// (1 in the core, radius^2/rho^2 outside) and the height envelope g with its slope.
[[gnu::always_inline]] inline VortexForceField::Local VortexForceField::local(Vec3 x) const {
    Local l;
    const Vec3 d = x - center_;
    const float z = dot(d, axis_);
    l.r = d - axis_ * z;
    const float rho2 = lengthSquared(l.r);
    l.core = rho2 <= radius_ * radius_;
    l.falloff = l.core ? 1.0f : radius_ * radius_ / rho2;
    envelope(z, l.g, l.dg);
    return l;
}

Vec3 VortexForceField::force(Vec3 x) const {
    const Local l = local(x);
    return cross(axis_, l.r) * (l.g * strength_ * l.falloff);
}

Vec3 VortexForceField::curl(Vec3 x) const {
    // curl(g F) = g curl F + grad g x F, with grad g = g'(z) axis and axis x (axis x r) = -r.
    const Local l = local(x);
    Vec3 c = l.r * (-l.dg * strength_ * l.falloff);
    if (l.core) c += axis_ * (2.0f * l.g * strength_);
    return c;
}

// ---- Turbulence -----------------------------------------------------------------------------

TurbulenceField::TurbulenceField(const TurbulenceDesc& d, std::uint64_t salt)
    : center_(d.center),
      radius_(d.radius),
      gain_(d.amplitude * std::sqrt(2.0f / float(kTurbulenceModes))),
      speed_(d.speed) {
    sim::CounterRng rng(d.seed, salt);
    const float k = float(kTwoPi) / d.scale;
    for (int m = 0; m < kTurbulenceModes; ++m) {
        // A direction uniform on the sphere, and a direction uniform in the plane across it.
        const Vec3 n = rng.unitVector();
        Vec3 e1, e2;
        basisAround(n, e1, e2);
        const float psi = float(kTwoPi) * rng.uniform();
        const Vec3 kv = n * k;
        const Vec3 a = normalized(e1 * std::cos(psi) + e2 * std::sin(psi));
        const Vec3 kxa = cross(kv, a);
        kx_[m] = kv.x, ky_[m] = kv.y, kz_[m] = kv.z;
        ax_[m] = a.x, ay_[m] = a.y, az_[m] = a.z;
        cx_[m] = kxa.x, cy_[m] = kxa.y, cz_[m] = kxa.z;
        phase_[m] = float(kTwoPi) * rng.uniform();
        rate_[m] = 0.5f + rng.uniform();  // a frequency of its own, so the pattern never repeats
    }
}

namespace {

using lanes8::F8;

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // always inlined: no call passes a vector (lanes8.h)
// The sum of the lanes: halves, quarters, then the last pair (three adds, three shuffles).
[[gnu::always_inline]] inline float sum(F8 v) {
    typedef float F4 __attribute__((vector_size(16)));
    F4 a = __builtin_shufflevector(v, v, 0, 1, 2, 3) + __builtin_shufflevector(v, v, 4, 5, 6, 7);
    a += __builtin_shufflevector(a, a, 2, 3, 0, 1);
    a += __builtin_shufflevector(a, a, 1, 0, 3, 2);
    return a[0];
}
#pragma GCC diagnostic pop

}  // namespace

// sin and cos of the eight waves' phases k_m . d + phase_m, one lane each. Inline, as is the
// envelope: used in this file only, and a call (the library is position-independent, so GCC
// would not inline them by itself) passes the vectors through memory.
[[gnu::always_inline]] inline void TurbulenceField::waves(const TurbulenceField& F, const float* phase, Vec3 d, F8& sine, F8& cosine) {
    const F8 th = lanes8::load(F.kx_) * d.x + lanes8::load(F.ky_) * d.y + lanes8::load(F.kz_) * d.z + lanes8::load(phase);
    lanes8::sinCos(th, sine, cosine);
}

TurbulenceField::Instant TurbulenceField::at(double t) const {
    Instant i;
    i.field_ = this;
    for (int m = 0; m < kTurbulenceModes; ++m) {
        // Reduced in double, so the pattern keeps its precision after hours of simulated time.
        const double shift = std::fmod(kTwoPi * double(speed_) * double(rate_[m]) * t, kTwoPi);
        i.phase_[m] = float(double(phase_[m]) - shift);
    }
    return i;
}

[[gnu::always_inline]] inline void TurbulenceField::envelope(Vec3 x, float& g, Vec3& grad) const {
    if (radius_ <= 0.0f) {
        g = 1.0f;
        grad = {};
        return;
    }
    const Vec3 d = x - center_;
    const float dist = length(d);
    float ease, slope;
    smootherstep(0.5f * radius_, radius_, dist, ease, slope);
    g = 1.0f - ease;
    grad = dist > 0.0f ? d * (-slope / dist) : Vec3{};
}

Vec3 TurbulenceField::Instant::force(Vec3 x) const {
    const TurbulenceField& F = *field_;
    float g;
    Vec3 grad;
    F.envelope(x, g, grad);
    if (g == 0.0f) return {};
    F8 sn, cs;
    waves(F, phase_, x - F.center_, sn, cs);
    const Vec3 f{sum(lanes8::load(F.ax_) * sn), sum(lanes8::load(F.ay_) * sn), sum(lanes8::load(F.az_) * sn)};
    return f * (F.gain_ * g);
}

Vec3 TurbulenceField::Instant::curl(Vec3 x) const {
    // curl(g F) = g curl F + grad g x F; curl of a_m sin(k_m . x + ...) is (k_m x a_m) cos(...).
    // The eight waves are the eight lanes of one vector (waves()).
    const TurbulenceField& F = *field_;
    float g;
    Vec3 grad;
    F.envelope(x, g, grad);
    if (g == 0.0f && lengthSquared(grad) == 0.0f) return {};
    F8 sn, cs;
    waves(F, phase_, x - F.center_, sn, cs);
    const Vec3 f{sum(lanes8::load(F.ax_) * sn), sum(lanes8::load(F.ay_) * sn), sum(lanes8::load(F.az_) * sn)};
    const Vec3 c{sum(lanes8::load(F.cx_) * cs), sum(lanes8::load(F.cy_) * cs), sum(lanes8::load(F.cz_) * cs)};
    return (c * g + cross(grad, f)) * F.gain_;
}

// ---- Stage ----------------------------------------------------------------------------------

namespace sim {

void forcesStage(State& s, float dt) {
    Vortons& v = s.vortons;
    const std::size_t n = v.size();
    const SimulationDesc& d = s.desc;
    if (n == 0 || (d.vortexForces.empty() && d.turbulences.empty())) return;
    std::vector<VortexForceField> vortices;
    for (const VortexForceDesc& f : d.vortexForces) vortices.emplace_back(f);
    std::vector<TurbulenceField> stirs;
    for (std::size_t i = 0; i < d.turbulences.size(); ++i)
        stirs.emplace_back(d.turbulences[i], d.solver.seed * 0x9E3779B97F4A7C15ull + i);
    std::vector<TurbulenceField::Instant> now;  // the curl at the middle of the substep
    for (const TurbulenceField& f : stirs) now.push_back(f.at(s.time + 0.5 * double(dt)));
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const Vec3 x = v.position[p];
            Vec3 c;
            for (const VortexForceField& f : vortices) c += f.curl(x);
            for (const TurbulenceField::Instant& f : now) c += f.curl(x);
            const Vec3 w = v.vorticity[p] + c * dt;
            if (isFinite(w)) v.vorticity[p] = w;
        }
    }, kVortonGrain);
}

}  // namespace sim
}  // namespace pyro
