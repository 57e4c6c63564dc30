// Vortex stretching in the transpose form conserves total vorticity.
//
// Law: d/dt sum_p alpha_p = sum_p sum_q grad_r[(alpha_p x alpha_q) . r g(|r|)] = 0, because the
// (p,q) and (q,p) terms are exact negatives. The only change left is floating-point round-off,
// many orders of magnitude below the change of the individual vortons.
#include <QtTest>

#include <cmath>

#include "sim_test_util.h"

using namespace pyro;

class Stretching : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void stretchingConservesTotalVorticityToRoundOff() {
        SimulationDesc d = simtest::onlyStages({StageId::Stretch});
        d.solver.velocityMethod = VelocityMethod::Direct;
        InitialShapeDesc noise;
        noise.kind = InitialShapeKind::Noise;
        noise.radius = 0.5f;
        noise.strength = 20.0f;
        noise.vortons = simtest::reducedSize() ? 150 : 400;
        noise.tracers = 0;
        d.initialShapes = {noise};
        for (KernelKind kernel : {KernelKind::Gaussian, KernelKind::WinckelmansLeonard, KernelKind::TopHat}) {
            d.solver.kernel = kernel;
            Simulation sim(d);
            const Vortons before = sim.vortons();
            const Vec3d total0 = sim.diagnostics().totalVorticity;
            for (int i = 0; i < 10; ++i) sim.step();
            const Vortons& after = sim.vortons();
            const Vec3d total1 = sim.diagnostics().totalVorticity;
            double individual = 0, scale = 0;
            for (std::size_t p = 0; p < after.size(); ++p) {
                individual += double(length((after.vorticity[p] - before.vorticity[p]) * after.volume[p]));
                scale += double(length(before.vorticity[p] * before.volume[p]));
            }
            const double drift =
                std::sqrt((total1.x - total0.x) * (total1.x - total0.x) + (total1.y - total0.y) * (total1.y - total0.y) +
                          (total1.z - total0.z) * (total1.z - total0.z));
            qInfo("kernel %d: |change of total| = %.3g, sum |change of each| = %.3g, sum |alpha| = %.3g", int(kernel),
                  drift, individual, scale);
            QVERIFY2(individual > 1e-3 * scale, "stretching did not change the vortons: the test would be vacuous");
            QVERIFY(drift <= 1e-5 * individual + 1e-6 * scale * 1e-3);
        }
    }
};

QTEST_APPLESS_MAIN(Stretching)
#include "test_stretch.moc"
