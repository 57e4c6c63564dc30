// The plain description a Simulation is built from: parameters plus the list of stages.
// No Qt, no JSON: a game fills this struct (or loads it from a runtime export through nodes/).
// Units are SI unless noted; temperatures are absolute (K).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pyrograph/core/vec3.h"

namespace pyro {

// ---- Velocity from vorticity -------------------------------------------------------------

enum class VelocityMethod {
    Direct,    // O(N^2) Biot-Savart summation: the reference
    Treecode,  // Barnes-Hut over an octree with opening angle theta (default)
    Poisson,   // multigrid solve of  lap(psi) = -omega, u = curl(psi); boundary from the treecode
};

enum class KernelKind {
    Gaussian,            // Gaussian-regularised Biot-Savart kernel
    WinckelmansLeonard,  // high-order algebraic kernel
    TopHat,              // the seed's kernel: solid-body inside the core, singular outside
};

// How the velocity (and fluid) grid is sized each substep.
enum class GridSizing {
    Fixed,      // gridResolution points along the longest axis of the domain
    PerVorton,  // about gridPointsPerVorton points per vorton (Gourlay's rule), at most
                // gridResolution along the longest axis
};

// Which velocity-grid points the solver computes each substep. The grid spans every particle,
// but a plume leaves much of that box empty; the points no particle or body can read are then
// computed only when something asks for the whole grid (a bake, the viewport's velocity slice).
// Both give the same values, bit for bit, wherever particles read them.
enum class VelocityGridFill {
    AroundParticles,  // the corners of every cell within one cell of a vorton, tracer or body
    Whole,            // every point, every substep (the previous design; for comparisons)
};

// How particles are moved through the velocity field.
enum class AdvectionScheme {
    Euler,     // x += dt u(x)
    Midpoint,  // x += dt u(x + dt/2 u(x)) (second order; the default)
};

// How tracers are moved. They are passive (nothing reads their paths back into the flow), so
// they may use a scheme the vortons do not.
enum class TracerAdvection {
    AsVortons,        // the vortons' scheme (SolverSettings::advection)
    // Adams-Bashforth 2 with variable steps: x += dt ((1 + r/2) u_n - (r/2) u_(n-1)),
    // r = dt_n / dt_(n-1), u_(n-1) being the start velocity the tracer stored in its last
    // substep. Second order, with one velocity sample per substep instead of the midpoint
    // rule's two. A tracer's first substep, and a substep more than twice its predecessor,
    // takes the midpoint rule instead; so does a tracer whose velocity jumped since its last
    // substep, by dt (r/2) |u_n - u_(n-1)| > kMaxExtrapolationCells grid cells.
    AdamsBashforth2,
};

// Largest distance, in cells of the velocity grid, by which an Adams-Bashforth tracer's step may
// carry it beyond where its start velocity alone would (TracerAdvection::AdamsBashforth2).
inline constexpr float kMaxExtrapolationCells = 0.02f;

// The processes of a step, in the order the default pipeline runs them.
enum class StageId : int {
    Emit,
    Velocity,        // vorticity -> velocity grid -> particle velocities
    Stretch,         // vortex stretching and tilting
    Diffuse,         // viscous diffusion of vorticity (PSE)
    Buoyancy,        // baroclinic generation of vorticity
    Forces,          // vorticity from the curl of body forces (vortex, turbulence)
    Combust,         // fuel -> flame, heat release
    FlameToSmoke,    // flame -> smoke
    Heat,            // heat diffusion (PSE) and radiative cooling
    Bodies,          // rigid spheres: momentum, buoyancy, heat exchange
    Advect,          // move vortons and tracers
    Kill,            // age, caps, escape radius
    TracerTransfer,  // vortons -> grid -> tracers (density, T, fuel, flame, smoke), fused
    Count
};
inline constexpr int kStageCount = int(StageId::Count);
const char* stageName(StageId id);            // "emit", "velocity", ...
std::vector<StageId> defaultStages();         // all of them, in order

struct SolverSettings {
    VelocityMethod velocityMethod = VelocityMethod::Treecode;
    KernelKind kernel = KernelKind::Gaussian;
    float theta = 0.5f;           // treecode opening angle (dimensionless, 0 = exact)
    int gridResolution = 32;      // velocity grid points along the longest axis of the domain
                                  // (the maximum, when gridSizing is PerVorton)
    GridSizing gridSizing = GridSizing::PerVorton;
    VelocityGridFill gridFill = VelocityGridFill::AroundParticles;
    float gridPointsPerVorton = 4.0f;  // target grid points per vorton for GridSizing::PerVorton
    float viscosity = 0.0f;       // kinematic viscosity nu, m^2/s
    // Smagorinsky constant C_s of the subgrid model (dimensionless, 0 = off): each vorton gets
    // the eddy viscosity nu_t = (C_s * 2h)^2 |S| (h its spacing, |S| the resolved strain rate),
    // which drains the vorticity stretching piles up below the scale the vortons resolve.
    float subgridConstant = 0.0f;
    // Auto-mollification (Gourlay, part 12), in velocity-grid spacings (0 = off): the velocity
    // solve gives every vorton a core radius of at least autoMollify * h (h the grid's largest
    // spacing). A vorton's swirl inside a core smaller than a cell is finer than the grid can
    // carry: sampled back by trilinear interpolation it pushes the vorton itself and its close
    // neighbours at many times the flow's speed. The strength alpha = omega V is unchanged, so
    // circulation is kept, and beyond a few cores the velocity is the same. Only the velocity
    // solve sees the wider core; diffusion, stretching limits and the vortons keep theirs.
    float autoMollify = 0.0f;
    float timeStep = 1.0f / 60.0f;  // s per frame
    int substeps = 1;             // minimum substeps per frame
    int maxSubsteps = 8;          // CFL limit may raise substeps up to this
    float cfl = 0.5f;             // max fraction of a grid cell a particle may move per substep
    std::uint32_t maxVortons = 4096;
    std::uint32_t maxTracers = 262144;
    std::uint64_t seed = 1;       // random seed for emitters and noise
    float escapeRadius = 100.0f;  // m; particles farther than this from the origin are removed
    AdvectionScheme advection = AdvectionScheme::Midpoint;
    TracerAdvection tracerAdvection = TracerAdvection::AsVortons;
};

struct FluidSettings {
    float ambientTemperature = 300.0f;  // K
    float ambientDensity = 1.2f;        // kg/m^3 at ambient temperature
    Vec3 gravity{0.0f, -9.81f, 0.0f};   // m/s^2
    float specificHeat = 1005.0f;       // c_p, J/(kg K)
    float thermalDiffusivity = 0.0f;    // kappa, m^2/s
    float radiativeCooling = 0.0f;      // k in dT/dt = -k (T^4 - T_amb^4), 1/(s K^3)
    float buoyancyScale = 1.0f;         // artist gain on baroclinic generation (1 = physical)
};

struct CombustionSettings {
    bool enabled = false;
    float rateFactor = 10.0f;             // A, 1/s
    float activationTemperature = 600.0f; // Ta, K
    float heatRelease = 5.0e5f;           // G, J/kg of fuel burned; dT = G dY / c_p
    bool oxygenLimited = false;
    float oxygenPerFuel = 3.5f;           // kg O2 consumed per kg fuel burned
    float ambientOxygen = 0.23f;          // mass fraction of O2 in fresh air
};

struct FlameToSmokeSettings {
    bool enabled = false;
    float smokeTemperature = 1000.0f;  // T_smoke, K: below it flame turns to smoke quickly
    float rateFactor = 2.0f;           // B, 1/s
};

enum class EmitterShape { Sphere, Box, Disc };

struct EmitterDesc {
    EmitterShape shape = EmitterShape::Sphere;
    Vec3 center;                 // m
    Vec3 halfExtents{0.1f, 0.1f, 0.1f};  // box half sizes; x = radius for sphere and disc, m
    Vec3 normal{0, 1, 0};        // disc axis
    float vortonRate = 100.0f;   // vortons per second
    float tracerRate = 5000.0f;  // tracers per second
    Vec3 velocity{0, 1, 0};      // initial velocity, m/s
    float vorticity = 0.0f;      // magnitude of random initial vorticity, 1/s
    float temperature = 300.0f;  // K
    float fuel = 0.0f;           // mass fractions of emitted fluid
    float flame = 0.0f;
    float smoke = 0.0f;
    float jitter = 0.1f;         // random velocity, as a fraction of |velocity|
    float vortonRadius = 0.05f;  // kernel core radius of emitted vortons, m
    float startTime = 0.0f;      // s
    float duration = -1.0f;      // s; < 0 emits forever
};

enum class InitialShapeKind { VortexRing, VortexTube, Noise, HotBall, HeavyBall };

struct InitialShapeDesc {
    InitialShapeKind kind = InitialShapeKind::VortexRing;
    Vec3 center;             // m
    Vec3 axis{0, 1, 0};      // ring / tube axis
    float radius = 0.5f;     // ring radius, tube length/2, ball or noise radius, m
    float thickness = 0.1f;  // ring/tube core radius, m
    float strength = 1.0f;   // circulation (m^2/s) for ring and tube; vorticity (1/s) for noise
    float temperature = 300.0f;  // K (hot ball > ambient, heavy ball < ambient)
    float fuel = 0.0f;       // mass fraction
    std::uint32_t vortons = 512;
    std::uint32_t tracers = 8192;
};

struct SphereBodyDesc {
    Vec3 center;                   // m
    Vec3 velocity;                 // initial, m/s
    float radius = 0.25f;          // m
    float density = 1.2f;          // kg/m^3
    float temperature = 300.0f;    // K
    float heatCapacity = 1000.0f;  // J/(kg K)
    float heatTransfer = 50.0f;    // h, W/(m^2 K): body-fluid heat exchange coefficient
    bool free = false;             // free bodies move under fluid, buoyancy and gravity forces
    bool thermalExpansion = true;  // a free body's density follows its temperature (a balloon)
};

struct WindDesc {
    Vec3 velocity;              // m/s, added to the whole field
    float gust = 0.0f;          // m/s, amplitude of slow variation
    float gustFrequency = 0.5f; // Hz
};

// A swirling body force about an axis (a fire whirl). With z the distance along the unit axis
// from the centre and r the offset perpendicular to it (rho = |r|), the force per unit mass is
//   f = g(z) alpha (axis x r)                for rho <= radius   (solid-body swirl)
//   f = g(z) alpha radius^2 (axis x r)/rho^2 for rho >  radius   (irrotational, as a line vortex's)
// with g = 1 within a quarter of the height of the centre, easing to 0 at half the height
// (height 0: g = 1 everywhere). Only its curl moves an incompressible fluid: the core gains
// vorticity 2 g alpha along the axis a second, and fluid there spins up by alpha rad/s a second.
struct VortexForceDesc {
    Vec3 center;               // m, the middle of the column
    Vec3 axis{0, 1, 0};        // direction of the spin (right-handed), normalised by the solver
    float radius = 0.5f;       // m, of the core that spins as a solid body
    float height = 0.0f;       // m, of the column; 0 = unbounded
    float strength = 2.0f;     // alpha, rad/s^2: angular acceleration of the fluid in the core
};

// A smooth random body force that stirs the fluid (turbulence): a sum of `kTurbulenceModes`
// travelling waves of one wavelength, directions, phases and frequencies random by `seed`,
//   f = g(x) amplitude sqrt(2/M) sum_m a_m sin(k_m . x + phi_m - 2 pi s_m speed t),
// s_m in [0.5, 1.5) (the speed is the modes' mean frequency, and the pattern never repeats),
// |k_m| = 2 pi / scale, a_m a unit vector perpendicular to k_m, so the force's RMS is the
// amplitude and its curl's RMS amplitude 2 pi / scale. g = 1 within half the radius of the centre,
// easing to 0 at the radius (radius 0: g = 1 everywhere).
inline constexpr int kTurbulenceModes = 8;
struct TurbulenceDesc {
    Vec3 center;               // m
    float radius = 0.0f;       // m, of the stirred region; 0 = everywhere
    float amplitude = 5.0f;    // m/s^2, RMS of the force
    float scale = 0.5f;        // m, wavelength of the stirring
    float speed = 1.0f;        // Hz, how fast the pattern changes
    std::uint32_t seed = 1;    // which pattern
};

struct LifetimeSettings {
    float vortonMaxAge = 0.0f;  // s; 0 = never killed by age
    float tracerMaxAge = 0.0f;  // s; 0 = never killed by age
};

struct SimulationDesc {
    std::string name;
    SolverSettings solver;
    FluidSettings fluid;
    CombustionSettings combustion;
    FlameToSmokeSettings flameToSmoke;
    LifetimeSettings lifetime;
    std::vector<EmitterDesc> emitters;
    std::vector<InitialShapeDesc> initialShapes;
    std::vector<SphereBodyDesc> bodies;
    std::vector<WindDesc> winds;
    std::vector<VortexForceDesc> vortexForces;
    std::vector<TurbulenceDesc> turbulences;
    std::vector<StageId> stages = defaultStages();  // which processes run, in this order
};

// Whether v can be normalised into a direction: finite, and longer than 1e-10 (an emitter's disc
// normal, an initial shape's or a vortex's axis). The one threshold nodes and validation share.
inline bool usableDirection(Vec3 v) { return isFinite(v) && lengthSquared(v) > 1e-20f; }

// Throws InvalidDescriptionError naming the first field that is not finite or out of range.
void validateDescription(const SimulationDesc& desc);

}  // namespace pyro
