// Internal state of a Simulation and the stage entry points. Not a public header.
//
// Every stage is a function of the shared state and the substep length; each one is a loop
// body over a range of particles (or grid points) run by pyro::parallelFor, so the chunking,
// and hence the floating-point result, does not depend on the thread count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/lanes_exp.h"
#include "pyrograph/core/lanes8.h"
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

// The fluid scalars a tracer interpolates, one padded point (16 bytes). Its density is not among
// them: it follows from the temperature (tracerTransferStage).
struct TracerScalars {
    float temperature;           // K
    float fuel, flame, smoke;    // mass fractions
};

struct State {
    SimulationDesc desc;
    Vortons vortons;
    Tracers tracers;
    std::vector<BodyState> bodies;
    std::vector<EmitterState> emitters;
    Diagnostics diag;

    std::unique_ptr<VelocitySolver> solver;
    // Core radii the velocity solve uses when auto-mollification is on (m, one per vorton):
    // max(radius, autoMollify * h). Kept here because the solver reads them until its next update.
    std::vector<float> solveRadius;
    VelocitySettings solverSettings;
    UniformGrid<Vec3> velocityGrid;       // m/s, without wind
    UniformGrid<Mat3> gradientGrid;       // 1/s
    PaddedVec3Sampler velocitySampler;    // copy of velocityGrid for the advection loops
    UniformGrid<FluidSample> fluidGrid;   // from the tracer-transfer stage
    PaddedSampler<TracerScalars, 4> fluidSampler;  // of fluidGrid, the fields tracers interpolate
    bool gradientValid = false;
    // Velocity-grid points computed this substep, one flag per point (VelocityGridFill): the
    // rest hold zero until completeVelocityGrid() computes them.
    std::vector<std::uint8_t> velocityComputed;
    bool velocityComplete = true;
    std::vector<std::uint8_t> cellOccupied;  // scratch: grid cells holding a particle or a body centre

    // The kill stage gathered this substep's fluid grid beside its tracers' cull, for the tracer
    // transfer that follows it directly (which then only samples it).
    bool fluidGridAhead = false;

    double time = 0.0;            // s, simulated time at the start of the current substep
    bool lastSubstep = true;      // the substep running is the frame's last (tracers are sampled then)
    std::uint64_t frame = 0;
    std::uint64_t emitted = 0;    // serial number of the next emitted particle (RNG counter)
    // m/s, fastest particle (vorton or tracer) of the last advection: the speed at which it
    // moved, so the CFL limit counts how far particles travel, not how fast empty grid points flow.
    float maxSpeed = 0.0f;
    float gridSpacing = 0.0f;     // m, spacing of the last velocity grid
    // s, length of the substep in which the tracers last moved (0: none yet, or since a
    // restart): the step ratio of the tracers' Adams-Bashforth scheme.
    float tracerLastDt = 0.0f;

    // Neighbour search over vortons, rebuilt lazily when positions changed.
    CellList cells;
    bool cellsValid = false;
    std::vector<float> spacing;   // m, V^(1/3) per vorton, filled with the cell list
    // Spacing and volume in the cell list's slot order (m, m^3), for contiguous neighbour loops.
    std::vector<float> slotSpacing, slotVolume;
    // PSE neighbour weights in compressed rows, one per cell-list slot: the row of slot a (vorton
    // p = cells.order()[a]), entries pseStart[a]..pseStart[a+1], holds each neighbour's vorton
    // index q and V_q C exp(-r^2/eps^2) / eps^5 (1/m^2); valid while positions are unchanged.
    // Rows in slot order keep spatial neighbours' rows near each other in memory, so building
    // them writes near where it reads (pseRows gives the loops over them).
    std::vector<std::uint32_t> pseStart, pseIndex;
    std::vector<float> pseWeight;
    bool pseValid = false;
    // One pair of PSE neighbours met from the lower slot a: the partner's slot b, the weight
    // in a's row (V_b C exp(-r^2/eps^2) / eps^5) and the weight in b's row (V_a times the same).
    struct PsePair {
        std::uint32_t slot;
        float weightInLower, weightInUpper;
    };
    std::vector<std::vector<PsePair>> pseChunks;  // per-chunk pair buffers (reused)
    std::vector<std::uint32_t> pseLater, pseEarlier;  // per slot: pairs met from it / from lower slots
    std::vector<std::uint32_t> pseBlockCursor;        // per block of chunks and slot (transpose)

