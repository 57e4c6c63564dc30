// Velocity from vorticity: regularised Biot-Savart kernels and three solvers behind one
// interface, chosen at run time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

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
// dK/drho = 4 pi rho^2 zeta(rho): the derivative of the smoothing factor (exact, closed form).
float kernelFactorDerivative(KernelKind kind, float rho);
// Constant C in the thin-ring speed U = Gamma/(4 pi R) (ln(8R/sigma) - C) for this kernel.
double kernelRingConstant(KernelKind kind);

struct VelocitySettings {
    VelocityMethod method = VelocityMethod::Treecode;
    KernelKind kernel = KernelKind::Gaussian;
    float theta = 0.5f;          // treecode opening angle
    int gridResolution = 32;     // points along the longest axis of the velocity grid
                                 // (the Poisson method's own grid; fillGrid takes any shape)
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
    // Velocity at the points of `out` (which must already have `shape`) whose entry in `wanted`
    // (one per point, in grid order) is non-zero; other points are left as they are. Each
    // computed value equals the one fillGrid gives at that point, bit for bit. Throws Error when
    // the sizes disagree. The default evaluates velocityAt at the wanted points.
    virtual void fillGridPoints(const GridShape& shape, std::span<const std::uint8_t> wanted,
                                UniformGrid<Vec3>& out) const;
    // Human readable name, e.g. "treecode".
    virtual const char* name() const = 0;
};

std::unique_ptr<VelocitySolver> makeVelocitySolver(const VelocitySettings& settings);

// Central-difference velocity gradient on the grid points: g[i][j] = d u_i / d x_j (1/s).
void velocityGradient(const UniformGrid<Vec3>& velocity, UniformGrid<Mat3>& gradient);

// Multigrid solve of the vector Poisson equation  lap(psi) = -omega  on the points of a
// uniform grid (7-point Laplacian, spacing per axis from the grid). The boundary points of
// `psi` hold Dirichlet values and are not changed; interior values are the initial guess.
// V-cycles with red-black Gauss-Seidel smoothing (2 sweeps before and after), full-weighting
// restriction and trilinear prolongation; the grid is coarsened while every axis has an even
// number of cells and at least 4. Stops when the residual falls below relTolerance times its
// initial value, or after maxCycles. Deterministic at any thread count.
struct MultigridReport {
    // L2 norm of the residual omega + lap(psi) over interior points (1/s): before the first
    // V-cycle, then after each.
    std::vector<double> residualNorm;
    int levels = 0;  // grids in the hierarchy, the finest included
    int cycles() const { return residualNorm.empty() ? 0 : int(residualNorm.size()) - 1; }
};
MultigridReport solvePoissonMultigrid(UniformGrid<Vec3>& psi, const UniformGrid<Vec3>& omega, int maxCycles = 12,
                                      double relTolerance = 1e-5);

}  // namespace pyro
