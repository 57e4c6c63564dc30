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

}  // namespace pyro::lanes8
