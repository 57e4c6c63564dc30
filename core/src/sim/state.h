// Internal state of a Simulation and the stage entry points. Not a public header.
//
// Every stage is a function of the shared state and the substep length; each one is a loop
// body over a range of particles (or grid points) run by pyro::parallelFor, so the chunking,
// and hence the floating-point result, does not depend on the thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pyrograph/core/simulation.h"
#include "pyrograph/core/velocity.h"
#include "sim/neighbors.h"

namespace pyro::sim {

// Temperatures are clamped to at least this (K) so that rho = rho0 T0 / T and exp(-Ta/T)
// stay finite whatever the parameters.
inline constexpr float kMinTemperature = 1.0f;

struct EmitterState {
    double vortonCarry = 0.0;  // fractional vortons owed from previous substeps
    double tracerCarry = 0.0;
};

struct State {
    SimulationDesc desc;
    Vortons vortons;
    Tracers tracers;
    std::vector<BodyState> bodies;
    std::vector<EmitterState> emitters;
    Diagnostics diag;

    std::unique_ptr<VelocitySolver> solver;
    VelocitySettings solverSettings;
    UniformGrid<Vec3> velocityGrid;       // m/s, without wind
    UniformGrid<Mat3> gradientGrid;       // 1/s
    UniformGrid<FluidSample> fluidGrid;   // from the tracer-transfer stage
    bool gradientValid = false;

    double time = 0.0;            // s, simulated time at the start of the current substep
    std::uint64_t frame = 0;
    std::uint64_t emitted = 0;    // serial number of the next emitted particle (RNG counter)
    float maxSpeed = 0.0f;        // m/s, largest fluid speed on the last velocity grid
    float gridSpacing = 0.0f;     // m, spacing of the last velocity grid

    // Neighbour search over vortons, rebuilt lazily when positions changed.
    CellList cells;
    bool cellsValid = false;
    std::vector<float> spacing;   // m, V^(1/3) per vorton, filled with the cell list
    // PSE neighbour weights in compressed rows: for vorton p, entries pseStart[p]..pseStart[p+1]
    // hold q and V_q C exp(-r^2/eps^2) / eps^5 (1/m^2); valid while positions are unchanged.
    std::vector<std::uint32_t> pseStart, pseIndex;
    std::vector<float> pseWeight;
    bool pseValid = false;

    // Scratch buffers reused between steps (no allocation once warmed up).
    std::vector<Vec3> scratchVec;
    std::vector<float> scratchFloat;
    std::vector<float> scratchFloat2;
    std::vector<std::uint32_t> scratchIndex;
    std::vector<std::uint32_t> binStart, binOrder, binFill;
    std::vector<Vec3> binFrac;
    Vortons spareVortons;
    Tracers spareTracers;

    void warn(const std::string& w);
    void positionsChanged() { cellsValid = false; pseValid = false; }
    // Make `cells` and `spacing` current for the vortons' positions.
    void ensureCells();
    // Make the PSE neighbour weights current (builds the cell list if needed).
    void ensurePseWeights();
    // Current wind velocity (m/s) at simulated time t.
    Vec3 windAt(double t) const;
};

// Build the velocity settings a description asks for.
VelocitySettings velocitySettingsOf(const SolverSettings& s);

// Stage entry points, in StageId order. dt is the substep length in seconds.
void emitStage(State& s, float dt);
void velocityStage(State& s, float dt);
void stretchStage(State& s, float dt);
void diffuseStage(State& s, float dt);
void buoyancyStage(State& s, float dt);
void combustStage(State& s, float dt);
void flameToSmokeStage(State& s, float dt);
void heatStage(State& s, float dt);
void bodiesStage(State& s, float dt);
void advectStage(State& s, float dt);
void tracerTransferStage(State& s, float dt);
void killStage(State& s, float dt);

// Particles from the description's initial shapes (construction and reset).
void applyInitialShapes(State& s);
// Diagnostics of the current state (reductions in fixed order).
void computeDiagnostics(State& s);
// The axis-aligned box holding every vorton, tracer and body.
Box simulationDomain(const State& s);
// Grid shape for the velocity and fluid grids of the current domain.
GridShape domainGridShape(const State& s);

}  // namespace pyro::sim
