// Stage names, the default pipeline, and validation of a SimulationDesc.
#include "pyrograph/core/description.h"

#include <charconv>
#include <cmath>
#include <string>

#include "pyrograph/core/errors.h"

namespace pyro {

const char* stageName(StageId id) {
    switch (id) {
        case StageId::Emit: return "emit";
        case StageId::Velocity: return "velocity";
        case StageId::Stretch: return "stretch";
        case StageId::Diffuse: return "diffuse";
        case StageId::Buoyancy: return "buoyancy";
        case StageId::Forces: return "forces";
        case StageId::Combust: return "combust";
        case StageId::FlameToSmoke: return "flameToSmoke";
        case StageId::Heat: return "heat";
        case StageId::Bodies: return "bodies";
        case StageId::Advect: return "advect";
        case StageId::Kill: return "kill";
        case StageId::TracerTransfer: return "tracerTransfer";
        case StageId::Count: break;
    }
    return "unknown";
}

std::vector<StageId> defaultStages() {
    std::vector<StageId> s;
    for (int i = 0; i < kStageCount; ++i) s.push_back(StageId(i));
    return s;
}

namespace {

[[noreturn]] void refuse(const std::string& field, const std::string& problem) {
    throw InvalidDescriptionError(field, problem);
}

// The shortest text that reads back as v ("1", "100000", "0.0001").
std::string num(float v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

void finite(const std::string& f, float v) {
    if (!std::isfinite(v)) refuse(f, "must be a finite number");
}
void finite(const std::string& f, Vec3 v) {
    if (!isFinite(v)) refuse(f, "must have finite components");
}
void range(const std::string& f, float v, float lo, float hi) {
    finite(f, v);
    if (v < lo || v > hi) refuse(f, "must lie in [" + num(lo) + ", " + num(hi) + "], got " + num(v));
}
void positive(const std::string& f, float v, float hi = 1e9f) {
    finite(f, v);
    if (!(v > 0.0f) || v > hi) refuse(f, "must be positive and at most " + num(hi) + ", got " + num(v));
}
// A point of the scene: finite and within kMaxCoordinate of the origin on each axis, so that
// float positions keep centimetres and the bake's voxel indices (at its smallest voxel,
// 0.1 mm) fit in 32 bits.
constexpr float kMaxCoordinate = 1.0e5f;  // m
void position(const std::string& f, Vec3 v) {
    finite(f, v);
    if (std::fabs(v.x) > kMaxCoordinate || std::fabs(v.y) > kMaxCoordinate || std::fabs(v.z) > kMaxCoordinate)
        refuse(f, "must lie within 100000 m of the origin on each axis");
}
void nonZero(const std::string& f, Vec3 v) {
    finite(f, v);
    if (!usableDirection(v)) refuse(f, "is too short to give a direction (its length must exceed 1e-10)");
}
void fractions(const std::string& prefix, float fuel, float flame, float smoke) {
    range(prefix + ".fuel", fuel, 0.0f, 1.0f);
    range(prefix + ".flame", flame, 0.0f, 1.0f);
    range(prefix + ".smoke", smoke, 0.0f, 1.0f);
    if (double(fuel) + double(flame) + double(smoke) > 1.0 + 1e-6)
        refuse(prefix + ".fuel", "fuel + flame + smoke must not exceed 1");
}

constexpr float kMaxTemperature = 1.0e5f;  // K
constexpr float kMaxRate = 1.0e7f;         // particles per second

}  // namespace

void validateDescription(const SimulationDesc& d) {
    const SolverSettings& s = d.solver;
    if (int(s.velocityMethod) < 0 || int(s.velocityMethod) > int(VelocityMethod::Poisson))
        refuse("solver.velocityMethod", "unknown method");
    if (int(s.kernel) < 0 || int(s.kernel) > int(KernelKind::TopHat)) refuse("solver.kernel", "unknown kernel");
    if (int(s.advection) < 0 || int(s.advection) > int(AdvectionScheme::Midpoint))
        refuse("solver.advection", "unknown scheme");
    if (int(s.tracerAdvection) < 0 || int(s.tracerAdvection) > int(TracerAdvection::AdamsBashforth2))
        refuse("solver.tracerAdvection", "unknown scheme");
    range("solver.theta", s.theta, 0.0f, 2.0f);
    if (s.gridResolution < 4 || s.gridResolution > 512) refuse("solver.gridResolution", "must lie in [4, 512]");
    if (int(s.gridSizing) < 0 || int(s.gridSizing) > int(GridSizing::PerVorton))
        refuse("solver.gridSizing", "is not a grid sizing");
    if (int(s.gridFill) < 0 || int(s.gridFill) > int(VelocityGridFill::Whole))
        refuse("solver.gridFill", "is not a grid fill");
    if (!(s.gridPointsPerVorton >= 0.01f && s.gridPointsPerVorton <= 1000.0f))
        refuse("solver.gridPointsPerVorton", "must lie in [0.01, 1000]");
    range("solver.viscosity", s.viscosity, 0.0f, 1.0e3f);
    range("solver.subgridConstant", s.subgridConstant, 0.0f, 10.0f);
    range("solver.autoMollify", s.autoMollify, 0.0f, 4.0f);
    positive("solver.timeStep", s.timeStep, 1.0f);
    if (s.substeps < 1 || s.substeps > 1000) refuse("solver.substeps", "must lie in [1, 1000]");
    if (s.maxSubsteps < s.substeps || s.maxSubsteps > 1000)
        refuse("solver.maxSubsteps", "must lie in [substeps, 1000]");
    positive("solver.cfl", s.cfl, 100.0f);
    if (s.maxVortons > 10'000'000u) refuse("solver.maxVortons", "must be at most 10000000");
    if (s.maxTracers > 100'000'000u) refuse("solver.maxTracers", "must be at most 100000000");
    positive("solver.escapeRadius", s.escapeRadius, 1.0e6f);

    const FluidSettings& f = d.fluid;
    range("fluid.ambientTemperature", f.ambientTemperature, 1.0f, kMaxTemperature);
    positive("fluid.ambientDensity", f.ambientDensity, 1.0e5f);
    finite("fluid.gravity", f.gravity);
    if (length(f.gravity) > 1.0e4f) refuse("fluid.gravity", "magnitude must be at most 10000");
    positive("fluid.specificHeat", f.specificHeat, 1.0e8f);
    range("fluid.thermalDiffusivity", f.thermalDiffusivity, 0.0f, 1.0e3f);
    range("fluid.radiativeCooling", f.radiativeCooling, 0.0f, 1.0f);
    range("fluid.buoyancyScale", f.buoyancyScale, -1.0e3f, 1.0e3f);

    const CombustionSettings& c = d.combustion;
    range("combustion.rateFactor", c.rateFactor, 0.0f, 1.0e9f);
    range("combustion.activationTemperature", c.activationTemperature, 0.0f, 1.0e6f);
    range("combustion.heatRelease", c.heatRelease, -1.0e10f, 1.0e10f);
    range("combustion.oxygenPerFuel", c.oxygenPerFuel, 0.0f, 1.0e3f);
    range("combustion.ambientOxygen", c.ambientOxygen, 0.0f, 1.0f);
    if (c.oxygenLimited && !(c.ambientOxygen > 0.0f))
        refuse("combustion.ambientOxygen", "must be positive when burning is oxygen-limited");

    positive("flameToSmoke.smokeTemperature", d.flameToSmoke.smokeTemperature, kMaxTemperature);
    range("flameToSmoke.rateFactor", d.flameToSmoke.rateFactor, 0.0f, 1.0e9f);

    range("lifetime.vortonMaxAge", d.lifetime.vortonMaxAge, 0.0f, 1.0e9f);
    range("lifetime.tracerMaxAge", d.lifetime.tracerMaxAge, 0.0f, 1.0e9f);

    for (std::size_t i = 0; i < d.emitters.size(); ++i) {
        const EmitterDesc& e = d.emitters[i];
        const std::string p = "emitters[" + std::to_string(i) + "]";
        if (int(e.shape) < 0 || int(e.shape) > int(EmitterShape::Disc)) refuse(p + ".shape", "unknown shape");
        position(p + ".center", e.center);
        finite(p + ".halfExtents", e.halfExtents);
        if (e.halfExtents.x < 0 || e.halfExtents.y < 0 || e.halfExtents.z < 0 || length(e.halfExtents) > 1.0e4f)
            refuse(p + ".halfExtents", "must be non-negative and at most 10000");
        if (e.shape == EmitterShape::Disc) nonZero(p + ".normal", e.normal);
        range(p + ".vortonRate", e.vortonRate, 0.0f, kMaxRate);
        range(p + ".tracerRate", e.tracerRate, 0.0f, kMaxRate);
        finite(p + ".velocity", e.velocity);
        if (length(e.velocity) > 1.0e4f) refuse(p + ".velocity", "magnitude must be at most 10000");
        range(p + ".vorticity", e.vorticity, -1.0e5f, 1.0e5f);
        range(p + ".temperature", e.temperature, 1.0f, kMaxTemperature);
        fractions(p, e.fuel, e.flame, e.smoke);
        range(p + ".jitter", e.jitter, 0.0f, 100.0f);
        positive(p + ".vortonRadius", e.vortonRadius, 1.0e3f);
        range(p + ".startTime", e.startTime, 0.0f, 1.0e9f);
        range(p + ".duration", e.duration, -1.0e9f, 1.0e9f);
    }
    for (std::size_t i = 0; i < d.initialShapes.size(); ++i) {
        const InitialShapeDesc& sh = d.initialShapes[i];
        const std::string p = "initialShapes[" + std::to_string(i) + "]";
        if (int(sh.kind) < 0 || int(sh.kind) > int(InitialShapeKind::HeavyBall)) refuse(p + ".kind", "unknown kind");
        position(p + ".center", sh.center);
        nonZero(p + ".axis", sh.axis);
        positive(p + ".radius", sh.radius, 1.0e4f);
        positive(p + ".thickness", sh.thickness, 1.0e4f);
        range(p + ".strength", sh.strength, -1.0e6f, 1.0e6f);
        range(p + ".temperature", sh.temperature, 1.0f, kMaxTemperature);
        range(p + ".fuel", sh.fuel, 0.0f, 1.0f);
        if (sh.vortons > 10'000'000u) refuse(p + ".vortons", "must be at most 10000000");
        if (sh.tracers > 100'000'000u) refuse(p + ".tracers", "must be at most 100000000");
    }
    for (std::size_t i = 0; i < d.bodies.size(); ++i) {
        const SphereBodyDesc& b = d.bodies[i];
        const std::string p = "bodies[" + std::to_string(i) + "]";
        position(p + ".center", b.center);
        finite(p + ".velocity", b.velocity);
        positive(p + ".radius", b.radius, 1.0e4f);
        positive(p + ".density", b.density, 1.0e6f);
        range(p + ".temperature", b.temperature, 1.0f, kMaxTemperature);
        positive(p + ".heatCapacity", b.heatCapacity, 1.0e8f);
        range(p + ".heatTransfer", b.heatTransfer, 0.0f, 1.0e8f);
    }
    for (std::size_t i = 0; i < d.winds.size(); ++i) {
        const WindDesc& w = d.winds[i];
        const std::string p = "winds[" + std::to_string(i) + "]";
        finite(p + ".velocity", w.velocity);
        if (length(w.velocity) > 1.0e4f) refuse(p + ".velocity", "magnitude must be at most 10000");
        range(p + ".gust", w.gust, 0.0f, 1.0e4f);
        range(p + ".gustFrequency", w.gustFrequency, 0.0f, 1.0e3f);
    }
    for (std::size_t i = 0; i < d.vortexForces.size(); ++i) {
        const VortexForceDesc& v = d.vortexForces[i];
        const std::string p = "vortexForces[" + std::to_string(i) + "]";
        position(p + ".center", v.center);
        nonZero(p + ".axis", v.axis);
        positive(p + ".radius", v.radius, 1.0e4f);
        range(p + ".height", v.height, 0.0f, 1.0e4f);
        range(p + ".strength", v.strength, -1.0e4f, 1.0e4f);
    }
    for (std::size_t i = 0; i < d.turbulences.size(); ++i) {
        const TurbulenceDesc& t = d.turbulences[i];
        const std::string p = "turbulences[" + std::to_string(i) + "]";
        position(p + ".center", t.center);
        range(p + ".radius", t.radius, 0.0f, 1.0e4f);
        range(p + ".amplitude", t.amplitude, 0.0f, 1.0e5f);
        range(p + ".scale", t.scale, 1.0e-3f, 1.0e4f);
        range(p + ".speed", t.speed, 0.0f, 1.0e3f);
    }
    bool seen[kStageCount] = {};
    for (std::size_t i = 0; i < d.stages.size(); ++i) {
        const int id = int(d.stages[i]);
        if (id < 0 || id >= kStageCount) refuse("stages[" + std::to_string(i) + "]", "unknown stage");
        if (seen[id])
            refuse("stages[" + std::to_string(i) + "]",
                   std::string("stage '") + stageName(d.stages[i]) + "' is listed twice: each stage runs once a substep");
        seen[id] = true;
    }
}

}  // namespace pyro