    // Scratch buffers reused between steps (no allocation once warmed up).
    std::vector<Vec3> scratchVec;
    std::vector<float> scratchFloat;
    std::vector<float> scratchFloat2;
    std::vector<std::uint32_t> scratchIndex;
    std::vector<std::uint32_t> tracerScratchIndex;  // the kill stage's tracer survivors (beside the vortons')
    std::vector<std::uint32_t> binStart, binOrder, binFill;
    std::vector<std::uint8_t> dilateScratch[2];  // the occupancy table dilated along x, then y
    std::vector<Vec3> binFrac;
    Vortons spareVortons;
    Tracers spareTracers;

    void warn(const std::string& w);
    void positionsChanged() { cellsValid = false; pseValid = false; }
    // Make `cells` and `spacing` current for the vortons' positions.
    void ensureCells();
    // Make the PSE neighbour weights current (builds the cell list if needed).
    void ensurePseWeights();
    // Make `gradientGrid` the central-difference gradient of the current velocity grid.
    void ensureGradient();
    // Compute the velocity-grid points the velocity stage left out (the solver still holds the
    // vortons of that stage), so every point holds its velocity.
    void completeVelocityGrid();
    // True when a PSE diffusion (viscosity or heat) runs this substep, so the rows are worth storing.
    bool pseRowsWanted() const;
    // Calls f(q, w) for every PSE neighbour q of vorton p with w = V_q C exp(-r^2/eps^2)/eps^5
    // (the row weight), in row order. Needs current cells (ensureCells).
    template <class F>
    void forEachPseNeighbour(std::size_t p, F&& f) const;
    // Calls row(p, k0, k1) for the rows of slots [b, e): vorton p's neighbours are the entries
    // k0..k1 of pseIndex and pseWeight. Needs current weights (ensurePseWeights).
    template <class F>
    void forEachPseRow(std::size_t b, std::size_t e, F&& row) const {
        const std::uint32_t* order = cells.order();
        for (std::size_t a = b; a < e; ++a) row(order[a], pseStart[a], pseStart[a + 1]);
    }
    // Rows there are: cells.size(), the vorton count, or 0 when no cell list could be built.
    std::size_t pseRows() const { return cells.size(); }
    // Calls f(b, weight in a's row, weight in b's row) for every PSE neighbour of the vorton in
    // slot a that sits in a later slot b, in slot order (each pair once). `runs` are those of
    // a's cell (CellList::forEachCellAfter). Needs current cells.
    template <class F>
    void forEachLaterPseNeighbour(std::size_t a, const CellList::CellRuns& runs, F&& f) const;
    // The shared loop of the two above: calls kept(slot, g) for every slot that walk(row) offers
    // (runs of slots, as CellList::forEachRow gives them) within the PSE cutoff of a vorton at x
    // with spacing h, with g = exp(-r^2/eps^2) / eps^5 (lanesExpNeg) for the pair's eps = eps_pq;
    // under LeaveSelfOut, except the vorton `self` (the half walk never meets its own vorton).
    template <bool LeaveSelfOut, class Walk, class F>
    void forEachPseCandidate(Vec3 x, float h, std::uint32_t self, Walk&& walk, F&& kept) const;
    // Current wind velocity (m/s) at simulated time t.
    Vec3 windAt(double t) const;
};

template <bool LeaveSelfOut, class Walk, class F>
void State::forEachPseCandidate(Vec3 x, float h, std::uint32_t self, Walk&& walk, F&& kept) const {
    const float cut2 = kPseCutoff * kPseCutoff;
    const std::uint32_t* order = cells.order();
    const float* X = cells.x();
    const float* Y = cells.y();
    const float* Z = cells.z();
    const float* H = slotSpacing.data();
    // The distance test runs 8 slots at a time in 8-lane vectors (the slot arrays are padded for
    // reads past the last slot), then keeps the slots inside the cutoff lane by lane without a
    // branch (about half the candidates pass, in no predictable pattern, so a branch per
    // candidate mispredicted often). The kept ones are gathered over the runs (a run holds only
    // a few slots), their kernel values computed together in one SIMD loop, then handed on in
    // slot order.
    using lanes8::F8, lanes8::I8, lanes8::load;
    static_assert(CellList::kSlotPadding >= 8);
    constexpr std::size_t kBatch = 64;
    std::uint32_t keptSlot[kBatch + 8];
    float keptR2[kBatch + 8], keptEps[kBatch + 8], keptG[kBatch + 8];
    std::size_t k = 0;
    auto flush = [&] {
        for (std::size_t i = 0; i < k; ++i) {
            const float inv = 1.0f / keptEps[i], inv2 = inv * inv;
            keptG[i] = lanesExpNeg(-keptR2[i] * inv2) * (inv2 * inv2 * inv);
        }
        for (std::size_t i = 0; i < k; ++i) kept(keptSlot[i], keptG[i]);
        k = 0;
    };
    walk([&](std::size_t s0, std::size_t s1) {
        for (std::size_t b = s0; b < s1; b += 8) {
            const F8 dx = load(X + b) - x.x;
            const F8 dy = load(Y + b) - x.y;
            const F8 dz = load(Z + b) - x.z;
            const F8 r2 = dx * dx + dy * dy + dz * dz;
            const F8 eps = 0.5f * (h + load(H + b));
            const I8 in = r2 < cut2 * (eps * eps);  // also rejects non-finite neighbours
            const std::size_t lanes = std::min<std::size_t>(8, s1 - b);
            for (std::size_t l = 0; l < lanes; ++l) {
                keptSlot[k] = std::uint32_t(b + l);
                keptR2[k] = r2[l];
                keptEps[k] = eps[l];
                std::size_t keep = std::size_t(in[l] & 1);
                if constexpr (LeaveSelfOut) keep &= std::size_t(order[b + l] != self);
                k += keep;
            }
            if (k >= kBatch) flush();
        }
    });
    flush();
}

