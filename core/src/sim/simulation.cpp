// Simulation: owns the state, runs the stage pipeline per substep, keeps diagnostics.
#include "pyrograph/core/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "pyrograph/core/errors.h"
#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro {
namespace sim {

void State::warn(const std::string& w) {
    if (std::find(diag.warnings.begin(), diag.warnings.end(), w) == diag.warnings.end()) diag.warnings.push_back(w);
}

void State::ensureCells() {
    if (cellsValid) return;
    const std::size_t n = vortons.size();
    spacing.resize(n);
    float hMax = parallelReduce(
        n, 0.0f,
        [&](std::size_t b, std::size_t e) {
            float m = 0.0f;
            for (std::size_t i = b; i < e; ++i) {
                spacing[i] = std::cbrt(std::max(vortons.volume[i], 1e-30f));
                m = std::max(m, spacing[i]);
            }
            return m;
        },
        [](float a, float b) { return std::max(a, b); });
    // PSE and SPH pairs use eps_pq = (h_p + h_q)/2 <= hMax and reach kPseCutoff * eps_pq.
    cells.build(vortons.position, kPseCutoff * hMax);
    const std::size_t slots = cells.size();  // 0 when the cutoff is not usable
    slotSpacing.assign(slots + CellList::kSlotPadding, 0.0f);  // padded as the slots' coordinates
    slotVolume.resize(slots);
    const std::uint32_t* order = cells.order();
    parallelFor(slots, [&](std::size_t b, std::size_t e) {
        for (std::size_t s = b; s < e; ++s) {
            slotSpacing[s] = spacing[order[s]];
            slotVolume[s] = vortons.volume[order[s]];
        }
    });
    cellsValid = true;
}

void State::ensureGradient() {
    if (gradientValid) return;
    velocityGradient(velocityGrid, gradientGrid);
    gradientValid = true;
}

void State::completeVelocityGrid() {
    if (velocityComplete) return;
    if (!solver || velocityGrid.empty() || velocityComputed.size() != velocityGrid.size()) {
        velocityComplete = true;
        return;
    }
    auto invert = [&] {
        for (std::uint8_t& c : velocityComputed) c = c ? 0 : 1;
    };
    invert();  // now: the points still to compute
    try {
        solver->fillGridPoints(velocityGrid.shape(), velocityComputed, velocityGrid);
    } catch (...) {
        invert();  // back to the points computed, so that a later call computes the same rest
        throw;
    }
    std::fill(velocityComputed.begin(), velocityComputed.end(), std::uint8_t{1});
    velocityComplete = true;
    gradientValid = false;
}

bool State::pseRowsWanted() const {
    auto runs = [&](StageId id) { return std::find(desc.stages.begin(), desc.stages.end(), id) != desc.stages.end(); };
    return ((desc.solver.viscosity > 0.0f || desc.solver.subgridConstant > 0.0f) && runs(StageId::Diffuse)) ||
           (desc.fluid.thermalDiffusivity > 0.0f && runs(StageId::Heat));
}

void State::ensurePseWeights() {
    if (pseValid && cellsValid) return;
    ensureCells();
    const std::size_t slots = cells.size();  // the vorton count, or 0 when the cutoff is not usable
    pseStart.assign(slots + 1, 0);
    if (slots == 0) {
        pseIndex.clear();
        pseWeight.clear();
        pseValid = true;
        return;
    }
    // Each pair is met once, from its lower slot (the kernel's distance and exponential serve
    // both rows), in fixed chunks of slots so that nothing depends on the thread count. A row
    // then holds the pairs met from lower slots (the transpose), then those met from its own:
    // both in ascending slot order, which is the order of the full walk (forEachPseNeighbour),
    // so the rows are the full walk's, bit for bit.
    constexpr std::size_t kChunk = 128;
    const std::size_t chunks = (slots + kChunk - 1) / kChunk;
    if (pseChunks.size() < chunks) pseChunks.resize(chunks);
    pseLater.resize(slots);
    parallelFor(chunks, [&](std::size_t c0, std::size_t c1) {
        for (std::size_t c = c0; c < c1; ++c) {
            std::vector<PsePair>& buf = pseChunks[c];
            buf.clear();
            const std::size_t first = c * kChunk, last = std::min(slots, (c + 1) * kChunk);
            cells.forEachCellAfter(first, last, [&](const CellList::CellRuns& runs) {
                for (std::size_t a = std::max(first, runs.begin); a < std::min(last, runs.end); ++a) {
                    const std::size_t before = buf.size();
                    forEachLaterPseNeighbour(a, runs, [&](std::uint32_t b, float inLower, float inUpper) {
                        buf.push_back({b, inLower, inUpper});
                    });
                    pseLater[a] = std::uint32_t(buf.size() - before);
                }
            });
        }
    }, 1);
    // The transpose, in a fixed number of blocks of chunks: each block counts the pairs it
    // holds per upper slot; a prefix over the blocks gives each block its first position in
    // every row, so the pairs from lower slots land in ascending slot order.
    const std::size_t blocks = std::min<std::size_t>(16, chunks);
    auto firstChunk = [&](std::size_t blk) { return blk * chunks / blocks; };
    pseBlockCursor.assign(blocks * slots, 0);
    parallelFor(blocks, [&](std::size_t b0, std::size_t b1) {
        for (std::size_t blk = b0; blk < b1; ++blk) {
            std::uint32_t* count = pseBlockCursor.data() + blk * slots;
            for (std::size_t c = firstChunk(blk); c < firstChunk(blk + 1); ++c)
                for (const PsePair& pr : pseChunks[c]) ++count[pr.slot];
        }
    }, 1);
    pseEarlier.resize(slots);
    const std::uint32_t* order = cells.order();
    parallelFor(slots, [&](std::size_t s0, std::size_t s1) {
        for (std::size_t s = s0; s < s1; ++s) {
            std::uint32_t sum = 0;
            for (std::size_t blk = 0; blk < blocks; ++blk) {
                std::uint32_t& c = pseBlockCursor[blk * slots + s];
                const std::uint32_t here = c;
                c = sum;
                sum += here;
            }
            pseEarlier[s] = sum;
            pseStart[s + 1] = sum + pseLater[s];
        }
    });
    for (std::size_t s = 0; s < slots; ++s) pseStart[s + 1] += pseStart[s];
    pseIndex.resize(pseStart[slots]);
    pseWeight.resize(pseStart[slots]);
    parallelFor(blocks, [&](std::size_t b0, std::size_t b1) {
        for (std::size_t blk = b0; blk < b1; ++blk) {
            std::uint32_t* cursor = pseBlockCursor.data() + blk * slots;
            for (std::size_t c = firstChunk(blk); c < firstChunk(blk + 1); ++c) {
                const PsePair* pr = pseChunks[c].data();
                for (std::size_t a = c * kChunk; a < std::min(slots, (c + 1) * kChunk); ++a) {
                    const std::uint32_t p = order[a];
                    // Pairs met from a: the end of a's row, after those from lower slots.
                    std::uint32_t k = pseStart[a] + pseEarlier[a];
                    for (std::uint32_t i = 0; i < pseLater[a]; ++i, ++pr, ++k) {
                        pseIndex[k] = order[pr->slot];
                        pseWeight[k] = pr->weightInLower;
                        const std::uint32_t at = pseStart[pr->slot] + cursor[pr->slot]++;
                        pseIndex[at] = p;
                        pseWeight[at] = pr->weightInUpper;
                    }
                }
            }
        }
    }, 1);
    pseValid = true;
}

Vec3 State::windAt(double t) const {
    Vec3 w;
    for (const WindDesc& wd : desc.winds) {
        w += wd.velocity;
        if (wd.gust > 0.0f) {
            const Vec3 dir = lengthSquared(wd.velocity) > 0.0f ? normalized(wd.velocity) : Vec3{1, 0, 0};
            const double ph = 2.0 * 3.14159265358979323846 * double(wd.gustFrequency) * t;
            // Two incommensurate sines: a slow, non-repeating variation of the wind speed.
            const float g = wd.gust * float(0.7 * std::sin(ph) + 0.3 * std::sin(2.618 * ph + 1.0));
            w += dir * g;
        }
    }
    return w;
}

VelocitySettings velocitySettingsOf(const SolverSettings& s) {
    VelocitySettings v;
    v.method = s.velocityMethod;
    v.kernel = s.kernel;
    v.theta = s.theta;
    v.gridResolution = s.gridResolution;
    return v;
}

Box simulationDomain(const State& s) {
    Box box = finiteBounds(s.vortons.position);
    box.include(finiteBounds(s.tracers.position));
    for (const BodyState& b : s.bodies) {
        Box bb;
        bb.include(b.position);
        bb.inflate(b.radius);
        box.include(bb);
    }
    return box;
}

GridShape domainGridShape(const State& s, bool* overBudget) {
    const Box box = simulationDomain(s);
    const SolverSettings& so = s.desc.solver;
    const int maxAxis = so.gridResolution;
    std::size_t budget = kMaxGridPoints;
    if (so.gridSizing == GridSizing::PerVorton) {
        const double want = double(so.gridPointsPerVorton) * double(s.vortons.size());
        budget = std::min(budget, std::size_t(std::max(want, 1.0)));
    }
    if (overBudget) *overBudget = false;
    GridShape shape = GridShape::spanning(box, maxAxis);
    if (shape.pointCount() <= budget) return shape;
    if (overBudget) *overBudget = so.gridSizing == GridSizing::Fixed;
    // The largest resolution along the longest axis whose grid fits the budget (point counts grow
    // with the resolution), but never below kMinGridAxis points.
    int lo = std::min(kMinGridAxis, maxAxis), hi = maxAxis;
    while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (GridShape::spanning(box, mid).pointCount() <= budget) lo = mid;
        else hi = mid - 1;
    }
    return GridShape::spanning(box, lo);
}

