// Kill stage: remove particles past their lifetime, beyond the escape radius, or whose state
// is no longer finite (vortons every substep, tracers once per frame); compaction keeps the
// survivors' order (a parallel gather into spare storage, then a swap, so no allocation once
// warmed up; when the survivors are one run, as when only the oldest die, an in-place shift of
// each field, with no index list).
//
// The stage runs before the tracer transfer, which writes every tracer's five fluid scalars
// anew after a frame's last substep. When that transfer follows in the pipeline, the cull does
// not move those scalars (20 of a tracer's 52 bytes): the transfer overwrites them before
// anything reads them. Dead vortons likewise no longer reach the fluid grid. When the transfer
// comes directly after this stage, the stage also gathers the culled vortons onto the transfer's
// fluid grid, beside the tracers' cull (so its time includes the gather's).
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "pyrograph/core/lanes8.h"
#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {
namespace {

// The particles a keep predicate keeps, evaluated per chunk in parallel. Usually only the oldest
// die, and they sit at the front: the survivors are then one run [first, first + count) and no
// index list is written. Otherwise `index` lists them in order.
struct Survivors {
    std::size_t count = 0;
    bool oneRun = true;
    std::size_t first = 0;
    std::vector<std::uint32_t>* index = nullptr;
};

// A keep predicate for 8 particles at once that says only whether all 8 are kept: the
// default, for predicates without one, always says "ask each".
struct NoBlockTest {
    bool operator()(std::size_t) const { return false; }
};

// keepAll8(i), for i a multiple of 8 with i + 8 <= n, is true only when keep(i .. i + 7) all
// are (false sends the block to keep() particle by particle).
template <class Keep, class KeepAll8 = NoBlockTest>
Survivors survivors(std::size_t n, std::vector<std::uint32_t>& index, Keep&& keep, KeepAll8&& keepAll8 = {}) {
    constexpr std::size_t grain = 4096;
    static_assert(grain % 8 == 0);
    const std::size_t chunks = (n + grain - 1) / grain;
    struct Chunk {
        std::uint32_t count = 0, first = 0, last = 0;  // kept in this chunk: how many, the first and last index
    };
    std::vector<Chunk> chunk(chunks);
    // First pass: per chunk, how many are kept and the first and last kept index, without a
    // branch per particle. Only when the survivors are not one run does a second pass list them.
    parallelFor(
        chunks,
        [&](std::size_t c0, std::size_t c1) {
            for (std::size_t c = c0; c < c1; ++c) {
                std::uint32_t k = 0, first = 0, last = 0;
                const std::size_t e = std::min(n, (c + 1) * grain);
                for (std::size_t i0 = c * grain; i0 < e; i0 += 8) {
                    if (i0 + 8 <= e && keepAll8(i0)) {
                        first = k == 0 ? std::uint32_t(i0) : first;
                        last = std::uint32_t(i0 + 7);
                        k += 8;
                        continue;
                    }
                    for (std::size_t i = i0; i < std::min(e, i0 + 8); ++i) {
                        const std::uint32_t kept = std::uint32_t(keep(i));
                        first = k == 0 && kept ? std::uint32_t(i) : first;
                        last = kept ? std::uint32_t(i) : last;
                        k += kept;
                    }
                }
                chunk[c] = {k, first, last};
            }
        },
        1);
    Survivors r;
    r.index = &index;
    std::vector<std::size_t> offset(chunks + 1, 0);
    bool any = false;
    std::size_t lo = 0, hi = 0;
    for (std::size_t c = 0; c < chunks; ++c) {
        offset[c + 1] = offset[c] + chunk[c].count;
        if (chunk[c].count == 0) continue;
        if (!any) lo = chunk[c].first;
        hi = chunk[c].last;
        any = true;
    }
    r.count = offset[chunks];
    r.first = lo;
    r.oneRun = !any || hi - lo + 1 == r.count;
    if (r.oneRun) return r;
    index.resize(r.count);
    parallelFor(
        chunks,
        [&](std::size_t c0, std::size_t c1) {
            for (std::size_t c = c0; c < c1; ++c) {
                std::uint32_t* out = index.data() + offset[c];
                for (std::size_t i = c * grain; i < std::min(n, (c + 1) * grain); ++i)
                    if (keep(i)) *out++ = std::uint32_t(i);
            }
        },
        1);
    return r;
}

// Moves the survivors of `particles` into `spare` and swaps the two. Fields for which
// `moved(field)` is false are resized but not copied (their values are stale until rewritten).
template <class P, class Moved>
void compact(P& particles, P& spare, const Survivors& keep, Moved&& moved) {
    const std::size_t m = keep.count;
    if (keep.oneRun) {
        // The survivors are one run [first, first + m): each moved field is shifted down in place
        // (f[i] = f[i + first]), then every field is cut to m. In place the stores land on lines
        // the shift has just read (the run moves by only the dead, a few per mille of it), where
        // copying into the spare arrays made every store fetch a line first.
        // The shift runs by ranges of positions, every field of a range in one task, so that a
        // thread moves the tracers it has just advected (the loops split the same ranges the same
        // way) instead of whole fields, half of whose lines the other core holds: one field per
        // task ran 1.5x slower on two threads than on one (docs/performance-history.md, fourteenth pass).
        // Range k writes [b_k, e_k) from [b_k + first, e_k + first), and range k + 1 overwrites
        // the first `first` of those; so each range first saves that tail, and once every range
        // has, shifts the rest of its own and writes the tail behind it. Ranges hold 8,192
        // positions, or the dead if more died (a burst), so that only the next range ever
        // overwrites what a range reads.
        const std::size_t first = keep.first;
        const std::size_t range = std::max<std::size_t>(8192, first);
        const std::size_t ranges = first > 0 ? (m + range - 1) / range : 0;
        std::vector<std::function<void(std::size_t)>> save, shift;
        particles.forEachField([&](auto& f) {
            if (ranges == 0 || !moved(f)) return;
            using T = typename std::decay_t<decltype(f)>::value_type;
            auto tail = std::make_shared<std::vector<T>>(ranges * first);
            save.push_back([&f, tail, first, m, range](std::size_t k) {
                const std::size_t e = std::min(m, (k + 1) * range);
                std::copy_n(f.begin() + std::ptrdiff_t(e), first, tail->begin() + std::ptrdiff_t(k * first));
            });
            shift.push_back([&f, tail, first, m, range](std::size_t k) {
                const std::size_t b = k * range, e = std::min(m, (k + 1) * range);
                if (e - b > first)
                    std::copy(f.begin() + std::ptrdiff_t(b + first), f.begin() + std::ptrdiff_t(e), f.begin() + std::ptrdiff_t(b));
                const std::size_t from = e - b > first ? 0 : first - (e - b);  // a last range shorter than first
                std::copy(tail->begin() + std::ptrdiff_t(k * first + from), tail->begin() + std::ptrdiff_t((k + 1) * first),
                          f.begin() + std::ptrdiff_t(e - (first - from)));
            });
        });
        for (auto* phase : {&save, &shift})
            parallelFor(ranges, [&](std::size_t k0, std::size_t k1) {
                for (std::size_t k = k0; k < k1; ++k)
                    for (auto& fn : *phase) fn(k);
            }, 1);
        particles.forEachField([m](auto& f) { f.resize(m); });
        return;
    }
    spare.resize(m);
    const std::uint32_t* index = keep.index->data();
    auto gather = [&](auto& src, auto& dst) {
        parallelFor(m, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) dst[i] = src[index[i]];
        });
    };
    // Walk both objects' fields in the same order (forEachField lists them once).
    std::vector<void*> dstFields;
    spare.forEachField([&](auto& f) { dstFields.push_back(&f); });
    std::size_t idx = 0;
    particles.forEachField([&](auto& f) {
        using V = std::remove_reference_t<decltype(f)>;
        V& dst = *static_cast<V*>(dstFields[idx++]);
        if (moved(f)) gather(f, dst);
    });
    std::swap(particles, spare);
}

