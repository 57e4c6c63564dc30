// Public kernel functions: smoothing factor, single-vorton velocity and the thin-ring constant.
#include "velocity/kernels.h"

#include <algorithm>
#include <cmath>

#include "pyrograph/core/velocity.h"

namespace pyro {

using namespace velocity_detail;

float kernelFactor(KernelKind kind, float rho) {
    if (!(rho > 0.0f)) return 0.0f;
    return dispatchKernel(kind, [rho](auto k) { return decltype(k)::q(rho * rho) * rho * rho * rho; });
}

Vec3 kernelVelocity(KernelKind kind, Vec3 r, Vec3 alpha, float sigma) {
    sigma = std::max(sigma, kMinSigma);
    const float inv = 1.0f / sigma;
    const float rho2 = lengthSquared(r) * inv * inv;
    const float q = dispatchKernel(kind, [rho2](auto k) { return decltype(k)::q(rho2); });
    return cross(alpha, r) * (q * kInv4Pi * inv * inv * inv);
}

// The constant C in U = Gamma/(4 pi R) (ln(8R/sigma) - C) for a thin ring of vortons.
// A ring of vortons moves with the velocity the regularised Biot-Savart law gives at the
// ring's centre line. For a circle of radius R >> sigma that is (docs/physics-velocity.md)
//     U = Gamma/(4 pi R) [ ln(8R/sigma) - ln 2 + J ],  J = int_0^inf (K(rho) - H(rho-1)) / rho drho,
// so C = ln 2 - J, evaluated in closed form for each kernel.
double kernelRingConstant(KernelKind kind) {
    constexpr double ln2 = 0.693147180559945309;
    constexpr double eulerGamma = 0.577215664901532861;
    switch (kind) {
        case KernelKind::Gaussian: return 1.0 + 0.5 * (ln2 - eulerGamma);  // 1.0579657...
        case KernelKind::WinckelmansLeonard: return 0.5;
        case KernelKind::TopHat: return ln2 - 1.0 / 3.0;                   // 0.3598138...
    }
    return 1.0 + 0.5 * (ln2 - eulerGamma);
}

}  // namespace pyro
