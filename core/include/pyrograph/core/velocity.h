// Velocity from vorticity: regularised Biot-Savart kernels and three solvers behind one
// interface, chosen at run time.
#pragma once

#include <cstddef>
#include <memory>
#include <span>

#include "pyrograph/core/description.h"
#include "pyrograph/core/grid.h"
#include "pyrograph/core/vec3.h"

namespace pyro {

// Read-only view of the vortons a velocity solve needs.
struct VortonSource {
    std::span<const Vec3> position;   // m
    std::span<const Vec3> vorticity;  // 1/s
    std::span<const float> radius;    // m, kernel core radius
    std::span<const float> volume;    // m^3; strength alpha = vorticity * volume
    std::size_t size() const { return position.size(); }
};

// Velocity induced at offset r = x - x_vorton by a vorton of strength alpha (m^3/s) and
// core radius sigma, with the chosen regularisation:
//   u = K(|r|/sigma) * (alpha x r) / (4 pi |r|^3),  K -> 1 far away.
Vec3 kernelVelocity(KernelKind kind, Vec3 r, Vec3 alpha, float sigma);
// The kernel's smoothing factor K(rho) for rho = |r|/sigma.
float kernelFactor(KernelKind kind, float rho);
// Constant C in the thin-ring speed U = Gamma/(4 pi R) (ln(8R/sigma) - C) for this kernel.
double kernelRingConstant(KernelKind kind);

struct VelocitySettings {
    VelocityMethod method = VelocityMethod::Treecode;
    KernelKind kernel = KernelKind::Gaussian;
    float theta = 0.5f;          // treecode opening angle
    int gridResolution = 32;     // points along the longest axis of the velocity grid
};

class VelocitySolver {
public:
    virtual ~VelocitySolver() = default;
    // Prepare for the given vortons (build the tree, solve Poisson, ...). The span data must
    // stay valid until the next update().
    virtual void update(const VortonSource& vortons) = 0;
    // Velocity at arbitrary points (m/s), in parallel. out.size() == points.size().
    virtual void velocityAt(std::span<const Vec3> points, std::span<Vec3> out) const = 0;
    // Fill a uniform grid spanning `shape` with velocity at its points.
    virtual void fillGrid(const GridShape& shape, UniformGrid<Vec3>& out) const = 0;
    // Human readable name, e.g. "treecode".
    virtual const char* name() const = 0;
};

std::unique_ptr<VelocitySolver> makeVelocitySolver(const VelocitySettings& settings);

// Central-difference velocity gradient on the grid points: g[i][j] = d u_i / d x_j (1/s).
void velocityGradient(const UniformGrid<Vec3>& velocity, UniformGrid<Mat3>& gradient);

}  // namespace pyro
