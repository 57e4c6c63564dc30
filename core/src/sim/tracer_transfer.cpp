// Tracer-transfer stage, fused: every vorton's mass, temperature and fractions go to the fluid
// grid in one gather pass (vortons are binned by grid cell, then each grid point sums the
// trilinear shares of the vortons in its 8 neighbouring cells: deterministic, no atomics), and
// every tracer then samples all five quantities in one pass, once per frame.
//
// A grid point's cell volume V_c holds the vortons' share of volume sum w V and, when that is
// less than V_c, ambient fluid for the rest. Density is total mass over volume; temperature and
// mass fractions are mass-weighted; ambient fluid has T = T_amb and no fuel, flame or smoke.
#include <algorithm>
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {

void tracerTransferStage(State& s, float /*dt*/) {
    // Bodies read the fluid grid every substep; without them only the tracers' samples after a
    // frame's last substep (and callers between frames) do.
    if (!s.lastSubstep && s.bodies.empty()) return;
    const GridShape shape = s.velocityGrid.empty() ? domainGridShape(s) : s.velocityGrid.shape();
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
    parallelFor(
        shape.pointCount(),
        [&](std::size_t b, std::size_t e) {
            for (std::size_t idx = b; idx < e; ++idx) {
                const int i = int(idx % std::size_t(shape.nx));
                const int j = int((idx / std::size_t(shape.nx)) % std::size_t(shape.ny));
                const int k = int(idx / (std::size_t(shape.nx) * std::size_t(shape.ny)));
                double vol = 0, mass = 0, mT = 0, mFuel = 0, mFlame = 0, mSmoke = 0;
                for (int dk = -1; dk <= 0; ++dk)
                    for (int dj = -1; dj <= 0; ++dj)
                        for (int di = -1; di <= 0; ++di) {
                            const int ci = i + di, cj = j + dj, ck = k + dk;
                            if (ci < 0 || cj < 0 || ck < 0 || ci >= cx || cj >= cy || ck >= cz) continue;
                            const std::size_t c = (std::size_t(ck) * std::size_t(cy) + std::size_t(cj)) * std::size_t(cx) + std::size_t(ci);
                            for (std::uint32_t s0 = s.binStart[c]; s0 < s.binStart[c + 1]; ++s0) {
                                const std::uint32_t p = s.binOrder[s0];
                                const Vec3 t = s.binFrac[p];
                                // This point is corner (-di, -dj, -dk) of the vorton's cell.
                                const float w = (di ? t.x : 1 - t.x) * (dj ? t.y : 1 - t.y) * (dk ? t.z : 1 - t.z);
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
        },
        512);
    // Only rendering reads the tracers' scalars, so they are sampled once per frame, after its
    // last substep; the fluid grid itself is rebuilt every substep when there are bodies.
    if (!s.lastSubstep) return;
    // The five scalars are interpolated together, padded to eight floats (one 8-wide operation
    // per corner instead of five scalar ones).
    s.fluidSampler.assign(s.fluidGrid);
    const PaddedSampler<FluidSample, 8>::View sampler = s.fluidSampler.view();
    Tracers& tr = s.tracers;
    parallelFor(tr.size(), [&](std::size_t b, std::size_t e) {
        const PaddedSampler<FluidSample, 8>::View f8 = sampler;
        auto store = [&tr](std::size_t p, const FluidSample& f) {
            tr.density[p] = f.density;
            tr.temperature[p] = f.temperature;
            tr.fuel[p] = f.fuel;
            tr.flame[p] = f.flame;
            tr.smoke[p] = f.smoke;
        };
        // Whole runs of tracers find their cells together (GridCells::locateRun); the rest one by one.
        const std::size_t runs = (e - b) / GridCells::kRun * GridCells::kRun;
        f8.sampleRuns(&tr.position[b], runs, [&](std::size_t l, const FluidSample& f) { store(b + l, f); });
        for (std::size_t p = b + runs; p < e; ++p) store(p, f8(tr.position[p]));
    });
}

}  // namespace pyro::sim