template <class F>
void State::forEachPseNeighbour(std::size_t p, F&& f) const {
    const Vec3 xp = vortons.position[p];
    const float C = pseNormalisation();
    const std::uint32_t* order = cells.order();
    const float* V = slotVolume.data();
    forEachPseCandidate<true>(
        xp, spacing[p], std::uint32_t(p), [&](auto&& row) { cells.forEachRow(xp, row); },
        [&](std::uint32_t s, float g) { f(order[s], V[s] * C * g); });
}

template <class F>
void State::forEachLaterPseNeighbour(std::size_t a, const CellList::CellRuns& runs, F&& f) const {
    const float C = pseNormalisation();
    const float* V = slotVolume.data();
    const float Va = V[a];
    // The kernel's arithmetic as in forEachPseNeighbour, so each weight is bit-identical to the
    // one the full walk of either vorton computes (r^2 and eps are symmetric in the pair:
    // differences only change sign, sums commute). Slots after a never hold a itself.
    forEachPseCandidate<false>(
        {cells.x()[a], cells.y()[a], cells.z()[a]}, slotSpacing[a], 0,
        [&](auto&& row) {
            if (runs.ownRowEnd > a + 1) row(a + 1, runs.ownRowEnd);
            for (int r = 0; r < runs.count; ++r) row(runs.runBegin[r], runs.runEnd[r]);
        },
        [&](std::uint32_t s, float g) { f(s, V[s] * C * g, Va * C * g); });
}

// Build the velocity settings a description asks for.
VelocitySettings velocitySettingsOf(const SolverSettings& s);

// Stage entry points, in StageId order. dt is the substep length in seconds.
void emitStage(State& s, float dt);
void velocityStage(State& s, float dt);
void stretchStage(State& s, float dt);
void diffuseStage(State& s, float dt);
void buoyancyStage(State& s, float dt);
void forcesStage(State& s, float dt);
void combustStage(State& s, float dt);
void flameToSmokeStage(State& s, float dt);
void heatStage(State& s, float dt);
void bodiesStage(State& s, float dt);
void advectStage(State& s, float dt);
void killStage(State& s, float dt);
void tracerTransferStage(State& s, float dt);
// The tracer transfer's first half: every vorton's mass, temperature and fractions gathered onto
// s.fluidGrid, of the given shape.
void gatherFluidGrid(State& s, const GridShape& shape);

// Particles from the description's initial shapes (construction and reset).
void applyInitialShapes(State& s);
// Diagnostics of the current state (reductions in fixed order).
void computeDiagnostics(State& s);
// The axis-aligned box holding every vorton, tracer and body.
Box simulationDomain(const State& s);
// Largest grid any stage allocates: 128^3 points (a Vec3 grid of 25 MB, its gradient 75 MB).
inline constexpr std::size_t kMaxGridPoints = std::size_t(128) * 128 * 128;
// Fewest points along the longest axis when the grid is sized by the vorton count.
inline constexpr int kMinGridAxis = 8;
// Grid shape for the velocity and fluid grids of the current domain: gridResolution points
// along its longest axis (Fixed), or about gridPointsPerVorton points per vorton with at most
// gridResolution along the longest axis (PerVorton); never more than kMaxGridPoints. When a
// fixed resolution had to be lowered to the budget, *overBudget is set.
GridShape domainGridShape(const State& s, bool* overBudget = nullptr);

}  // namespace pyro::sim
