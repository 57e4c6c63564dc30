// The Smagorinsky subgrid model drains enstrophy and nothing else.
//
// Laws: the eddy viscosity nu_t = (C_s 2h)^2 |S| enters PSE as a pair diffusivity
// (nu_t,p + nu_t,q)/2, so every pair exchange is antisymmetric and the total vorticity
// sum(omega V) is conserved to round-off, while the enstrophy sum(|omega|^2 V) can only fall
// (diffusion with a positive diffusivity is dissipative). Over one short step the enstrophy
// drained is linear in nu_t, so it scales as C_s^2: doubling C_s drains four times as much,
// to the O(dt^2) terms (here below 1%). C_s = 0 leaves the vorticity untouched.
#include <QtTest>

#include <cmath>
#include <random>

#include "sim_test_util.h"

using namespace pyro;

namespace {

struct Totals {
    Vec3d vorticity;    // sum omega V, m^3/s
    double enstrophy = 0;  // sum |omega|^2 V, m^3/s^2
    double magnitude = 0;  // sum |omega| V, the scale round-off is measured against
};

Totals totals(const Vortons& v) {
    Totals t;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const Vec3 a = v.vorticity[i] * v.volume[i];
        t.vorticity += Vec3d{a.x, a.y, a.z};
        t.enstrophy += double(lengthSquared(v.vorticity[i])) * v.volume[i];
        t.magnitude += double(length(v.vorticity[i])) * v.volume[i];
    }
    return t;
}

// A lattice of vortons of spacing h carrying random vorticity (|omega| up to 20 1/s), after one
// step of dt with only the velocity and diffusion stages.
struct Run {
    Totals before, after;
    Vortons start, end;
};

Run stepLattice(float subgridConstant, float dt) {
    SimulationDesc d = simtest::onlyStages({StageId::Velocity, StageId::Diffuse});
    d.solver.subgridConstant = subgridConstant;
    d.solver.viscosity = 0.0f;
    d.solver.maxVortons = 100000;
    Simulation sim(d);
    Vortons& v = sim.mutableVortons();
    const float h = 0.05f;
    const int m = simtest::reducedSize() ? 4 : 6;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int k = -m; k <= m; ++k)
        for (int j = -m; j <= m; ++j)
            for (int i = -m; i <= m; ++i) {
                const Vec3 w{20.0f * u(rng), 20.0f * u(rng), 20.0f * u(rng)};
                simtest::addVorton(v, Vec3{h * i, h * j, h * k}, h * h * h, 2.0f * h, 300.0f, w * 0.577f);
            }
    Run r;
    r.before = totals(sim.vortons());
    r.start = sim.vortons();
    sim.advance(dt);
    r.after = totals(sim.vortons());
    r.end = sim.vortons();
    return r;
}

}  // namespace

class SubgridModel : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void theSubgridModelConservesTotalVorticityAndDrainsEnstrophy() {
        const Run r = stepLattice(0.3f, 0.005f);
        const double dx = r.after.vorticity.x - r.before.vorticity.x, dy = r.after.vorticity.y - r.before.vorticity.y,
                     dz = r.after.vorticity.z - r.before.vorticity.z;
        const double drift = std::sqrt(dx * dx + dy * dy + dz * dz) / r.before.magnitude;
        const double drained = 1.0 - r.after.enstrophy / r.before.enstrophy;
        qInfo("total vorticity drift %.3g of sum |omega| V; enstrophy drained %.4f", drift, drained);
        QVERIFY2(drift <= 1e-5, "the pair exchanges are not antisymmetric");
        QVERIFY2(drained > 0.0, "the subgrid model did not drain enstrophy");
    }

    void doublingTheConstantDrainsFourTimesTheEnstrophy() {
        const float dt = 2e-4f;
        const Run a = stepLattice(0.2f, dt), b = stepLattice(0.4f, dt);
        const double da = a.before.enstrophy - a.after.enstrophy, db = b.before.enstrophy - b.after.enstrophy;
        qInfo("enstrophy drained: C_s 0.2 -> %.6g, C_s 0.4 -> %.6g, ratio %.4f (law: 4)", da, db, db / da);
        QVERIFY(da > 0.0);
        QVERIFY2(std::fabs(db / da - 4.0) <= 0.04 * 4.0, "the eddy viscosity does not scale as C_s^2");
    }

    void aZeroConstantLeavesTheVorticityUntouched() {
        const Run r = stepLattice(0.0f, 0.005f);
        QCOMPARE(r.end.size(), r.start.size());
        for (std::size_t i = 0; i < r.end.size(); ++i) QVERIFY(r.end.vorticity[i] == r.start.vorticity[i]);
    }
};

QTEST_GUILESS_MAIN(SubgridModel)
#include "test_subgrid.moc"
