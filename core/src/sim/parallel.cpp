#include "pyrograph/core/parallel.h"

#include <tbb/global_control.h>

#include "pyrograph/core/lanes8.h"

namespace pyro {

namespace {

// Bounding box of the finite points among pts[b, e). Runs of 8 points are read as 24 floats in
// three 8-lane vectors: lane l of vector c always holds component (8 c + l) mod 3, so the
// running minima and maxima are lane-wise (SIMD, no shuffles) and are sorted into x, y, z at
// the end. If the range holds a non-finite coordinate it is redone point by point, so that
// such a point is left out whole.
// The three vectors are read with unaligned vector loads straight from the points, and the six
// running vectors are plain locals: a memcpy into an array compiled to 16-byte stores then a
// 32-byte load of them (a stalled store-to-load forward every run), and an array of running
// vectors stayed on the stack; the pass took 5 cycles per point.
Box finiteBox(const Vec3* pts, std::size_t b, std::size_t e) {
    using V8 = lanes8::F8;
    static_assert(sizeof(Vec3) == 3 * sizeof(float));
    auto scalar = [&](Box box, std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i)
            if (isFinite(pts[i])) box.include(pts[i]);
        return box;
    };
    const V8 big = {1e30f, 1e30f, 1e30f, 1e30f, 1e30f, 1e30f, 1e30f, 1e30f};
    V8 lo0 = big, lo1 = big, lo2 = big, hi0 = -big, hi1 = -big, hi2 = -big;
    V8 bad = {};  // stays 0 while every coordinate is finite (x - x is NaN for NaN and Inf)
    std::size_t i = b;
    for (; i + 8 <= e; i += 8) {
        const float* f = &pts[i].x;
        const V8 v0 = lanes8::load(f);
        const V8 v1 = lanes8::load(f + 8);
        const V8 v2 = lanes8::load(f + 16);
        bad += (v0 - v0) + (v1 - v1) + (v2 - v2);
        lo0 = v0 < lo0 ? v0 : lo0;
        lo1 = v1 < lo1 ? v1 : lo1;
        lo2 = v2 < lo2 ? v2 : lo2;
        hi0 = v0 > hi0 ? v0 : hi0;
        hi1 = v1 > hi1 ? v1 : hi1;
        hi2 = v2 > hi2 ? v2 : hi2;
    }
    const V8 lo[3] = {lo0, lo1, lo2}, hi[3] = {hi0, hi1, hi2};
    for (int l = 0; l < 8; ++l)
        if (bad[l] != 0.0f) return scalar(Box{}, b, e);
    Box box;
    for (int c = 0; c < 3; ++c)
        for (int l = 0; l < 8; ++l) {
            const int axis = (8 * c + l) % 3;
            box.min[axis] = std::min(box.min[axis], lo[c][l]);
            box.max[axis] = std::max(box.max[axis], hi[c][l]);
        }
    return scalar(box, i, e);
}

}  // namespace

Box finiteBounds(std::span<const Vec3> points) {
    return parallelReduce(
        points.size(), Box{}, [&](std::size_t b, std::size_t e) { return finiteBox(points.data(), b, e); },
        [](Box a, const Box& b) { a.include(b); return a; });
}

ThreadLimit::ThreadLimit(int threads) {
    if (threads > 0)
        control_ = new tbb::global_control(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
}

ThreadLimit::~ThreadLimit() { delete static_cast<tbb::global_control*>(control_); }

int ThreadLimit::available() {
    return int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

}  // namespace pyro
