// Inline, float, branch-light forms of the regularised Biot-Savart kernels for inner loops.
//
// Every kernel is a radial smoothing function zeta(rho) of rho = |r|/sigma with unit integral.
// Smoothing the singular Biot-Savart law with it gives
//     u(r) = K(rho) (alpha x r) / (4 pi |r|^3),   K(rho) = 4 pi * int_0^rho zeta(s) s^2 ds,
// and the vector potential psi(r) = alpha * g(rho) / (4 pi sigma) with g(rho) -> 1/rho far away.
// The loops below use q(rho^2) = K(rho) / rho^3, which is finite at rho = 0, so that
//     u = q * (alpha x r) / (4 pi sigma^3).
#pragma once

#include <cmath>

#include "pyrograph/core/description.h"

namespace pyro::velocity_detail {

inline constexpr float kInv4Pi = 0.0795774715459476678f;  // 1 / (4 pi)
inline constexpr double kPi = 3.14159265358979323846;

// Gaussian: zeta = (2 pi)^(-3/2) exp(-rho^2 / 2);  K = erf(rho/sqrt2) - sqrt(2/pi) rho exp(-rho^2/2).
struct GaussianKernel {
    static constexpr KernelKind kind = KernelKind::Gaussian;
    // Beyond rho = 6 the kernel equals the singular law to float precision (1-K < 1e-7).
    static constexpr float farRho2 = 36.0f;
    static float q(float rho2) {
        constexpr float c = 0.797884560802865356f;  // sqrt(2/pi)
        if (rho2 >= farRho2) return 1.0f / (rho2 * std::sqrt(rho2));
        if (rho2 < 0.5f) {
            // K / rho^3 = sqrt(2/pi) * sum_n (-1/2)^n rho^(2n) / (n! (2n+3)); avoids cancellation.
            const float x = rho2;
            return c * (1.0f / 3.0f +
                        x * (-1.0f / 10.0f +
                             x * (1.0f / 56.0f + x * (-1.0f / 432.0f + x * (1.0f / 4224.0f + x * (-1.0f / 49920.0f))))));
        }
        const float rho = std::sqrt(rho2);
        const float k = std::erf(rho * 0.707106781186547524f) - c * rho * std::exp(-0.5f * rho2);
        return k / (rho2 * rho);
    }
    // g(rho) = erf(rho / sqrt2) / rho.
    static float g(float rho2) {
        constexpr float c = 0.797884560802865356f;
        if (rho2 >= farRho2) return 1.0f / std::sqrt(rho2);
        if (rho2 < 0.5f) {
            // erf(rho/sqrt2)/rho = sqrt(2/pi) * sum_n (-1/2)^n rho^(2n) / (n! (2n+1)).
            const float x = rho2;
            return c * (1.0f + x * (-1.0f / 6.0f + x * (1.0f / 40.0f + x * (-1.0f / 336.0f + x * (1.0f / 3456.0f)))));
        }
        const float rho = std::sqrt(rho2);
        return std::erf(rho * 0.707106781186547524f) / rho;
    }
};

// Winckelmans-Leonard high-order algebraic: zeta = (15 / 8pi) (rho^2 + 1)^(-7/2);
// K = rho^3 (rho^2 + 5/2) / (rho^2 + 1)^(5/2);  g = (rho^2 + 3/2) / (rho^2 + 1)^(3/2).
struct WinckelmansLeonardKernel {
    static constexpr KernelKind kind = KernelKind::WinckelmansLeonard;
    static float q(float rho2) {
        const float t = 1.0f / (rho2 + 1.0f);
        return (rho2 + 2.5f) * t * t * std::sqrt(t);
    }
    static float g(float rho2) {
        const float t = 1.0f / (rho2 + 1.0f);
        return (rho2 + 1.5f) * t * std::sqrt(t);
    }
};

// The seed's top-hat (Gourlay part 3): a uniform ball of vorticity, zeta = 3/(4 pi) for rho < 1.
// Solid-body rotation inside the core (K = rho^3), the singular law outside (K = 1).
// g = (3 - rho^2)/2 inside, 1/rho outside.
struct TopHatKernel {
    static constexpr KernelKind kind = KernelKind::TopHat;
    static float q(float rho2) { return rho2 < 1.0f ? 1.0f : 1.0f / (rho2 * std::sqrt(rho2)); }
    static float g(float rho2) { return rho2 < 1.0f ? 0.5f * (3.0f - rho2) : 1.0f / std::sqrt(rho2); }
};

// Calls f(KernelTag{}) with the kernel type chosen at run time.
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
