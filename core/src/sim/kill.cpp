// Kill stage: remove particles past their lifetime, beyond the escape radius, or whose state
// is no longer finite (vortons every substep, tracers once per frame); compaction keeps the
// survivors' order (a parallel gather into spare storage, then a swap, so no allocation once
// warmed up; a block copy when the survivors are one run).
#include <algorithm>
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {
namespace {

// Survivor indices, in order, from a keep predicate evaluated per chunk in parallel.
template <class Keep>
std::size_t survivors(std::size_t n, std::vector<std::uint32_t>& out, Keep&& keep) {
    constexpr std::size_t grain = 4096;
    const std::size_t chunks = (n + grain - 1) / grain;
    std::vector<std::uint32_t> counts(chunks + 1, 0);
    out.resize(n);
    parallelFor(
        chunks,
        [&](std::size_t c0, std::size_t c1) {
            for (std::size_t c = c0; c < c1; ++c) {
                std::uint32_t k = 0;
                for (std::size_t i = c * grain; i < std::min(n, (c + 1) * grain); ++i)
                    if (keep(i)) out[c * grain + k++] = std::uint32_t(i);
                counts[c + 1] = k;
            }
        },
        1);
    std::size_t total = 0;
    for (std::size_t c = 0; c < chunks; ++c) {  // close the gaps between chunks, in order
        const std::size_t k = counts[c + 1];
        for (std::size_t j = 0; j < k; ++j) out[total + j] = out[c * grain + j];
        total += k;
    }
    out.resize(total);
    return total;
}

template <class P>
void compact(P& particles, P& spare, const std::vector<std::uint32_t>& keep) {
    const std::size_t m = keep.size();
    spare.resize(m);
    // Usually only the oldest die, and they sit at the front: the survivors are then one run,
    // copied as a block (no index per element).
    const bool oneRun = m > 0 && std::size_t(keep[m - 1] - keep[0]) + 1 == m;
    const std::size_t first = oneRun ? keep[0] : 0;
    auto gather = [&](auto& src, auto& dst) {
        parallelFor(m, [&](std::size_t b, std::size_t e) {
            if (oneRun) {
                std::copy(src.begin() + std::ptrdiff_t(first + b), src.begin() + std::ptrdiff_t(first + e),
                          dst.begin() + std::ptrdiff_t(b));
            } else {
                for (std::size_t i = b; i < e; ++i) dst[i] = src[keep[i]];
            }
        });
    };
    // Walk both objects' fields in the same order (forEachField lists them once).
    std::vector<void*> dstFields;
    spare.forEachField([&](auto& f) { dstFields.push_back(&f); });
    std::size_t idx = 0;
    particles.forEachField([&](auto& f) {
        using V = std::remove_reference_t<decltype(f)>;
        gather(f, *static_cast<V*>(dstFields[idx++]));
    });
    std::swap(particles, spare);
}

}  // namespace

void killStage(State& s, float /*dt*/) {
    const float esc2 = s.desc.solver.escapeRadius * s.desc.solver.escapeRadius;
    const float vMax = s.desc.lifetime.vortonMaxAge, tMax = s.desc.lifetime.tracerMaxAge;
    Vortons& v = s.vortons;
    const std::size_t nv = v.size();
    const std::size_t keptV = survivors(nv, s.scratchIndex, [&](std::size_t i) {
        if (vMax > 0.0f && v.age[i] > vMax) return false;
        const Vec3 x = v.position[i];
        return isFinite(x) && lengthSquared(x) <= esc2 && isFinite(v.vorticity[i]) && std::isfinite(v.temperature[i]);
    });
    if (keptV != nv) {
        compact(v, s.spareVortons, s.scratchIndex);
        s.positionsChanged();
    }
    // Tracers are passive: nothing reads them between substeps but advection, so they are culled
    // once per frame, after the last substep (each cull moves every surviving tracer, and the
    // oldest, which die first, sit at the front).
    if (!s.lastSubstep) return;
    Tracers& t = s.tracers;
    const std::size_t nt = t.size();
    const std::size_t keptT = survivors(nt, s.scratchIndex, [&](std::size_t i) {
        if (tMax > 0.0f && t.age[i] > tMax) return false;
        const Vec3 x = t.position[i];
        return isFinite(x) && lengthSquared(x) <= esc2;
    });
    if (keptT != nt) compact(t, s.spareTracers, s.scratchIndex);
}

}  // namespace pyro::sim
