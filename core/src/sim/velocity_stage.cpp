// Velocity stage: vorticity -> velocity on a grid spanning every particle and body ->
// velocity at each vorton (plus wind). Tracers sample the same grid when they are advected.
//
// With VelocityGridFill::AroundParticles only the points particles can read are computed: the
// corners of every cell within one cell of a vorton, a tracer or a body centre. That covers
//  - the trilinear samples at vortons, tracers and body centres (their own cell's corners),
//    and at vortons the bodies stage moves to just outside a body (the body's whole box),
//  - the velocity gradient at the vortons (central differences reach one point further out),
//  - the midpoint samples of advection for every particle moving less than a cell per axis in
//    half a substep (the CFL limit asks for half a cell per substep); the advect stage completes
//    the grid first for any particle that moves further.
// The grid's bounding box holds every particle, but a plume leaves much of it empty: about half
// of the points are left out at the bench's steady states (docs/performance.md).
//
// Under auto-mollification the solve sees every core radius raised to a fraction of a grid
// cell (SolverSettings::autoMollify).
//
// Beside the solve, the stage builds the vortons' PSE rows, which the diffusion, heat and
// buoyancy stages read later in the substep (so their time counts in this stage's).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <span>
#include <string>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {
namespace {

// Bytes of the wanted-point table counted per chunk for the diagnostics: a summed byte is a
// fraction of a nanosecond, so a table of the campfire's size (14,000 points) is one chunk of
// about a microsecond, less than a fork and join costs here (3.8-4.1 us,
// docs/performance-history.md, seventeenth pass), while a 128^3 grid still splits.
constexpr std::size_t kCountGrain = std::size_t{1} << 16;

// Marks in s.velocityComputed the points to compute, as described above.
void markWantedPoints(State& s, const GridShape& shape) {
    const int cx = std::max(shape.nx - 1, 1), cy = std::max(shape.ny - 1, 1), cz = std::max(shape.nz - 1, 1);
    std::vector<std::uint8_t>& occ = s.cellOccupied;
    occ.assign(std::size_t(cx) * std::size_t(cy) * std::size_t(cz), 0);
    const GridCells cells(shape);
    auto mark = [&](const std::vector<Vec3>& pts) {
        parallelFor(pts.size(), [&](std::size_t b, std::size_t e) {
            // The cell search is GridCells::cellOf written out as straight-line arithmetic on
            // runs of points, which the compiler turns into SIMD code; the stores follow.
            const Vec3 o = cells.o, inv = cells.inv;
            const float mx = float(cx) - 0.5f, my = float(cy) - 0.5f, mz = float(cz) - 0.5f;
            const int sy = cx, sz = cx * cy;
            const Vec3* x = pts.data();
            std::uint8_t* occupied = occ.data();
            constexpr std::size_t kRun = 256;
            std::uint32_t cell[kRun];
            for (std::size_t r = b; r < e; r += kRun) {
                const std::size_t n = std::min(kRun, e - r);
                for (std::size_t l = 0; l < n; ++l) {
                    const Vec3 q = x[r + l];
                    // max(0, NaN) is 0: a NaN coordinate goes to cell 0, as in GridCells.
                    const float u = std::min(std::max(0.0f, (q.x - o.x) * inv.x), mx);
                    const float v = std::min(std::max(0.0f, (q.y - o.y) * inv.y), my);
                    const float w = std::min(std::max(0.0f, (q.z - o.z) * inv.z), mz);
                    cell[l] = std::uint32_t(int(w) * sz + int(v) * sy + int(u));
                }
                // Most particles land in a cell already marked: test before storing, so the two
                // threads' caches share the table's lines instead of trading them on every store.
                for (std::size_t l = 0; l < n; ++l) {
                    std::atomic_ref<std::uint8_t> flag(occupied[cell[l]]);
                    if (!flag.load(std::memory_order_relaxed)) flag.store(1, std::memory_order_relaxed);
                }
            }
        });
    };
    mark(s.vortons.position);
    mark(s.tracers.position);
    // Bodies: the bodies stage samples the flow at each centre and moves vortons in contact to
    // at most one core radius outside the surface, so every cell of the sphere's box grown by
    // the largest core radius counts as occupied.
    if (!s.bodies.empty()) {
        const std::vector<float>& radius = s.vortons.radius;
        const float sigmaMax = parallelReduce(radius.size(), 0.0f, [&](std::size_t b, std::size_t e) {
            float m = 0.0f;
            for (std::size_t p = b; p < e; ++p) m = std::max(m, radius[p]);
            return m;
        }, [](float a, float b) { return std::max(a, b); });
        for (const BodyState& b : s.bodies) {
            const float r = b.radius + (std::isfinite(sigmaMax) ? sigmaMax : 0.0f);
            int i0, j0, k0, i1, j1, k1;
            cells.cellOf(b.position - Vec3{r, r, r}, i0, j0, k0);
            cells.cellOf(b.position + Vec3{r, r, r}, i1, j1, k1);
            for (int k = std::max(k0, 0); k <= std::min(k1, cz - 1); ++k)
                for (int j = std::max(j0, 0); j <= std::min(j1, cy - 1); ++j)
                    for (int i = std::max(i0, 0); i <= std::min(i1, cx - 1); ++i)
                        occ[(std::size_t(k) * std::size_t(cy) + std::size_t(j)) * std::size_t(cx) + std::size_t(i)] = 1;
        }
    }
    // Point i is a corner of cells i-1 and i; those lie within one cell of an occupied cell when
    // one of the cells i-2 .. i+1 is occupied. The test separates into one pass per axis.
    // Each pass writes every output byte once: along x (inner 1) a point ORs its four cells
    // directly, along y and z whole rows are ORed, split into runs of at most 4 KB so that the
    // last pass (one outer index) also spreads over the threads.
    auto dilate = [](const std::vector<std::uint8_t>& in, int nIn, int nOut, std::size_t inner, std::size_t outer,
                     std::vector<std::uint8_t>& out) {
        out.resize(inner * std::size_t(nOut) * outer);
        constexpr std::size_t kRun = 4096;
        const std::size_t runs = (inner + kRun - 1) / kRun;  // runs of the inner index per outer one
        const std::size_t perTask = std::max<std::size_t>(std::min(inner, kRun) * std::size_t(nOut), 1);
        parallelFor(outer * runs, [&](std::size_t b, std::size_t e) {
            for (std::size_t t = b; t < e; ++t) {
                const std::size_t o = t / runs, q0 = t % runs * kRun, q1 = std::min(inner, q0 + kRun);
                const std::uint8_t* src = &in[o * std::size_t(nIn) * inner];
                std::uint8_t* dst = &out[o * std::size_t(nOut) * inner];
                for (int p = 0; p < nOut; ++p) {
                    const int c0 = std::max(p - 2, 0), c1 = std::min(p + 1, nIn - 1);  // c0 <= c1
                    std::uint8_t* d = dst + std::size_t(p) * inner;
                    if (inner == 1) {
                        std::uint8_t any = 0;
                        for (int c = c0; c <= c1; ++c) any |= src[c];
                        *d = any;
                        continue;
                    }
                    std::copy(src + std::size_t(c0) * inner + q0, src + std::size_t(c0) * inner + q1, d + q0);
                    for (int c = c0 + 1; c <= c1; ++c) {
                        const std::uint8_t* row = src + std::size_t(c) * inner;
                        for (std::size_t q = q0; q < q1; ++q) d[q] |= row[q];
                    }
                }
            }
        }, std::max<std::size_t>(1, 4096 / perTask));
    };
    std::vector<std::uint8_t>& ax = s.dilateScratch[0];
    std::vector<std::uint8_t>& ay = s.dilateScratch[1];
    dilate(occ, cx, shape.nx, 1, std::size_t(cy) * std::size_t(cz), ax);                      // nx * cy * cz
    dilate(ax, cy, shape.ny, std::size_t(shape.nx), std::size_t(cz), ay);                      // nx * ny * cz
    dilate(ay, cz, shape.nz, std::size_t(shape.nx) * std::size_t(shape.ny), 1, s.velocityComputed);  // points
}

// The core radii the velocity solve uses: the vortons' own, or under auto-mollification
// (SolverSettings::autoMollify) each raised to at least that fraction of the grid's spacing.
std::span<const float> solveRadii(State& s, const GridShape& shape) {
    const std::vector<float>& radius = s.vortons.radius;
    const float floor = mollifiedCoreRadius(s.desc.solver, shape);
    if (!(floor > 0.0f)) return radius;
    s.solveRadius.resize(radius.size());
    float* out = s.solveRadius.data();
    parallelFor(radius.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) out[p] = std::max(radius[p], floor);
    });
    return s.solveRadius;
}

}  // namespace

