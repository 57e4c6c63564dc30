// Eight-lane float and int vectors (GCC vector extensions: one AVX register in the x86-64-v3
// build, two SSE registers in the baseline one), and eight consecutive array elements seen as
// one such vector, for the loops that take 8 points or slots at a time straight from arrays.
#pragma once

namespace pyro::lanes8 {

typedef float F8 __attribute__((vector_size(32)));
typedef int I8 __attribute__((vector_size(32)));

namespace detail {
// The same vectors at the alignment of their elements, and allowed to alias them. The lower
// alignment is given to a typedef of the vector type, not in the vector's own declaration:
// clang ignores an `aligned` below the vector's size there and emits aligned loads (movaps),
// which fault on the unaligned addresses these views are made for (GCC honours both forms).
typedef F8 F8u __attribute__((aligned(alignof(float)), may_alias));
typedef I8 I8u __attribute__((aligned(alignof(int)), may_alias));
}  // namespace detail

// p[0 .. 8) read as one vector, or v written there (at any alignment). The load goes through a
// pointer to the under-aligned type: clang drops that alignment from a reference to it, and
// a function that returned one (as these did) compiled to aligned loads under clang.
// Always inlined: core is built for AVX in the release preset and its callers may not be, and
// an out-of-line copy would pass the vector differently in the two (the ABI change GCC's
// -Wpsabi notes, silenced here for that reason: no call is ever made).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
[[gnu::always_inline]] inline F8 load(const float* p) { return *reinterpret_cast<const detail::F8u*>(p); }
[[gnu::always_inline]] inline I8 load(const int* p) { return *reinterpret_cast<const detail::I8u*>(p); }
[[gnu::always_inline]] inline void store(float* p, const F8& v) { *reinterpret_cast<detail::F8u*>(p) = v; }
[[gnu::always_inline]] inline void store(int* p, const I8& v) { *reinterpret_cast<detail::I8u*>(p) = v; }
#pragma GCC diagnostic pop

// The x, y and z of 8 consecutive 3-float records at p (24 floats, e.g. Vec3 p[0 .. 8)), one
// vector each: six 4-float loads paired into three vectors, then five shuffles within their
// 4-float halves (vshufps). A general two-vector shuffle per output took 22 instructions
// (GCC lowers each to two permutes and a blend, with their index vectors).
inline void splitXyz(const float* p, F8& x, F8& y, F8& z) {
    typedef float F4a __attribute__((vector_size(16)));
    typedef F4a F4 __attribute__((aligned(alignof(float)), may_alias));  // see detail::F8u
    const F4* q = reinterpret_cast<const F4*>(p);
    // Records 0-3 in the low halves, 4-7 in the high ones:
    // m03 = x0 y0 z0 x1 | x4 y4 z4 x5, m14 = y1 z1 x2 y2 | y5 z5 x6 y6, m25 = z2 x3 y3 z3 | z6 x7 y7 z7
    const F8 m03 = __builtin_shufflevector(q[0], q[3], 0, 1, 2, 3, 4, 5, 6, 7);
    const F8 m14 = __builtin_shufflevector(q[1], q[4], 0, 1, 2, 3, 4, 5, 6, 7);
    const F8 m25 = __builtin_shufflevector(q[2], q[5], 0, 1, 2, 3, 4, 5, 6, 7);
    const F8 xy = __builtin_shufflevector(m14, m25, 2, 3, 9, 10, 6, 7, 13, 14);  // x2 y2 x3 y3 | x6 y6 x7 y7
    const F8 yz = __builtin_shufflevector(m03, m14, 1, 2, 8, 9, 5, 6, 12, 13);   // y0 z0 y1 z1 | y4 z4 y5 z5
    x = __builtin_shufflevector(m03, xy, 0, 3, 8, 10, 4, 7, 12, 14);
    y = __builtin_shufflevector(yz, xy, 0, 2, 9, 11, 4, 6, 13, 15);
    z = __builtin_shufflevector(yz, m25, 1, 3, 8, 11, 5, 7, 12, 15);
}

// Eight 4-float records r[0 .. 8) as their four fields, one vector each (a = the records'
// first floats, ..., d = their fourth): the records paired into four vectors (0 with 4, 1
// with 5, ...), then a 4 x 4 transpose within each half (unpcklps / unpckhps, then unpcklpd /
// unpckhpd): twelve shuffles.
typedef float F4 __attribute__((vector_size(16)));
inline void splitXyzw(const F4 (&r)[8], F8& a, F8& b, F8& c, F8& d) {
    const F8 p0 = __builtin_shufflevector(r[0], r[4], 0, 1, 2, 3, 4, 5, 6, 7);
    const F8 p1 = __builtin_shufflevector(r[1], r[5], 0, 1, 2, 3, 4, 5, 6, 7);
    const F8 p2 = __builtin_shufflevector(r[2], r[6], 0, 1, 2, 3, 4, 5, 6, 7);
    const F8 p3 = __builtin_shufflevector(r[3], r[7], 0, 1, 2, 3, 4, 5, 6, 7);
    const F8 u0 = __builtin_shufflevector(p0, p1, 0, 8, 1, 9, 4, 12, 5, 13);   // a0 a1 b0 b1 | a4 a5 b4 b5
    const F8 u1 = __builtin_shufflevector(p0, p1, 2, 10, 3, 11, 6, 14, 7, 15); // c0 c1 d0 d1 | c4 c5 d4 d5
    const F8 u2 = __builtin_shufflevector(p2, p3, 0, 8, 1, 9, 4, 12, 5, 13);   // a2 a3 b2 b3 | a6 a7 b6 b7
    const F8 u3 = __builtin_shufflevector(p2, p3, 2, 10, 3, 11, 6, 14, 7, 15); // c2 c3 d2 d3 | c6 c7 d6 d7
    a = __builtin_shufflevector(u0, u2, 0, 1, 8, 9, 4, 5, 12, 13);
    b = __builtin_shufflevector(u0, u2, 2, 3, 10, 11, 6, 7, 14, 15);
    c = __builtin_shufflevector(u1, u3, 0, 1, 8, 9, 4, 5, 12, 13);
    d = __builtin_shufflevector(u1, u3, 2, 3, 10, 11, 6, 7, 14, 15);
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
