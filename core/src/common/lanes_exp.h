// e^x as straight-line arithmetic, for loops the compiler turns into SIMD code (std::exp is a
// library call per value). Shared by the treecode's Gaussian lanes and the PSE neighbour rows.
#pragma once

#include <algorithm>
#include <bit>

namespace pyro {

// e^x for x <= 0 (within 1.5 ulp over [-9, 0], the PSE kernel's range, bound and check in
// test_pse; returns 0 below -87): Cody-Waite reduction x = n ln2 + r, |r| <= ln2/2 (ln2 in two
// parts, the first with 11 significant bits, so n * 0.693145751953125 is exact), the degree-7
// Taylor polynomial for e^r (remainder below |r|^8/8! = 5e-9) and 2^n by exponent bits.
[[gnu::always_inline]] inline float lanesExpNeg(float x0) {
    // Clamp to -87 on the bit pattern: for x <= 0 a more negative float has a larger unsigned
    // pattern (+0 the smallest, -0 next), so min() of the patterns is max() of the values. (A
    // float compare here stops GCC from vectorising the loops that call this.)
    const float x = std::bit_cast<float>(std::min(std::bit_cast<unsigned>(x0), std::bit_cast<unsigned>(-87.0f)));
    constexpr float kMagic = 12582912.0f;  // 1.5 * 2^23: adding it rounds to an integer
    const float n = (x * 1.44269504088896341f + kMagic) - kMagic;
    const float r = (x - n * 0.693145751953125f) - n * 1.42860682030941723e-6f;
    float p = 1.0f / 5040.0f;
    p = p * r + 1.0f / 720.0f;
    p = p * r + 1.0f / 120.0f;
    p = p * r + 1.0f / 24.0f;
    p = p * r + 1.0f / 6.0f;
    p = p * r + 0.5f;
    p = p * r + 1.0f;
    p = p * r + 1.0f;
    const int e = (int(n) + 127) << 23;
    return p * std::bit_cast<float>(e);
}

}  // namespace pyro
