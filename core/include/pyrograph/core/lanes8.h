// Eight-lane float and int vectors (GCC vector extensions: one AVX register in the x86-64-v3
// build, two SSE registers in the baseline one), and eight consecutive array elements seen as
// one such vector, for the loops that take 8 points or slots at a time straight from arrays.
#pragma once

namespace pyro::lanes8 {

typedef float F8 __attribute__((vector_size(32)));
typedef int I8 __attribute__((vector_size(32)));

namespace detail {
// The same vectors at the alignment of their elements, and allowed to alias them.
typedef float F8u __attribute__((vector_size(32), aligned(alignof(float)), may_alias));
typedef int I8u __attribute__((vector_size(32), aligned(alignof(int)), may_alias));
}  // namespace detail

// p[0 .. 8) as one vector, to read or assign (at any alignment). References, not values: core
// is built for AVX in the release preset and its callers may not be, and a function that
// passed such a vector by value would pass it differently in the two.
inline const detail::F8u& at(const float* p) { return *reinterpret_cast<const detail::F8u*>(p); }
inline detail::F8u& at(float* p) { return *reinterpret_cast<detail::F8u*>(p); }
inline const detail::I8u& at(const int* p) { return *reinterpret_cast<const detail::I8u*>(p); }
inline detail::I8u& at(int* p) { return *reinterpret_cast<detail::I8u*>(p); }

// The x, y and z of 8 consecutive 3-float records at p (24 floats, e.g. Vec3 p[0 .. 8)), one
// vector each: three loads and six two-vector shuffles.
inline void splitXyz(const float* p, F8& x, F8& y, F8& z) {
    // a = x0 y0 z0 x1 y1 z1 x2 y2 | b = z2 x3 y3 z3 x4 y4 z4 x5 | c = y5 z5 x6 y6 z6 x7 y7 z7
    const F8 a = at(p), b = at(p + 8), c = at(p + 16);
    x = __builtin_shuffle(__builtin_shuffle(a, b, I8{0, 3, 6, 9, 12, 15, 0, 0}), c, I8{0, 1, 2, 3, 4, 5, 10, 13});
    y = __builtin_shuffle(__builtin_shuffle(a, b, I8{1, 4, 7, 10, 13, 0, 0, 0}), c, I8{0, 1, 2, 3, 4, 8, 11, 14});
    z = __builtin_shuffle(__builtin_shuffle(a, b, I8{2, 5, 8, 11, 14, 0, 0, 0}), c, I8{0, 1, 2, 3, 4, 9, 12, 15});
}

// The squared lengths of those 8 records, x^2 + y^2 + z^2 in that order (as lengthSquared of
// a Vec3 computes them), into q.
inline void lengthSquaredXyz(const float* p, F8& q) {
    F8 x, y, z;
    splitXyz(p, x, y, z);
    q = x * x + y * y + z * z;
}

// True when every lane of a comparison's result (each lane 0 or -1) is set: the AND of its
// four 64-bit halves of lane pairs is all ones. Four extracts and three ANDs, where lane by
// lane it took eight extracts and seven.
inline bool allOf(const I8& m) {
    typedef long long Q4 __attribute__((vector_size(32)));
    const Q4 q = reinterpret_cast<Q4>(m);
    return (q[0] & q[1] & q[2] & q[3]) == -1;
}

}  // namespace pyro::lanes8
