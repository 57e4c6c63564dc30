// Direct O(N M) summation of the regularised Biot-Savart law: the reference solver.
#include "pyrograph/core/errors.h"
#include "pyrograph/core/parallel.h"
#include "velocity/kernels.h"
#include "velocity/solvers.h"

namespace pyro::velocity_detail {
namespace {

class DirectSolver final : public VelocitySolver {
public:
    explicit DirectSolver(const VelocitySettings& s) : kernel_(s.kernel) {}

    void update(const VortonSource& vortons) override { packed_.assign(vortons); }

    void velocityAt(std::span<const Vec3> points, std::span<Vec3> out) const override {
        if (out.size() != points.size()) throw Error("velocityAt: output size differs from point count");
        dispatchKernel(kernel_, [&](auto k) {
            parallelFor(points.size(), [&](std::size_t b, std::size_t e) {
                for (std::size_t i = b; i < e; ++i)
                    out[i] = directVelocity(k, packed_, 0, packed_.size(), points[i]);
            }, 16);
        });
    }

    void fillGrid(const GridShape& shape, UniformGrid<Vec3>& out) const override {
        fillGridByPoints(*this, shape, out);
    }

    const char* name() const override { return "direct"; }

private:
    KernelKind kernel_;
    PackedVortons packed_;
};

}  // namespace

std::unique_ptr<VelocitySolver> makeDirectSolver(const VelocitySettings& s) {
    return std::make_unique<DirectSolver>(s);
}

}  // namespace pyro::velocity_detail
