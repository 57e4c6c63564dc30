// The one shared parallel-loop helper of core, and a deterministic reduction.
//
// Determinism rule: chunk boundaries depend only on the element count and the grain,
// never on the number of threads, and reductions combine per-chunk partial results in
// chunk order. So a stage run on 1 or N threads produces bitwise identical results.
#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/partitioner.h>

#include "pyrograph/core/vec3.h"

namespace pyro {

// Default number of elements per chunk for per-particle loops.
inline constexpr std::size_t kDefaultGrain = 2048;
// Elements per chunk for per-vorton loops: vortons are few (hundreds to tens of thousands) and
// each costs much more than a tracer (a neighbour sum, a matrix exponential, a reaction rate's
// exponentials, a grid sample and its gradient), so a scene of 1,000 vortons still splits over
// the threads.
inline constexpr std::size_t kVortonGrain = 128;
// Elements per chunk for cheap per-vorton loops (a grid sample and a move: 10-20 ns a vorton),
// about 10 us a chunk. With chunks of 128 such a loop over 1,000 vortons ran slower on two
// threads than on one (fork-join, and reading lines the other core had just written), measured
// frame by frame in one run (docs/performance-history.md, fourteenth pass).
inline constexpr std::size_t kCheapVortonGrain = 1024;

namespace detail {
// Nesting depth of runOnThisThread() on the calling thread (0: loops may spread).
inline thread_local int onThisThread = 0;
}  // namespace detail

// Calls body(begin, end) for disjoint chunks covering [0, count), in parallel.
// The chunking is fixed (simple_partitioner halves ranges down to <= grain).
template <class Body>
void parallelFor(std::size_t count, Body&& body, std::size_t grain = kDefaultGrain) {
    if (count == 0) return;
    if (grain == 0) grain = 1;
    if (count <= grain || detail::onThisThread > 0) {  // one chunk, or runOnThisThread: here, in turn
        for (std::size_t b = 0; b < count; b += grain) body(b, b + grain < count ? b + grain : count);
        return;
    }
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, count, grain),
        [&body](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); },
        tbb::simple_partitioner());
}

// Runs a() and b() at once: two independent pieces of work, each of which may run parallel
// loops of its own. Serial stretches of one (a sort, a tree's topology) then leave the other
// threads to the other's loops instead of idle. Each result is what it would be alone, so the
// determinism rule holds if a and b share no data they write.
template <class A, class B>
void parallelInvoke(A&& a, B&& b) {
    if (detail::onThisThread > 0) {
        a();
        b();
        return;
    }
    tbb::parallel_invoke(std::forward<A>(a), std::forward<B>(b));
}

// Runs f() with every parallelFor, parallelReduce and parallelInvoke it makes on the calling
// thread run there, one chunk after another: for a branch of parallelInvoke whose data should
// stay in one core's cache while the other branch spreads over the rest. Results are the same
// (the determinism rule: chunks do not depend on the threads).
template <class F>
void runOnThisThread(F&& f) {
    struct Scope {
        Scope() { ++detail::onThisThread; }
        ~Scope() { --detail::onThisThread; }
    } scope;
    f();
}

// Deterministic reduction: chunk c covers [c*grain, min((c+1)*grain, count)); each chunk's
// partial result is computed by chunkFn(begin, end) in parallel, then partials are combined
// left to right with combine(acc, partial). Result is independent of the thread count.
template <class T, class ChunkFn, class Combine>
T parallelReduce(std::size_t count, T identity, ChunkFn&& chunkFn, Combine&& combine,
                 std::size_t grain = kDefaultGrain) {
    if (count == 0) return identity;
    if (grain == 0) grain = 1;
    const std::size_t chunks = (count + grain - 1) / grain;
    std::vector<T> partial(chunks, identity);
    parallelFor(
        chunks,
        [&](std::size_t c0, std::size_t c1) {
            for (std::size_t c = c0; c < c1; ++c) {
                const std::size_t b = c * grain;
                const std::size_t e = b + grain < count ? b + grain : count;
                partial[c] = chunkFn(b, e);
            }
        },
        1);
    T acc = std::move(identity);
    for (auto& p : partial) acc = combine(std::move(acc), p);
    return acc;
}

// Bounding box of the finite points (a point with a NaN or infinite coordinate is left out
// whole): a parallelReduce whose chunks take 8 points at a time in SIMD. Empty if none is finite.
Box finiteBounds(std::span<const Vec3> points);

// Limits the number of worker threads for its lifetime (0 = leave TBB's default).
class ThreadLimit {
public:
    explicit ThreadLimit(int threads);
    ~ThreadLimit();
    ThreadLimit(const ThreadLimit&) = delete;
    ThreadLimit& operator=(const ThreadLimit&) = delete;
    static int available();  // threads TBB would use now

private:
    void* control_ = nullptr;  // tbb::global_control, kept out of this header
};

}  // namespace pyro
