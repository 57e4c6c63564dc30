// Tracer-transfer stage, fused: every vorton's mass, temperature and fractions go to the fluid
// grid in one gather pass (vortons are binned by grid cell, then each grid point sums the
// trilinear shares of the vortons in its 8 neighbouring cells: deterministic, no atomics), and
// every tracer then samples its temperature and mass fractions in one pass, once per frame,
// its density following from its temperature.
//
// A grid point's cell volume V_c holds the vortons' share of volume sum w V and, when that is
// less than V_c, ambient fluid for the rest. Density is total mass over volume; temperature and
// mass fractions are mass-weighted; ambient fluid has T = T_amb and no fuel, flame or smoke.
#include <algorithm>
#include <cmath>

#include "pyrograph/core/lanes8.h"
#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {

void gatherFluidGrid(State& s, const GridShape& shape) {
    Vortons& v = s.vortons;
    const std::size_t n = v.size();
    const FluidSettings& fl = s.desc.fluid;
    const float rho0 = fl.ambientDensity, Ta = fl.ambientTemperature;
    // Bin vortons by the grid cell holding them (counting sort, stable).
    const int cx = std::max(shape.nx - 1, 1), cy = std::max(shape.ny - 1, 1), cz = std::max(shape.nz - 1, 1);
    const std::size_t cells = std::size_t(cx) * std::size_t(cy) * std::size_t(cz);
    std::vector<std::uint32_t>& cellOf = s.scratchIndex;
    cellOf.resize(n);
    s.binFrac.resize(n);
    parallelFor(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            int i, j, k;
            Vec3 t;
            shape.locate(v.position[p], i, j, k, t);
            cellOf[p] = std::uint32_t((std::size_t(k) * std::size_t(cy) + std::size_t(j)) * std::size_t(cx) + std::size_t(i));
            s.binFrac[p] = t;
        }
    });
    s.binStart.assign(cells + 1, 0);
    for (std::size_t p = 0; p < n; ++p) ++s.binStart[cellOf[p] + 1];
    for (std::size_t c = 0; c < cells; ++c) s.binStart[c + 1] += s.binStart[c];
    s.binOrder.resize(n);
    s.binFill.assign(s.binStart.begin(), s.binStart.end() - 1);
    for (std::size_t p = 0; p < n; ++p) s.binOrder[s.binFill[cellOf[p]]++] = std::uint32_t(p);

    s.fluidGrid.reset(shape);
    FluidSample* out = s.fluidGrid.data();
    const float Vc = shape.cellVolume();
    FluidSample ambient;
    ambient.density = rho0;
    ambient.temperature = Ta;
    // By rows of points (one (j, k) each): a point's 8 cells are 4 pairs of x-neighbours, and
    // each pair's vortons are one run of bin slots, cell i - 1's then cell i's.
    const std::size_t nx = std::size_t(shape.nx), rows = std::size_t(shape.ny) * std::size_t(shape.nz);
    parallelFor(
        rows,
        [&](std::size_t r0, std::size_t r1) {
            for (std::size_t row = r0; row < r1; ++row) {
                const int j = int(row % std::size_t(shape.ny)), k = int(row / std::size_t(shape.ny));
                for (int i = 0; i < shape.nx; ++i) {
                    const std::size_t idx = row * nx + std::size_t(i);
                    double vol = 0, mass = 0, mT = 0, mFuel = 0, mFlame = 0, mSmoke = 0;
                    for (int dk = -1; dk <= 0; ++dk)
                        for (int dj = -1; dj <= 0; ++dj) {
                            const int cj = j + dj, ck = k + dk;
                            if (cj < 0 || ck < 0 || cj >= cy || ck >= cz) continue;
                            const std::size_t cRow =
                                (std::size_t(ck) * std::size_t(cy) + std::size_t(cj)) * std::size_t(cx);
                            // Slots of cell i - 1 (if any) are [first, mid), of cell i (if any) [mid, last).
                            const std::uint32_t mid = s.binStart[cRow + std::size_t(std::min(i, cx))];
                            const std::uint32_t first = i > 0 ? s.binStart[cRow + std::size_t(i - 1)] : mid;
                            const std::uint32_t last = i < cx ? s.binStart[cRow + std::size_t(i) + 1] : mid;
                            for (std::uint32_t s0 = first; s0 < last; ++s0) {
                                const std::uint32_t p = s.binOrder[s0];
                                const Vec3 t = s.binFrac[p];
                                // This point is corner (-di, -dj, -dk) of the vorton's cell, di = -1
                                // for the slots before mid.
                                const float wx = s0 < mid ? t.x : 1 - t.x;
                                const float w = wx * (dj ? t.y : 1 - t.y) * (dk ? t.z : 1 - t.z);
                                if (w <= 0.0f) continue;
                                const float T = std::max(v.temperature[p], kMinTemperature);
                                const double wv = double(w) * v.volume[p];
                                const double wm = wv * (rho0 * Ta / T);
                                vol += wv;
                                mass += wm;
                                mT += wm * T;
                                mFuel += wm * v.fuel[p];
                                mFlame += wm * v.flame[p];
                                mSmoke += wm * v.smoke[p];
                            }
                        }
                    if (vol == 0.0) {
                        // No vorton reaches this point: ambient fluid. The general formulas below give
                        // exactly these values here (Vc rho0 is exact in double, and the temperature's
                        // quotient lies within two double ulps of Ta, which rounds back to Ta), without
                        // their five divisions.
                        out[idx] = ambient;
                        continue;
                    }
                    const double ambientVol = std::max(0.0, double(Vc) - vol);
                    const double M = mass + ambientVol * rho0;
                    FluidSample f;
                    if (M > 0.0) {
                        f.density = float(M / std::max(double(Vc), vol));
                        f.temperature = float((mT + ambientVol * rho0 * Ta) / M);
                        f.fuel = float(mFuel / M);
                        f.flame = float(mFlame / M);
                        f.smoke = float(mSmoke / M);
                    } else {
                        f.density = rho0;
                        f.temperature = Ta;
                    }
                    out[idx] = f;
                }
            }
        },
        std::max<std::size_t>(1, 128 / nx));  // rows of 128 points a chunk: a plume fills few rows
}

