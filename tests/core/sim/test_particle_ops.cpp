// Emitters emit rate x time particles; hard caps on counts are never exceeded; grids keep to
// their sizing rule and memory budget.
#include <QtTest>

#include <cmath>
#include <limits>

#include "sim_test_util.h"

using namespace pyro;

class ParticleOps : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void emittersEmitRateTimesTimeParticles() {
        SimulationDesc d = simtest::onlyStages({StageId::Emit});
        EmitterDesc always;
        always.vortonRate = 123.4f;
        always.tracerRate = 1000.5f;
        EmitterDesc window = always;
        window.shape = EmitterShape::Disc;
        window.startTime = 0.5f;
        window.duration = 1.0f;
        d.emitters = {always};
        const double T = 2.0;
        {
            Simulation sim(d);
            for (int i = 0; i < 120; ++i) sim.step();
            // Fractional carry-over: the count is floor(rate * t), never off by more than one.
            QVERIFY(std::fabs(double(sim.vortons().size()) - 123.4 * T) <= 1.0);
            QVERIFY(std::fabs(double(sim.tracers().size()) - 1000.5 * T) <= 1.0);
        }
        d.emitters = {window};
        {
            Simulation sim(d);
            for (int i = 0; i < 120; ++i) sim.step();
            QVERIFY(std::fabs(double(sim.vortons().size()) - 123.4 * 1.0) <= 1.0);
            QVERIFY(std::fabs(double(sim.tracers().size()) - 1000.5 * 1.0) <= 1.0);
        }
        // Emitted particles start inside the emitter's region.
        d.emitters = {always};
        d.emitters[0].shape = EmitterShape::Box;
        d.emitters[0].center = {1, 2, 3};
        d.emitters[0].halfExtents = {0.1f, 0.2f, 0.3f};
        Simulation sim(d);
        for (int i = 0; i < 30; ++i) sim.step();
        for (const Vec3& p : sim.tracers().position) {
            QVERIFY(std::fabs(p.x - 1) <= 0.1f + 1e-5f && std::fabs(p.y - 2) <= 0.2f + 1e-5f &&
                    std::fabs(p.z - 3) <= 0.3f + 1e-5f);
        }
    }

    void capsAreNeverExceeded() {
        SimulationDesc d;
        d.solver.maxVortons = 100;
        d.solver.maxTracers = 1000;
        EmitterDesc e;
        e.vortonRate = 3000.0f;
        e.tracerRate = 30000.0f;
        d.emitters = {e};
        InitialShapeDesc ring;
        ring.vortons = 64;
        ring.tracers = 600;
        d.initialShapes = {ring};
        Simulation sim(d);
        bool warned = false;
        for (int i = 0; i < 20; ++i) {
            sim.step();
            QVERIFY(sim.vortons().size() <= 100);
            QVERIFY(sim.tracers().size() <= 1000);
            for (const auto& w : sim.diagnostics().warnings)
                if (w.find("maxVortons") != std::string::npos) warned = true;
        }
        QCOMPARE(sim.vortons().size(), std::size_t(100));
        QVERIFY2(warned, "hitting the cap must be reported in the diagnostics");
        // Initial shapes asking for more than the cap are cut at the cap as well.
        d.emitters.clear();
        d.initialShapes[0].vortons = 500;
        d.initialShapes[0].tracers = 5000;
        Simulation big(d);
        QCOMPARE(big.vortons().size(), std::size_t(100));
        QCOMPARE(big.tracers().size(), std::size_t(1000));
    }

    void particlesAreKilledByAgeAndEscapeRadiusInOrder() {
        SimulationDesc d = simtest::onlyStages({StageId::Emit, StageId::Advect, StageId::Kill});
        d.lifetime.tracerMaxAge = 0.5f;
        d.lifetime.vortonMaxAge = 0.5f;
        EmitterDesc e;
        e.vortonRate = 60.0f;
        e.tracerRate = 600.0f;
        d.emitters = {e};
        Simulation sim(d);
        for (int i = 0; i < 120; ++i) sim.step();
        // Steady state: what lives is what was emitted in the last 0.5 s.
        QVERIFY(std::fabs(double(sim.tracers().size()) - 300.0) <= 11.0);
        for (std::size_t i = 1; i < sim.tracers().size(); ++i)  // stable order: oldest first
            QVERIFY(sim.tracers().age[i] <= sim.tracers().age[i - 1]);
        for (float a : sim.tracers().age) QVERIFY(a <= 0.5f + 1e-6f);
    }

    void theKillStageKeepsExactlyTheSurvivorsInTheirOrder() {
        // Over several of the kill stage's 4096-particle chunks: the oldest at the front die
        // (the survivors are one run, shifted down by ranges of 8192 positions: with 1000 dead,
        // with 4000, which leaves the last range shorter than the shift, and with 9000, more than
        // 8192, for which the ranges grow to the dead), then also particles scattered through the set that left the escape radius or
        // are not finite (the survivors are many runs). Every other particle survives, in its
        // order, with all its fields.
        SimulationDesc d = simtest::onlyStages({StageId::Kill});
        d.lifetime.tracerMaxAge = 10.0f;
        d.solver.escapeRadius = 50.0f;
        const std::size_t n = 3 * 4096 + 77;
        const std::pair<bool, std::size_t> cases[] = {{false, 1000}, {false, 4000}, {false, 9000}, {true, 1000}};
        for (const auto& [scattered, dead] : cases) {
            Simulation sim(d);
            Tracers& t = sim.mutableTracers();
            t.resize(n);
            std::vector<std::size_t> expected;
            for (std::size_t i = 0; i < n; ++i) {
                t.age[i] = i < dead ? 20.0f : 1.0f;      // the first `dead` are past their age
                t.velocity[i] = {float(i), 0.0f, 0.0f};
                t.smoke[i] = float(i);                   // identifies the particle
                t.position[i] = {0.0f, float(i % 40), 0.0f};
                bool dies = i < dead;
                if (scattered && i % 997 == 3) {
                    t.position[i] = {60.0f, 0.0f, 0.0f};  // beyond the escape radius
                    dies = true;
                }
                if (scattered && (i == 4095 || i == 8192 || i == n - 1)) {
                    t.position[i].z = std::numeric_limits<float>::quiet_NaN();
                    dies = true;
                }
                if (!dies) expected.push_back(i);
            }
            sim.step();
            const Tracers& r = sim.tracers();
            QCOMPARE(r.size(), expected.size());
            for (std::size_t k = 0; k < expected.size(); ++k) {
                QCOMPARE(r.smoke[k], float(expected[k]));
                QCOMPARE(r.position[k].y, float(expected[k] % 40));
                QCOMPARE(r.velocity[k].x, float(expected[k]));
            }
        }
    }

    void afterACullEverySurvivorCarriesTheFluidScalarsAtItsOwnPosition() {
        // The cull does not move the five scalars when the tracer transfer follows it (they are
        // resampled anyway). Each survivor must still end the frame with the fluid's values at
        // its own position, not values left in its slot by another tracer. Hot, smoky vortons
        // along a line make the fluid differ from place to place.
        SimulationDesc d = simtest::onlyStages({StageId::Kill, StageId::TracerTransfer});
        d.lifetime.tracerMaxAge = 10.0f;
        Simulation sim(d);
        Vortons& v = sim.mutableVortons();
        for (int i = 0; i < 40; ++i)
            simtest::addVorton(v, {0.05f * float(i), 0.0f, 0.0f}, 1e-3f, 0.05f, 300.0f + 25.0f * float(i), {}, 0.0f, 0.0f,
                               0.02f * float(i % 7));
        Tracers& t = sim.mutableTracers();
        const std::size_t n = 6000;
        t.resize(n);
        std::size_t expected = 0;
        for (std::size_t i = 0; i < n; ++i) {
            t.age[i] = i < 1500 || i % 11 == 5 ? 20.0f : 1.0f;  // the oldest and some scattered ones die
            if (t.age[i] < 10.0f) ++expected;
            t.position[i] = {0.002f * float(i % 1000), 0.01f * float(i % 3), 0.0f};
            t.temperature[i] = -1.0f;  // stale values the transfer must overwrite
            t.smoke[i] = -1.0f;
            t.density[i] = -1.0f;
        }
        sim.step();
        const Tracers& r = sim.tracers();
        QCOMPARE(r.size(), expected);
        const UniformGrid<FluidSample>& fluid = sim.fluidGrid();
        QVERIFY(!fluid.empty());
        float tMin = 1e30f, tMax = 0.0f;
        for (std::size_t k = 0; k < r.size(); ++k) {
            const FluidSample f = fluid.sample(r.position[k]);
            // The stage's sampler and sample() may differ in the last bits of the cell search.
            QVERIFY2(std::fabs(r.temperature[k] - f.temperature) <= 1e-4f * f.temperature, "temperature");
            QVERIFY2(std::fabs(r.smoke[k] - f.smoke) <= 1e-5f, "smoke");
            // The density follows from the tracer's own temperature by the ideal-gas law.
            const float rho = d.fluid.ambientDensity * d.fluid.ambientTemperature / r.temperature[k];
            QVERIFY2(std::fabs(r.density[k] - rho) <= 1e-6f * rho, "density");
            tMin = std::min(tMin, r.temperature[k]);
            tMax = std::max(tMax, r.temperature[k]);
        }
        QVERIFY2(tMax - tMin > 50.0f, "the fluid must vary along the tracers' line for this test to mean anything");
    }

    void theFluidGridObeysTheIdealGasLawAtAmbientPressureAtEveryPoint() {
        // A vorton of temperature T carries the mass rho0 T0 / T per unit volume, so wherever
        // vortons of any temperatures and volumes share a grid point with ambient fluid, the
        // point's density and mass-weighted temperature satisfy rho T = rho0 T0: the law the
        // tracers' densities follow. Exact but for four float roundings of relative 2^-24 each
        // (a vorton's rho0 T0 / T, the product rho0 T0 itself, and the two quotients stored);
        // the tolerance allows eight.
        // Overlapping vortons of random temperatures (300-1,800 K) and volumes, some sharing
        // cells with more than their cell's volume.
        SimulationDesc d = simtest::onlyStages({StageId::TracerTransfer});
        Simulation sim(d);
        Vortons& v = sim.mutableVortons();
        std::uint32_t seed = 12345u;
        auto uniform = [&seed] {
            seed = seed * 1664525u + 1013904223u;
            return float(seed >> 8) / float(1u << 24);
        };
        for (int i = 0; i < 300; ++i)
            simtest::addVorton(v, {0.4f * uniform(), 0.4f * uniform(), 0.4f * uniform()}, 1e-3f, 0.05f,
                               300.0f + 1500.0f * uniform(), {}, 0.3f * uniform(), 0.2f * uniform(), 0.1f * uniform());
        for (std::size_t p = 0; p < v.size(); ++p) v.volume[p] *= 1.0f + 400.0f * uniform();
        sim.step();
        const UniformGrid<FluidSample>& fluid = sim.fluidGrid();
        QVERIFY(!fluid.empty());
        const double law = double(d.fluid.ambientDensity) * double(d.fluid.ambientTemperature);
        std::size_t hot = 0;
        for (const FluidSample& f : fluid.values()) {
            const double rhoT = double(f.density) * double(f.temperature);
            QVERIFY2(std::fabs(rhoT - law) <= 8.0 * std::ldexp(1.0, -24) * law,
                     qPrintable(QString("rho T = %1, rho0 T0 = %2").arg(rhoT, 0, 'g', 9).arg(law, 0, 'g', 9)));
            hot += f.temperature > d.fluid.ambientTemperature + 100.0f;
        }
        QVERIFY2(hot > 10, "the vortons must heat some points for this test to mean anything");
    }

    void resetRestartsAndUpdateDescriptionKeepsParticles() {
        SimulationDesc d = simtest::onlyStages({StageId::Emit});
        EmitterDesc e;
        e.vortonRate = 60.0f;
        d.emitters = {e};
        Simulation sim(d);
        for (int i = 0; i < 30; ++i) sim.step();
        const std::size_t n = sim.vortons().size();
        d.emitters[0].vortonRate = 0.0f;
        sim.updateDescription(d);
        QCOMPARE(sim.vortons().size(), n);
        for (int i = 0; i < 30; ++i) sim.step();
        QCOMPARE(sim.vortons().size(), n);
        sim.reset();
        QCOMPARE(sim.vortons().size(), std::size_t(0));
        QCOMPARE(sim.diagnostics().frame, std::uint64_t(0));
    }

    void aPerVortonGridHasAboutOnePointPerVortonAndNoGridExceedsTheBudget() {
        // Gourlay's sizing rule: as many grid points as vortons (times the factor asked for).
        // The resolution is the largest whose grid fits, and one more point per axis multiplies
        // the count by at most ((r+1)/r)^3 < 2 for r >= 8, so the count lies in (N k / 2, N k].
        SimulationDesc d = simtest::onlyStages({StageId::Velocity});
        InitialShapeDesc noise;
        noise.kind = InitialShapeKind::Noise;
        noise.radius = 1.0f;
        noise.vortons = 1000;
        d.initialShapes = {noise};
        d.solver.gridSizing = GridSizing::PerVorton;
        d.solver.gridResolution = 64;
        for (float k : {1.0f, 4.0f}) {
            d.solver.gridPointsPerVorton = k;
            Simulation sim(d);
            sim.step();
            const double want = k * double(sim.vortons().size());
            const double got = double(sim.velocityGrid().shape().pointCount());
            qInfo("%.0f points per vorton: %zu vortons, grid %d x %d x %d = %.0f points", double(k),
                  sim.vortons().size(), sim.velocityGrid().shape().nx, sim.velocityGrid().shape().ny,
                  sim.velocityGrid().shape().nz, got);
            QVERIFY(got <= want);
            QVERIFY(got > 0.5 * want);
        }
        // A fixed resolution of 512 would be 134 million points; it is lowered to the 128^3
        // budget and the diagnostics say so.
        d.solver.gridSizing = GridSizing::Fixed;
        d.solver.gridResolution = 512;
        d.initialShapes[0].vortons = 16;  // keeps the 2-million-point fill quick
        Simulation sim(d);
        sim.step();
        QVERIFY(sim.velocityGrid().shape().pointCount() <= std::size_t(128) * 128 * 128);
        bool warned = false;
        for (const std::string& w : sim.diagnostics().warnings) warned = warned || w.find("128^3") != std::string::npos;
        QVERIFY2(warned, "no diagnostics warning about the grid budget");
    }

    void theVelocityGridSpansEveryFiniteParticleAndNoNonFiniteOne() {
        // The grid spans the bounding box of the finite particles (GridShape::spanning of that
        // box); a particle with a NaN or infinite coordinate is left out whole. The counts are
        // not multiples of the 8-point runs the box is computed in, and the non-finite
        // particles sit inside runs, at their ends and in the remainder.
        SimulationDesc d = simtest::onlyStages({StageId::Velocity});
        d.solver.gridSizing = GridSizing::Fixed;
        d.solver.gridResolution = 32;
        std::uint32_t seed = 12345u;
        auto uniform = [&seed](float lo, float hi) {
            seed = seed * 1664525u + 1013904223u;
            return lo + (hi - lo) * float(seed >> 8) / float(1u << 24);
        };
        for (std::size_t n : {std::size_t(1), std::size_t(7), std::size_t(1003), std::size_t(20011)}) {
            Simulation sim(d);
            Tracers& t = sim.mutableTracers();
            t.resize(n);
            for (std::size_t i = 0; i < n; ++i)
                t.position[i] = {uniform(-2.0f, 3.0f), uniform(0.5f, 4.0f), uniform(-1.0f, 1.5f)};
            const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
            for (std::size_t i : {std::size_t(0), std::size_t(7), n / 2, n - 1}) {
                if (i >= n || (i == 0 && n == 1)) continue;  // keep one finite particle
                t.position[i] = i % 2 ? Vec3{0.0f, inf, 0.0f} : Vec3{nan, 100.0f, -100.0f};
            }
            Box want;
            for (const Vec3& x : t.position)
                if (std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z)) want.include(x);
            sim.step();
            const GridShape got = sim.velocityGrid().shape(), expect = GridShape::spanning(want, 32);
            QCOMPARE(got.origin.x, expect.origin.x);
            QCOMPARE(got.origin.y, expect.origin.y);
            QCOMPARE(got.origin.z, expect.origin.z);
            QCOMPARE(got.spacing.x, expect.spacing.x);
            QCOMPARE(got.nx, expect.nx);
            QCOMPARE(got.ny, expect.ny);
            QCOMPARE(got.nz, expect.nz);
        }
    }
};

QTEST_APPLESS_MAIN(ParticleOps)
#include "test_particle_ops.moc"