using StageFn = void (*)(State&, float);
constexpr StageFn kStages[kStageCount] = {
    emitStage,         velocityStage, stretchStage, diffuseStage, buoyancyStage, forcesStage,
    combustStage,      flameToSmokeStage, heatStage, bodiesStage,  advectStage,   killStage,
    tracerTransferStage,
};

BodyState bodyFromDesc(const SphereBodyDesc& d) {
    BodyState b;
    b.position = d.center;
    b.velocity = d.velocity;
    b.radius = d.radius;
    b.density = d.density;
    b.temperature = d.temperature;
    b.heatCapacity = d.heatCapacity;
    b.free = d.free;
    b.heatTransfer = d.heatTransfer;
    b.thermalExpansion = d.thermalExpansion;
    b.referenceDensity = d.density;
    b.referenceTemperature = d.temperature;
    return b;
}

}  // namespace sim

struct Simulation::Impl {
    sim::State s;

    void restart() {
        s.vortons.clear();
        s.tracers.clear();
        s.bodies.clear();
        for (const SphereBodyDesc& b : s.desc.bodies) s.bodies.push_back(sim::bodyFromDesc(b));
        s.emitters.assign(s.desc.emitters.size(), sim::EmitterState{});
        s.diag = Diagnostics{};
        s.time = 0.0;
        s.frame = 0;
        s.emitted = 0;
        s.maxSpeed = 0.0f;
        s.gridSpacing = 0.0f;
        s.tracerLastDt = 0.0f;
        s.velocityGrid = UniformGrid<Vec3>{};
        s.velocityComplete = true;
        s.gradientGrid = UniformGrid<Mat3>{};
        s.fluidGrid = UniformGrid<FluidSample>{};
        s.gradientValid = false;
        s.solverSettings = sim::velocitySettingsOf(s.desc.solver);
        s.solver = makeVelocitySolver(s.solverSettings);
        s.positionsChanged();
        sim::applyInitialShapes(s);
        sim::computeDiagnostics(s);
    }