void tracerTransferStage(State& s, float /*dt*/) {
    // Bodies read the fluid grid every substep; without them only the tracers' samples after a
    // frame's last substep (and callers between frames) do.
    if (!s.lastSubstep && s.bodies.empty()) return;
    if (s.fluidGridAhead) s.fluidGridAhead = false;  // the kill stage gathered it, beside its cull
    else gatherFluidGrid(s, s.velocityGrid.empty() ? domainGridShape(s) : s.velocityGrid.shape());
    // Only rendering reads the tracers' scalars, so they are sampled once per frame, after its
    // last substep; the fluid grid itself is rebuilt every substep when there are bodies.
    //
    // A tracer interpolates four scalars, temperature and the three mass fractions, as one
    // padded point of 16 bytes, and its density follows from its temperature by the ideal-gas
    // law at ambient pressure, rho = rho0 T0 / T (as at emission). The grid itself obeys that
    // law at every point: a vorton of volume share w V and temperature T carries the mass
    // w V rho0 T0 / T, so sum(m T) = rho0 T0 sum(w V), and with the ambient fluid's share the
    // point's mass-weighted temperature is rho0 T0 V / M for the density M / V (V the cell
    // volume, or the vortons' volume where that is larger). The interpolated density differs
    // from rho0 T0 / (interpolated T) only by the curvature of 1/T across a cell, and the law is
    // what the buoyancy and the bodies take density to be.
    // Four floats sample as the velocity does, by x-pairs (4 loads and 9 vector operations);
    // five took eight 8-float corners (8 loads and 14 operations).
    s.fluidSampler.assign(s.fluidGrid, [](const FluidSample& f) { return TracerScalars{f.temperature, f.fuel, f.flame, f.smoke}; });
    const PaddedSampler<TracerScalars, 4>::View sampler = s.fluidSampler.view();
    const float rhoT = s.desc.fluid.ambientDensity * s.desc.fluid.ambientTemperature;  // kg K / m^3
    Tracers& tr = s.tracers;
    parallelFor(tr.size(), [&](std::size_t b, std::size_t e) {
        using lanes8::F8, lanes8::store;
        typedef PaddedSampler<TracerScalars, 4>::Lane Lane;
        const PaddedSampler<TracerScalars, 4>::View f4 = sampler;
        const Vec3* const x = tr.position.data();
        float* const T = tr.temperature.data();
        float* const fuel = tr.fuel.data();
        float* const flame = tr.flame.data();
        float* const smoke = tr.smoke.data();
        float* const density = tr.density.data();
        const F8 rhoT8 = F8{} + rhoT;
        // Whole runs of 8 find their cells together (GridCells::locateRun), and their 8 samples
        // of (T, fuel, flame, smoke) are split into 8 of each (lanes8::splitXyzw), stored as 4
        // vectors with the 8 densities (one vector division): the densities cost no second
        // pass, and the stores are 5 per run instead of 4 scalar ones per tracer.
        const std::size_t runs = (e - b) / GridCells::kRun * GridCells::kRun;
        f4.sampleRunsPaddedByRun(x + b, runs, [&](std::size_t r, const Lane (&q)[GridCells::kRun]) {
            const std::size_t p = b + r;
            F8 t8, fuel8, flame8, smoke8;
            lanes8::splitXyzw(q, t8, fuel8, flame8, smoke8);
            store(T + p, t8);
            store(fuel + p, fuel8);
            store(flame + p, flame8);
            store(smoke + p, smoke8);
            store(density + p, rhoT8 / t8);
        });
        for (std::size_t p = b + runs; p < e; ++p) {  // the rest one by one
            const TracerScalars f = f4(x[p]);
            T[p] = f.temperature;
            fuel[p] = f.fuel;
            flame[p] = f.flame;
            smoke[p] = f.smoke;
            density[p] = rhoT / f.temperature;
        }
    });
}

}  // namespace pyro::sim
