#include "pyrograph/core/parallel.h"

#include <cstring>

#include <tbb/global_control.h>

namespace pyro {

namespace {

// Bounding box of the finite points among pts[b, e). Runs of 8 points are read as 24 floats in
// three 8-lane vectors: lane l of vector c always holds component (8 c + l) mod 3, so the
// running minima and maxima are lane-wise (SIMD, no shuffles) and are sorted into x, y, z at
// the end. If the range holds a non-finite coordinate it is redone point by point, so that
// such a point is left out whole.
Box finiteBox(const Vec3* pts, std::size_t b, std::size_t e) {
    typedef float V8 __attribute__((vector_size(32)));
    static_assert(sizeof(Vec3) == 3 * sizeof(float));
    auto scalar = [&](Box box, std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i)
            if (isFinite(pts[i])) box.include(pts[i]);
        return box;
    };
    const V8 big = {1e30f, 1e30f, 1e30f, 1e30f, 1e30f, 1e30f, 1e30f, 1e30f};
    V8 lo[3] = {big, big, big}, hi[3] = {-big, -big, -big};
    V8 bad = {};  // stays 0 while every coordinate is finite (x - x is NaN for NaN and Inf)
    std::size_t i = b;
    for (; i + 8 <= e; i += 8) {
        V8 v[3];
        std::memcpy(&v, &pts[i], sizeof(v));
        for (int c = 0; c < 3; ++c) {
            bad += v[c] - v[c];
            lo[c] = v[c] < lo[c] ? v[c] : lo[c];
            hi[c] = v[c] > hi[c] ? v[c] : hi[c];
        }
    }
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
