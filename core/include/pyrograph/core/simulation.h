// The public entry point of core: build from a SimulationDesc, step, read back.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pyrograph/core/description.h"
#include "pyrograph/core/grid.h"
#include "pyrograph/core/particles.h"

namespace pyro {

struct Diagnostics {
    std::uint64_t frame = 0;      // frames stepped since construction or reset
    double time = 0.0;            // simulated seconds
    std::size_t vortons = 0;
    std::size_t tracers = 0;
    Vec3d totalVorticity;         // sum of vorticity * volume, m^3/s
    Vec3d linearImpulse;          // 1/2 sum x cross (omega V), m^4/s
    Vec3d angularImpulse;         // 1/3 sum x cross (x cross omega V), m^5/s
    double totalFuel = 0.0;       // sum of Y * V over vortons, m^3 of fuel-laden fluid
    double totalFlame = 0.0;
    double totalSmoke = 0.0;
    double totalHeat = 0.0;       // sum rho0 c_p (T - T_amb) V, J
    float maxTemperature = 0.0f;  // K
    int substeps = 1;             // substeps the last frame used (CFL may raise it)
    std::size_t gridPoints = 0;          // points of the last substep's velocity grid
    std::size_t gridPointsComputed = 0;  // of those, computed by its velocity stage (VelocityGridFill)
    std::size_t farMidpoints = 0;        // particles of the last frame whose advection midpoint lay
                                         // beyond those points (the rest of the grid was computed for them)
    double stepMs = 0.0;          // wall time of the last frame
    std::array<double, kStageCount> stageMs{};  // wall time per stage in the last frame (the velocity
                                                // stage's includes the PSE rows it builds for later stages,
                                                // the kill stage's the transfer's fluid-grid gather)
    std::vector<std::string> warnings;          // graceful degradation notes (clamps, CFL, caps)
};

// Scalars transferred from vortons to the grid in the fused tracer-transfer pass.
struct FluidSample {
    float density = 0.0f;      // kg/m^3
    float temperature = 0.0f;  // K
    float fuel = 0.0f, flame = 0.0f, smoke = 0.0f;
    FluidSample operator*(float s) const { return {density * s, temperature * s, fuel * s, flame * s, smoke * s}; }
    FluidSample operator+(const FluidSample& b) const {
        return {density + b.density, temperature + b.temperature, fuel + b.fuel, flame + b.flame, smoke + b.smoke};
    }
    FluidSample operator-(const FluidSample& b) const {
        return {density - b.density, temperature - b.temperature, fuel - b.fuel, flame - b.flame, smoke - b.smoke};
    }
};

// Smallest core radius (m) the velocity solve gives a vorton on a velocity grid of this shape:
// solver.autoMollify times the grid's largest spacing (0 when auto-mollification is off).
float mollifiedCoreRadius(const SolverSettings& solver, const GridShape& velocityGrid);

class Simulation {
public:
    // Throws InvalidDescriptionError if desc is invalid.
    explicit Simulation(const SimulationDesc& desc);
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;
    Simulation(Simulation&&) noexcept;
    Simulation& operator=(Simulation&&) noexcept;

    // Advance one frame of desc.solver.timeStep seconds (split into substeps).
    void step();
    // Advance dt seconds (split into substeps by the same rules).
    void advance(float dt);

    // Live tuning: replace parameters, keeping particles and bodies where possible.
    // Emitters, shapes and body lists may change; existing particles stay.
    void updateDescription(const SimulationDesc& desc);
    // Back to the state right after construction.
    void reset();

    const SimulationDesc& description() const;
    const Vortons& vortons() const;
    const Tracers& tracers() const;
    const std::vector<BodyState>& bodies() const;
    const Diagnostics& diagnostics() const;
    // m/s, from the last Velocity stage. When that stage computed only the points around the
    // particles (VelocityGridFill::AroundParticles), the first call after a step computes the
    // rest, so the grid is always whole; the cost is skipped by simulations nobody asks.
    const UniformGrid<Vec3>& velocityGrid() const;
    const UniformGrid<FluidSample>& fluidGrid() const;    // from the last TracerTransfer stage

    // Direct access for tests and custom set-ups (e.g. a game placing its own vortons).
    Vortons& mutableVortons();
    Tracers& mutableTracers();
    std::vector<BodyState>& mutableBodies();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace pyro
