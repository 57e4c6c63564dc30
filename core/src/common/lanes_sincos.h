// sin and cos of eight values at once, in GCC's eight-lane vectors (pyrograph/core/lanes8.h:
// one AVX register in the x86-64-v3 build), where std::sin and std::cos are a library call per
// value. Used by the turbulence force, whose eight waves are the eight lanes.
#pragma once

#include <bit>

#include "pyrograph/core/lanes8.h"

namespace pyro::lanes8 {

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // always inlined: no call passes a vector (lanes8.h)

// sin x and cos x within 2e-7 for |x| <= 1e4, each lane (checked against the library in
// test_forces). Larger |x| is clamped to 1e4 first, where the reduction below would lose digits,
// and NaN gives values in [-1, 1] that mean nothing. Cody-Waite reduction x = n pi/2 + r,
// |r| <= pi/4, with pi/2 in three parts of 8, 11 and 24 significant bits, so the first two
// products with n (|n| <= 6367) are exact; Taylor polynomials of degree 9 for sin r (remainder
// below (pi/4)^11/11! = 2e-9) and 8 for cos r (below (pi/4)^10/10! = 3e-8); the quadrant n mod 4
// from the low bits of n + 1.5 * 2^23 (no float-to-int conversion); then the quadrant's swap and
// signs by bits: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s).
[[gnu::always_inline]] inline void sinCos(F8 x, F8& sine, F8& cosine) {
    typedef unsigned U8 __attribute__((vector_size(32)));
    const F8 lo = F8{} - 1.0e4f, hi = F8{} + 1.0e4f;
    x = x < lo ? lo : x;  // lane-wise selects (a NaN lane stays NaN)
    x = x > hi ? hi : x;
    constexpr float kMagic = 12582912.0f;  // 1.5 * 2^23: adding it rounds to an integer
    const F8 shifted = x * 0.636619772367581343f + kMagic;
    const F8 n = shifted - kMagic;
    const U8 q = std::bit_cast<U8>(shifted);  // its low bits are n's (kMagic is a multiple of 4)
    const F8 r = ((x - n * 1.5703125f) - n * 4.837512969970703125e-4f) - n * 7.54978995489188216e-8f;
    const F8 r2 = r * r;
    F8 s = r2 * (1.0f / 362880.0f) - 1.0f / 5040.0f;
    s = s * r2 + 1.0f / 120.0f;
    s = s * r2 - 1.0f / 6.0f;
    s = s * r2 * r + r;
    F8 c = r2 * (1.0f / 40320.0f) - 1.0f / 720.0f;
    c = c * r2 + 1.0f / 24.0f;
    c = c * r2 - 0.5f;
    c = c * r2 + 1.0f;
    const U8 swap = U8{} - (q & 1u);  // all ones in odd quadrants
    const U8 sb = std::bit_cast<U8>(s), cb = std::bit_cast<U8>(c);
    const U8 sinBits = ((sb & ~swap) | (cb & swap)) ^ ((q & 2u) << 30);
    const U8 cosBits = ((cb & ~swap) | (sb & swap)) ^ (((q + 1u) & 2u) << 30);
    sine = std::bit_cast<F8>(sinBits);
    cosine = std::bit_cast<F8>(cosBits);
}

#pragma GCC diagnostic pop

}  // namespace pyro::lanes8
