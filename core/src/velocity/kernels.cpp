// Public kernel functions: smoothing factor, single-vorton velocity and the thin-ring constant.
#include "velocity/kernels.h"

#include <algorithm>
#include <cmath>

#include "pyrograph/core/velocity.h"

namespace pyro {

using namespace velocity_detail;

namespace velocity_detail {

double GaussianTable::exactQ(double y) {
    const double c = std::sqrt(2.0 / kPi);
    if (y < 0.5) {
        // sqrt(2/pi) * sum_n (-1/2)^n y^n / (n! (2n+3))
        double term = 1.0, sum = 0.0;
        for (int n = 0; n < 14; ++n) {
            sum += term / double(2 * n + 3);
            term *= -0.5 * y / double(n + 1);
        }
        return c * sum;
    }
    const double rho = std::sqrt(y);
    return (std::erf(rho / std::sqrt(2.0)) - c * rho * std::exp(-0.5 * y)) / (y * rho);
}

double GaussianTable::exactDq(double y) {
    const double c = std::sqrt(2.0 / kPi);
    if (y < 0.5) {
        // d/dy of the series: sqrt(2/pi) * sum_m (-1/2)^(m+1) y^m / (m! (2m+5))
        double term = -0.5, sum = 0.0;
        for (int m = 0; m < 14; ++m) {
            sum += term / double(2 * m + 5);
            term *= -0.5 * y / double(m + 1);
        }
        return c * sum;
    }
    // dq/dy = (sqrt(2/pi) exp(-y/2) - 3 q) / (2 y)
    return (c * std::exp(-0.5 * y) - 3.0 * exactQ(y)) / (2.0 * y);
}

GaussianTable::GaussianTable() {
    for (int i = 0; i <= size; ++i) {
        const double y = double(i) * double(step);
        q[i] = float(exactQ(y));
        dq[i] = float(exactDq(y) * double(step));
    }
}

const GaussianTable& gaussianTable() {
    static const GaussianTable table;
    return table;
}

}  // namespace velocity_detail

float kernelFactor(KernelKind kind, float rho) {
    if (!(rho > 0.0f)) return 0.0f;
    return dispatchKernel(kind, [rho](auto k) { return k.q(rho * rho) * rho * rho * rho; });
}

float kernelFactorDerivative(KernelKind kind, float rho) {
    if (!(rho > 0.0f)) return 0.0f;
    const double r = rho, r2 = r * r;
    switch (kind) {
        case KernelKind::WinckelmansLeonard: return float(7.5 * r2 / std::pow(r2 + 1.0, 3.5));
        case KernelKind::TopHat: return r < 1.0 ? float(3.0 * r2) : 0.0f;
        case KernelKind::Gaussian:
        default: return float(std::sqrt(2.0 / kPi) * r2 * std::exp(-0.5 * r2));
    }
}

Vec3 kernelVelocity(KernelKind kind, Vec3 r, Vec3 alpha, float sigma) {
    sigma = std::max(sigma, kMinSigma);
    const float inv = 1.0f / sigma;
    const float rho2 = lengthSquared(r) * inv * inv;
    const float q = dispatchKernel(kind, [rho2](auto k) { return k.q(rho2); });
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