// True when the tracer transfer runs after the kill stage in `stages` (it then resamples every
// tracer's scalars in the same substep).
bool transferFollows(const std::vector<StageId>& stages) {
    const auto kill = std::find(stages.begin(), stages.end(), StageId::Kill);
    return kill != stages.end() && std::find(kill, stages.end(), StageId::TracerTransfer) != stages.end();
}

// True when every kill stage in `stages` is followed directly by the tracer transfer (nothing
// can change the vortons between the two).
bool transferIsNext(const std::vector<StageId>& stages) {
    bool any = false;
    for (std::size_t i = 0; i < stages.size(); ++i) {
        if (stages[i] != StageId::Kill) continue;
        if (i + 1 == stages.size() || stages[i + 1] != StageId::TracerTransfer) return false;
        any = true;
    }
    return any;
}

}  // namespace

void killStage(State& s, float /*dt*/) {
    const float esc2 = s.desc.solver.escapeRadius * s.desc.solver.escapeRadius;
    const float vMax = s.desc.lifetime.vortonMaxAge, tMax = s.desc.lifetime.tracerMaxAge;
    Vortons& v = s.vortons;
    auto cullVortons = [&] {
        const std::size_t nv = v.size();
        const Survivors keptV = survivors(nv, s.scratchIndex, [&](std::size_t i) {
            if (vMax > 0.0f && v.age[i] > vMax) return false;
            const Vec3 x = v.position[i];
            return isFinite(x) && lengthSquared(x) <= esc2 && isFinite(v.vorticity[i]) && std::isfinite(v.temperature[i]);
        });
        if (keptV.count != nv) {
            compact(v, s.spareVortons, keptV, [](const auto&) { return true; });
            s.positionsChanged();
        }
    };
    // Tracers are passive: nothing reads them between substeps but advection, so they are culled
    // once per frame, after the last substep (each cull moves every surviving tracer, and the
    // oldest, which die first, sit at the front).
    if (!s.lastSubstep) {
        cullVortons();
        return;
    }
    Tracers& t = s.tracers;
    auto cullTracers = [&] {
        const std::size_t nt = t.size();
        // One expression without branches (the scan runs over every tracer): a non-finite
        // position fails the distance test (NaN compares false, an infinite coordinate gives
        // r^2 = inf), as does a finite one whose r^2 overflows, which lies far beyond any escape
        // radius (<= 1e6 m).
        const float ageLimit = tMax > 0.0f ? tMax : INFINITY;
        // Eight at a time (the same comparisons on lanes) where all eight are kept, as nearly
        // all are.
        const lanes8::F8 zero{}, age8 = zero + ageLimit, esc8 = zero + esc2;
        const float* const age = t.age.data();
        const float* const position = reinterpret_cast<const float*>(t.position.data());  // Vec3 = 3 floats
        const Survivors keptT = survivors(
            nt, s.tracerScratchIndex,
            [&](std::size_t i) { return (t.age[i] <= ageLimit) & (lengthSquared(t.position[i]) <= esc2); },
            [=](std::size_t i) {
                lanes8::F8 r2;
                lanes8::lengthSquaredXyz(position + 3 * i, r2);
                return lanes8::allOf((lanes8::load(age + i) <= age8) & (r2 <= esc8));
            });
        if (keptT.count == nt) return;
        const bool resampled = transferFollows(s.desc.stages);
        compact(t, s.spareTracers, keptT, [&](const auto& field) {
            const void* f = &field;
            const bool scalar = f == &t.density || f == &t.temperature || f == &t.fuel || f == &t.flame || f == &t.smoke;
            return !(resampled && scalar);
        });
    };
    // The two populations are culled at once (each with its own index list and spare storage):
    // at 1,000 vortons the vortons' cull is one chunk, which the other thread spends on tracers.
    // When the tracer transfer comes next, the culled vortons are also gathered onto its fluid
    // grid beside the tracers' cull, which moves memory and gains little from a second thread.
    // The gather reads only vortons and the velocity grid's shape, which the tracers' cull does
    // not touch, so the grid is the one the transfer would gather.
    const bool gather = !s.velocityGrid.empty() && transferIsNext(s.desc.stages);
    parallelInvoke(
        [&] {
            cullVortons();
            if (!gather) return;
            gatherFluidGrid(s, s.velocityGrid.shape());
            s.fluidGridAhead = true;
        },
        cullTracers);
}

}  // namespace pyro::sim
