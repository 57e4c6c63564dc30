// Velocity is bitwise identical at 1 and 2 threads, for every method.
#include <QtTest/QtTest>

#include <cstring>
#include <vector>

#include "pyrograph/core/parallel.h"
#include "pyrograph/core/velocity.h"
#include "vorton_sets.h"

using namespace pyro;

namespace {

struct Result {
    std::vector<Vec3> atVortons;
    UniformGrid<Vec3> grid;
    UniformGrid<Mat3> gradient;
};

Result run(VelocityMethod m, int threads, const pyrotest::VortonSet& set) {
    ThreadLimit limit(threads);
    VelocitySettings s;
    s.method = m;
    auto solver = makeVelocitySolver(s);
    solver->update(set.source());
    Result r;
    r.atVortons.resize(set.size());
    solver->velocityAt(set.position, r.atVortons);
    Box box;
    for (const Vec3& p : set.position) box.include(p);
    solver->fillGrid(GridShape::spanning(box, 24), r.grid);
    velocityGradient(r.grid, r.gradient);
    return r;
}

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

class DeterminismTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void velocityIsBitwiseIdenticalAt1And2Threads() {
        const pyrotest::VortonSet set = pyrotest::smoothBlob(pyrotest::smallSizes() ? 1500 : 6000, 9);
        for (VelocityMethod m : {VelocityMethod::Direct, VelocityMethod::Treecode, VelocityMethod::Poisson}) {
            const Result one = run(m, 1, set);
            const Result two = run(m, 2, set);
            QVERIFY(sameBits(one.atVortons, two.atVortons));
            QVERIFY(sameBits(one.grid.values(), two.grid.values()));
            QVERIFY(sameBits(one.gradient.values(), two.gradient.values()));
        }
    }
};

QTEST_APPLESS_MAIN(DeterminismTest)
#include "test_determinism.moc"
