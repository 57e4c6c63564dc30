// Inline, float, branch-light forms of the regularised Biot-Savart kernels for inner loops.
//
// Every kernel is a radial smoothing function zeta(rho) of rho = |r|/sigma with unit integral.
// Smoothing the singular Biot-Savart law with it gives
//     u(r) = K(rho) (alpha x r) / (4 pi |r|^3),   K(rho) = 4 pi * int_0^rho zeta(s) s^2 ds,
// and the vector potential psi(r) = alpha * g(rho) / (4 pi sigma) with g(rho) -> 1/rho far away.
// The loops below use q(rho^2) = K(rho) / rho^3, which is finite at rho = 0, so that
//     u = q * (alpha x r) / (4 pi sigma^3).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <utility>

#include "common/lanes_exp.h"
#include "pyrograph/core/description.h"

namespace pyro::velocity_detail {

inline constexpr float kInv4Pi = 0.0795774715459476678f;  // 1 / (4 pi)
inline constexpr double kPi = 3.14159265358979323846;

// The singular law's q = y^(-3/2) and its first two derivatives, with one square root and
// one division.
[[gnu::always_inline]] inline void singularQd(float y, float& q0, float& q1, float& q2) {
    const float inv = 1.0f / y;
    q0 = inv * std::sqrt(inv);
    q1 = -1.5f * q0 * inv;
    q2 = -2.5f * q1 * inv;
}

// Gaussian: zeta = (2 pi)^(-3/2) exp(-rho^2 / 2);  K = erf(rho/sqrt2) - sqrt(2/pi) rho exp(-rho^2/2).
// q and dq/d(rho^2) are tabulated on [0, farRho2) and read by cubic Hermite interpolation
// (relative error < 1e-8, far below float round-off): erf and exp per pair would cost ~4x more.
struct GaussianTable {
    static constexpr int size = 1024;
    static constexpr float farRho2 = 36.0f;  // beyond rho = 6, 1 - K < 1e-7: the singular law
    static constexpr float step = farRho2 / float(size);
    float q[size + 1];   // q(y_i), y_i = i * step
    float dq[size + 1];  // dq/dy (y_i) * step
    GaussianTable();
    // Exact evaluation in double (used to build the table and by the tests).
    static double exactQ(double y);
    static double exactDq(double y);
};
const GaussianTable& gaussianTable();


// ---- Branch-free forms for target-blocked loops (evaluated lane by lane; GCC vectorises them).
// They avoid tables and data-dependent branches: every select is a plain conditional
// expression on values computed for both sides.

// Gaussian q(y), dq/dy, d2q/dy2 (y = rho^2) without the table:
//  y < 2: Taylor series q = sqrt(2/pi) sum_n (-1)^n y^n / (2^n n! (2n+3)) (14 terms, error < 1e-9);
//  y >= 2: K = 1 - e^(-y/2) (t P(t) + sqrt(2/pi) rho), the erfc form of Abramowitz & Stegun
//  7.1.26 (|error in K| < 1.5e-7, i.e. relative < 4e-7 here, since K > 0.42), q = K / rho^3,
//  and from dK/drho = sqrt(2/pi) rho^2 e^(-y/2):  dq = (sqrt(2/pi) e^(-y/2) - 3q) / (2y),
//  d2q = (-sqrt(2/pi) e^(-y/2) / 2 - 5 dq) / (2y).
constexpr int kGaussianSeriesTerms = 14;
constexpr float gaussianSeriesCoefficient(int n) {
    double v = 0.797884560802865356 / (2.0 * n + 3.0);
    for (int k = 1; k <= n; ++k) v *= -0.5 / k;
    return float(v);
}
// One Horner step for the polynomial (s0) and its first (s1) and second (s2) derivatives,
// unrolled at compile time so the lane loops stay straight-line code.
template <std::size_t... I>
[[gnu::always_inline]] inline void gaussianSeriesHorner(float y, float& s0, float& s1, float& s2, std::index_sequence<I...>) {
    ((s2 = s2 * y + 2.0f * s1, s1 = s1 * y + s0,
      s0 = s0 * y + gaussianSeriesCoefficient(kGaussianSeriesTerms - 2 - int(I))),
     ...);
}

// min / max of two floats >= 0 on their bit patterns (same order as the values there); a
// float compare-and-select feeding further arithmetic stops GCC from vectorising.
inline float lanesMinNonNeg(float a, float b) {
    return std::bit_cast<float>(std::min(std::bit_cast<int>(a), std::bit_cast<int>(b)));
}
inline float lanesMaxNonNeg(float a, float b) {
    return std::bit_cast<float>(std::max(std::bit_cast<int>(a), std::bit_cast<int>(b)));
}
// a where y < limit, else b (y and limit >= 0), selected by an integer mask for the same reason.
inline float lanesSelectBelow(float y, float limit, float a, float b) {
    const int m = -int(std::bit_cast<int>(y) < std::bit_cast<int>(limit));  // all ones where y < limit
    return std::bit_cast<float>((std::bit_cast<int>(a) & m) | (std::bit_cast<int>(b) & ~m));
}

[[gnu::always_inline]] inline void lanesGaussianQd(float y, float& q0, float& q1, float& q2) {
    constexpr float c = 0.797884560802865356f;  // sqrt(2/pi)
    // Series branch (Horner for the polynomial and its first two derivatives).
    const float ys = lanesMinNonNeg(y, 2.0f);
    float s0 = gaussianSeriesCoefficient(kGaussianSeriesTerms - 1), s1 = 0.0f, s2 = 0.0f;
    gaussianSeriesHorner(ys, s0, s1, s2, std::make_index_sequence<kGaussianSeriesTerms - 1>{});
    // Closed-form branch.
    const float yl = lanesMaxNonNeg(y, 2.0f);
    const float rho = std::sqrt(yl);
    const float E = lanesExpNeg(-0.5f * yl);
    const float t = 1.0f / (1.0f + 0.3275911f * 0.707106781186547524f * rho);
    const float P = t * (0.254829592f + t * (-0.284496736f + t * (1.421413741f + t * (-1.453152027f + t * 1.061405429f))));
    const float K = 1.0f - E * (P + c * rho);
    const float inv2y = 0.5f / yl;
    const float l0 = K / (yl * rho);
    const float l1 = (c * E - 3.0f * l0) * inv2y;
    const float l2 = (-0.5f * c * E - 5.0f * l1) * inv2y;
    q0 = lanesSelectBelow(y, 2.0f, s0, l0);
    q1 = lanesSelectBelow(y, 2.0f, s1, l1);
    q2 = lanesSelectBelow(y, 2.0f, s2, l2);
}

// Gaussian q(y) alone, for the near vortons' lanes (which need no derivatives): below y = 25
// (rho = 5) a polynomial of degree 15 in u = y / 12.5 - 1, a Chebyshev fit of the exact q
// (mpmath, 50 digits: error below 7.6e-8 relative); from y = 25 on the singular law, which
// differs from the Gaussian kernel there by 1 - K(5) = 1.54e-5 and less beyond, the switch
// GaussianKernel::singularBeyond already makes for far nodes. 16 multiply-adds, a square root
// and a division, where lanesGaussianQd evaluates a 14-term series, an exponential and the
// erfc form with two divisions for every lane.
[[gnu::always_inline]] inline float lanesGaussianQ(float y) {
    static constexpr float c[16] = {
        -7.693129940e-05f, 2.141114258e-04f, -2.585698772e-04f, 5.648366429e-04f, -1.615400502e-03f, 3.318381282e-03f,
        -5.948661606e-03f, 1.027122893e-02f, -1.643180702e-02f, 2.384893136e-02f, -3.141414825e-02f, 3.745938169e-02f,
        -4.026296354e-02f, 3.880884060e-02f, -3.297233950e-02f, 2.249498556e-02f};
    constexpr float kFitEnd = 25.0f;  // the fit's interval is [0, kFitEnd] in y
    const float u = lanesMinNonNeg(y, kFitEnd) * (2.0f / kFitEnd) - 1.0f;  // in [-1, 1]
    float p = c[0];
    for (int k = 1; k < 16; ++k) p = p * u + c[k];
    const float yl = lanesMaxNonNeg(y, kFitEnd);
    const float singular = 1.0f / (yl * std::sqrt(yl));
    return lanesSelectBelow(y, kFitEnd, p, singular);
}

struct GaussianKernel {
    static constexpr KernelKind kind = KernelKind::Gaussian;
    // Beyond this y = rho^2 the blocked grid fill uses the singular law (cheaper lanes). At
    // rho = 5 it differs from the Gaussian kernel by 1.5e-5 in q, 1.4e-4 in dq/dy and 7.6e-4 in
    // d2q/dy2 (relative; mpmath), and the last two only scale the dipole and quadrupole
    // corrections, so a far node's velocity moves by < 2e-4 of its monopole term: far below the
    // treecode's own truncation error at theta = 0.5. (q() itself switches at rho = 6.)
    static constexpr float singularBeyond = 25.0f;
    const GaussianTable* table;
    GaussianKernel() : table(&gaussianTable()) {}
    float q(float y) const {
        if (!(y < GaussianTable::farRho2)) return 1.0f / (y * std::sqrt(y));
        const float u = y * (1.0f / GaussianTable::step);
        const int i = int(u);
        const float t = u - float(i);
        const float t2 = t * t, t3 = t2 * t;
        const float h00 = 2.0f * t3 - 3.0f * t2 + 1.0f, h10 = t3 - 2.0f * t2 + t;
        const float h01 = -2.0f * t3 + 3.0f * t2, h11 = t3 - t2;
        return h00 * table->q[i] + h10 * table->dq[i] + h01 * table->q[i + 1] + h11 * table->dq[i + 1];
    }
    // dq / d(rho^2).
    float dq(float y) const {
        if (!(y < GaussianTable::farRho2)) return -1.5f / (y * y * std::sqrt(y));
        const float u = y * (1.0f / GaussianTable::step);
        const int i = int(u);
        const float t = u - float(i);
        const float t2 = t * t;
        const float d00 = 6.0f * t2 - 6.0f * t, d10 = 3.0f * t2 - 4.0f * t + 1.0f;
        const float d01 = -6.0f * t2 + 6.0f * t, d11 = 3.0f * t2 - 2.0f * t;
        return (d00 * table->q[i] + d10 * table->dq[i] + d01 * table->q[i + 1] + d11 * table->dq[i + 1]) *
               (1.0f / GaussianTable::step);
    }
    // d^2 q / d(rho^2)^2 (second derivative of the interpolant: used only for corrections).
    float d2q(float y) const {
        if (!(y < GaussianTable::farRho2)) return 3.75f / (y * y * y * std::sqrt(y));
        const float u = y * (1.0f / GaussianTable::step);
        const int i = int(u);
        const float t = u - float(i);
        const float e00 = 12.0f * t - 6.0f, e10 = 6.0f * t - 4.0f;
        const float e01 = -12.0f * t + 6.0f, e11 = 6.0f * t - 2.0f;
        constexpr float inv = 1.0f / (GaussianTable::step * GaussianTable::step);
        return (e00 * table->q[i] + e10 * table->dq[i] + e01 * table->q[i + 1] + e11 * table->dq[i + 1]) * inv;
    }
    // q, dq/dy and d2q/dy2 together (far-field expansions).
    void qd(float y, float& q0, float& q1, float& q2) const {
        if (!(y < GaussianTable::farRho2)) {
            singularQd(y, q0, q1, q2);
            return;
        }
        const float u = y * (1.0f / GaussianTable::step);
        const int i = int(u);
        const float t = u - float(i);
        const float t2 = t * t, t3 = t2 * t;
        const float a0 = table->q[i], a1 = table->dq[i], b0 = table->q[i + 1], b1 = table->dq[i + 1];
        constexpr float inv = 1.0f / GaussianTable::step;
        q0 = (2.0f * t3 - 3.0f * t2 + 1.0f) * a0 + (t3 - 2.0f * t2 + t) * a1 + (3.0f * t2 - 2.0f * t3) * b0 +
             (t3 - t2) * b1;
        q1 = ((6.0f * t2 - 6.0f * t) * (a0 - b0) + (3.0f * t2 - 4.0f * t + 1.0f) * a1 + (3.0f * t2 - 2.0f * t) * b1) *
             inv;
        q2 = ((12.0f * t - 6.0f) * (a0 - b0) + (6.0f * t - 4.0f) * a1 + (6.0f * t - 2.0f) * b1) * (inv * inv);
    }
    // Branch-free q and its derivatives for lane loops (see lanesGaussianQd).
    [[gnu::always_inline]] static void lanesQd(float y, float& q0, float& q1, float& q2) { lanesGaussianQd(y, q0, q1, q2); }
    [[gnu::always_inline]] static float lanesQ(float y) { return lanesGaussianQ(y); }
    // g(rho) = erf(rho / sqrt2) / rho.
    float g(float y) const {
        constexpr float c = 0.797884560802865356f;  // sqrt(2/pi)
        if (!(y < GaussianTable::farRho2)) return 1.0f / std::sqrt(y);
        if (y < 0.5f) {
            // erf(rho/sqrt2)/rho = sqrt(2/pi) * sum_n (-1/2)^n rho^(2n) / (n! (2n+1)).
            return c * (1.0f + y * (-1.0f / 6.0f + y * (1.0f / 40.0f + y * (-1.0f / 336.0f + y * (1.0f / 3456.0f)))));
        }
        const float rho = std::sqrt(y);
        return std::erf(rho * 0.707106781186547524f) / rho;
    }
};

// Winckelmans-Leonard high-order algebraic: zeta = (15 / 8pi) (rho^2 + 1)^(-7/2);
// K = rho^3 (rho^2 + 5/2) / (rho^2 + 1)^(5/2);  g = (rho^2 + 3/2) / (rho^2 + 1)^(3/2).
struct WinckelmansLeonardKernel {
    static constexpr KernelKind kind = KernelKind::WinckelmansLeonard;
    static constexpr float singularBeyond = std::numeric_limits<float>::infinity();  // never
    float q(float y) const {
        const float t = 1.0f / (y + 1.0f);
        return (y + 2.5f) * t * t * std::sqrt(t);
    }
    float dq(float y) const {
        const float t = 1.0f / (y + 1.0f);
        return -1.5f * (y + 3.5f) * t * t * t * std::sqrt(t);
    }
    float d2q(float y) const {
        const float t = 1.0f / (y + 1.0f);
        return 3.75f * (y + 4.5f) * t * t * t * t * std::sqrt(t);
    }
    void qd(float y, float& q0, float& q1, float& q2) const {
        const float t = 1.0f / (y + 1.0f);
        const float t52 = t * t * std::sqrt(t), t72 = t52 * t, t92 = t72 * t;
        q0 = (y + 2.5f) * t52;
        q1 = -1.5f * (y + 3.5f) * t72;
        q2 = 3.75f * (y + 4.5f) * t92;
    }
    float g(float y) const {
        const float t = 1.0f / (y + 1.0f);
        return (y + 1.5f) * t * std::sqrt(t);
    }
    [[gnu::always_inline]] static void lanesQd(float y, float& q0, float& q1, float& q2) {
        const float t = 1.0f / (y + 1.0f);
        const float t52 = t * t * std::sqrt(t), t72 = t52 * t, t92 = t72 * t;
        q0 = (y + 2.5f) * t52;
        q1 = -1.5f * (y + 3.5f) * t72;
        q2 = 3.75f * (y + 4.5f) * t92;
    }
    [[gnu::always_inline]] static float lanesQ(float y) {
        const float t = 1.0f / (y + 1.0f);
        return (y + 2.5f) * t * t * std::sqrt(t);
    }
};

// The seed's top-hat (Gourlay part 3): a uniform ball of vorticity, zeta = 3/(4 pi) for rho < 1.
// Solid-body rotation inside the core (K = rho^3), the singular law outside (K = 1).
// g = (3 - rho^2)/2 inside, 1/rho outside.
struct TopHatKernel {
    static constexpr KernelKind kind = KernelKind::TopHat;
    static constexpr float singularBeyond = 1.0f;
    float q(float y) const { return y < 1.0f ? 1.0f : 1.0f / (y * std::sqrt(y)); }
    float dq(float y) const { return y < 1.0f ? 0.0f : -1.5f / (y * y * std::sqrt(y)); }
    float d2q(float y) const { return y < 1.0f ? 0.0f : 3.75f / (y * y * y * std::sqrt(y)); }
    void qd(float y, float& q0, float& q1, float& q2) const {
        if (y < 1.0f) {
            q0 = 1.0f;
            q1 = q2 = 0.0f;
        } else {
            singularQd(y, q0, q1, q2);
        }
    }
    float g(float y) const { return y < 1.0f ? 0.5f * (3.0f - y) : 1.0f / std::sqrt(y); }
    [[gnu::always_inline]] static void lanesQd(float y, float& q0, float& q1, float& q2) {
        const bool inside = y < 1.0f;
        const float inv = 1.0f / (inside ? 1.0f : y);
        const float s0 = inv * std::sqrt(inv), s1 = -1.5f * s0 * inv, s2 = -2.5f * s1 * inv;
        q0 = s0;  // 1 inside the core
        q1 = inside ? 0.0f : s1;
        q2 = inside ? 0.0f : s2;
    }
    [[gnu::always_inline]] static float lanesQ(float y) {
        const float inv = 1.0f / (y < 1.0f ? 1.0f : y);
        return inv * std::sqrt(inv);
    }
};

// The singular law q = y^(-3/2) in lane form (for interactions known to lie outside every core).
struct SingularLanes {
    [[gnu::always_inline]] static void lanesQd(float y, float& q0, float& q1, float& q2) { singularQd(y, q0, q1, q2); }
    [[gnu::always_inline]] static float lanesQ(float y) {
        const float inv = 1.0f / y;
        return inv * std::sqrt(inv);
    }
};

// Calls f(kernel) with the kernel type chosen at run time.
template <class F>
decltype(auto) dispatchKernel(KernelKind kind, F&& f) {
    switch (kind) {
        case KernelKind::WinckelmansLeonard: return f(WinckelmansLeonardKernel{});
        case KernelKind::TopHat: return f(TopHatKernel{});
        case KernelKind::Gaussian:
        default: return f(GaussianKernel{});
    }
}

// Smallest core radius accepted (m); zero or negative radii are raised to it.
inline constexpr float kMinSigma = 1e-7f;

}  // namespace pyro::velocity_detail