    // Particles edited through mutableVortons()/mutableTracers() may have fields of unequal
    // length; give every field the length of `position` (new entries get safe defaults).
    void repairSizes() {
        auto fix = [](auto& p, float defaultT, float defaultV) {
            const std::size_t n = p.position.size();
            bool ok = true;
            p.forEachField([&](auto& f) { ok = ok && f.size() == n; });
            if (ok) return;
            p.forEachField([&](auto& f) { f.resize(n); });
            for (auto& t : p.temperature)
                if (!(t >= sim::kMinTemperature)) t = defaultT;
            (void)defaultV;
        };
        fix(s.vortons, s.desc.fluid.ambientTemperature, 0.0f);
        fix(s.tracers, s.desc.fluid.ambientTemperature, 0.0f);
        for (auto& V : s.vortons.volume)
            if (!(V > 0.0f)) V = 1e-6f;
        for (auto& r : s.vortons.radius)
            if (!(r > 0.0f)) r = 0.01f;
        s.positionsChanged();
    }

    void advance(float dt) {
        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        s.diag.warnings.clear();
        s.diag.stageMs.fill(0.0);
        s.diag.farMidpoints = 0;
        if (!(dt > 0.0f) || !std::isfinite(dt)) {
            s.warn("advance: ignored a non-positive or non-finite time step");
            return;
        }
        repairSizes();
        s.fluidGridAhead = false;  // a gather left by a frame that threw is not this frame's
        const SolverSettings& so = s.desc.solver;
        int n = so.substeps;
        if (s.maxSpeed > 0.0f && s.gridSpacing > 0.0f) {
            const double need = std::ceil(double(s.maxSpeed) * dt / (double(so.cfl) * s.gridSpacing));
            if (need > n) n = need > double(so.maxSubsteps) ? so.maxSubsteps + 1 : int(need);
            if (n > so.maxSubsteps) {
                n = so.maxSubsteps;
                s.warn("CFL: " + std::to_string(int(need)) + " substeps needed, clamped to maxSubsteps = " +
                       std::to_string(so.maxSubsteps));
            }
        }
        const float h = dt / float(n);
        for (int sub = 0; sub < n; ++sub) {
            s.lastSubstep = sub == n - 1;
            for (StageId id : s.desc.stages) {
                const auto a = Clock::now();
                sim::kStages[int(id)](s, h);
                s.diag.stageMs[std::size_t(id)] += std::chrono::duration<double, std::milli>(Clock::now() - a).count();
            }
            s.time += h;
        }
        ++s.frame;
        s.diag.substeps = n;
        sim::computeDiagnostics(s);
        s.diag.stepMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
};

float mollifiedCoreRadius(const SolverSettings& solver, const GridShape& velocityGrid) {
    const Vec3 h = velocityGrid.spacing;
    return solver.autoMollify > 0.0f ? solver.autoMollify * std::max({h.x, h.y, h.z}) : 0.0f;
}

Simulation::Simulation(const SimulationDesc& desc) : impl_(std::make_unique<Impl>()) {
    validateDescription(desc);
    impl_->s.desc = desc;
    impl_->restart();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::step() { impl_->advance(impl_->s.desc.solver.timeStep); }
void Simulation::advance(float dt) { impl_->advance(dt); }

void Simulation::updateDescription(const SimulationDesc& desc) {
    validateDescription(desc);
    sim::State& s = impl_->s;
    const SimulationDesc old = s.desc;
    s.desc = desc;
    const VelocitySettings vs = sim::velocitySettingsOf(desc.solver);
    if (vs.method != s.solverSettings.method || vs.kernel != s.solverSettings.kernel ||
        vs.theta != s.solverSettings.theta || vs.gridResolution != s.solverSettings.gridResolution) {
        // The grid's points left out are computed by the solver of the last velocity stage,
        // which holds its vortons: complete the grid before that solver goes. Otherwise (a game
        // moving a force every frame) they wait until someone asks for the grid, as after a step.
        s.completeVelocityGrid();
        s.solverSettings = vs;
        s.solver = makeVelocitySolver(vs);
    }
    s.emitters.resize(desc.emitters.size());
    // Bodies: keep the moving state of bodies whose description kept its place; take the rest
    // (new bodies, moved or fixed ones) from the description.
    std::vector<BodyState> bodies;
    for (std::size_t i = 0; i < desc.bodies.size(); ++i) {
        const SphereBodyDesc& d = desc.bodies[i];
        BodyState b = sim::bodyFromDesc(d);
        if (i < s.bodies.size() && i < old.bodies.size()) {
            const SphereBodyDesc& o = old.bodies[i];
            const bool placeKept = o.center == d.center && o.velocity == d.velocity && o.free == d.free &&
                                   o.temperature == d.temperature;
            if (placeKept && d.free) {
                b.position = s.bodies[i].position;
                b.velocity = s.bodies[i].velocity;
                b.angularVelocity = s.bodies[i].angularVelocity;
            }
            if (placeKept) {
                b.temperature = s.bodies[i].temperature;
                if (b.thermalExpansion)
                    b.density = b.referenceDensity * b.referenceTemperature / std::max(b.temperature, sim::kMinTemperature);
            }
        }
        bodies.push_back(b);
    }
    s.bodies = std::move(bodies);
    s.positionsChanged();
}

void Simulation::reset() { impl_->restart(); }

const SimulationDesc& Simulation::description() const { return impl_->s.desc; }
const Vortons& Simulation::vortons() const { return impl_->s.vortons; }
const Tracers& Simulation::tracers() const { return impl_->s.tracers; }
const std::vector<BodyState>& Simulation::bodies() const { return impl_->s.bodies; }
const Diagnostics& Simulation::diagnostics() const { return impl_->s.diag; }
const UniformGrid<Vec3>& Simulation::velocityGrid() const {
    impl_->s.completeVelocityGrid();
    return impl_->s.velocityGrid;
}
const UniformGrid<FluidSample>& Simulation::fluidGrid() const { return impl_->s.fluidGrid; }

Vortons& Simulation::mutableVortons() {
    impl_->s.positionsChanged();
    return impl_->s.vortons;
}
Tracers& Simulation::mutableTracers() { return impl_->s.tracers; }
std::vector<BodyState>& Simulation::mutableBodies() { return impl_->s.bodies; }

}  // namespace pyro