void velocityStage(State& s, float /*dt*/) {
    bool overBudget = false;
    const GridShape shape = domainGridShape(s, &overBudget);
    if (overBudget)
        s.warn("velocity grid: gridResolution " + std::to_string(s.desc.solver.gridResolution) +
               " needs more than 128^3 points; the grid is lowered to that budget");
    Vortons& v = s.vortons;
    if (v.size() > 0 && s.solver) {
        const std::span<const float> radii = solveRadii(s, shape);
        const bool whole = s.desc.solver.gridFill == VelocityGridFill::Whole;
        // The marking reads every tracer, in the chunks the advection moves them in; run beside
        // the rows below, one thread read them all, and the advection, writing them from both,
        // took 1.4x longer on two threads (docs/performance-history.md, fifteenth pass).
        if (!whole) markWantedPoints(s, shape);
        auto solve = [&] {
            s.solver->update({v.position, v.vorticity, radii, v.volume});
            if (whole) {
                s.solver->fillGrid(shape, s.velocityGrid);
                s.velocityComplete = true;
            } else {
                s.velocityGrid.reset(shape, Vec3{});
                s.solver->fillGridPoints(shape, s.velocityComputed, s.velocityGrid);
                s.velocityComplete = false;
            }
        };
        // The PSE rows of the diffusion, heat and buoyancy stages depend only on the vortons'
        // positions and volumes, which no stage changes between this one and the bodies stage:
        // they are built beside the solve, whose serial parts (the tree's topology and the sums
        // above its subtrees) and uneven last chunks would otherwise leave a thread idle, as
        // would the rows' own serial parts (the cell list's counting sort, the rows' prefix
        // sum). The two write their own data only (the cell list and rows; the tree and the
        // grid), so the results are those of building the rows in the diffusion stage. A stage
        // that moves vortons before the rows are read marks them stale (positionsChanged), and
        // they are built again.
        // The rows' loops all run on the thread that takes this branch (runOnThisThread), so
        // the pairs each chunk finds stay in that core's cache for the transpose, and the other
        // thread spends itself on the solve, whose grid points take no data from the rows.
        // Spread over both threads, the rows' loops took time from the solve: at 4,096 /
        // 262,144 on two threads the velocity stage 7.22-7.50 -> 7.05-7.25 ms and the step
        // 11.49-11.82 -> 11.24-11.46, five alternating runs (docs/performance-history.md,
        // eighteenth pass); at 1,000 / 50,000 no change.
        if (s.pseRowsWanted()) parallelInvoke(solve, [&] { runOnThisThread([&] { s.ensurePseWeights(); }); });
        else solve();
        const std::vector<std::uint8_t>& c = s.velocityComputed;
        s.diag.gridPointsComputed = s.velocityComplete ? shape.pointCount()
                                                       : parallelReduce(c.size(), std::size_t{0}, [&](std::size_t b, std::size_t e) {
                                                             std::size_t k = 0;
                                                             for (std::size_t i = b; i < e; ++i) k += c[i];
                                                             return k;
                                                         }, [](std::size_t a, std::size_t b) { return a + b; },
                                                         kCountGrain);
    } else {
        s.velocityGrid.reset(shape, Vec3{});
        s.velocityComplete = true;
        s.diag.gridPointsComputed = 0;
    }
    s.diag.gridPoints = shape.pointCount();
    s.gradientValid = false;
    s.gridSpacing = shape.spacing.x;
    const Vec3 wind = s.windAt(s.time);
    const std::vector<Vec3>& g = s.velocityGrid.values();
    // The CFL speed is taken from the particles as they move (advect stage); here the grid is
    // only checked for non-finite values (NaN or Inf anywhere makes the sum non-finite).
    const int finite = parallelReduce(
        g.size(), 1,
        [&](std::size_t b, std::size_t e) {
            float sum = 0.0f;
            for (std::size_t i = b; i < e; ++i) sum += 0.0f * (g[i].x + g[i].y + g[i].z);
            return sum == 0.0f ? 1 : 0;
        },
        [](int a, int b) { return a & b; }, 4096);
    if (!finite) s.warn("velocity: non-finite velocity on the grid");
    const UniformGrid<Vec3>& grid = s.velocityGrid;
    parallelFor(v.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) v.velocity[i] = grid.sample(v.position[i]) + wind;
    }, kCheapVortonGrain);
}

}  // namespace pyro::sim
