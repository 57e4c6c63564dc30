// The grid samplers that every per-particle loop uses interpolate exactly what trilinear
// interpolation promises, and clamp what lies outside.
//
// Law: trilinear interpolation reproduces any field that is linear in each coordinate
// (u = A x + b) exactly, so inside the grid every sampler must return A p + b up to float
// rounding (relative 1e-5 of the field's scale here). A position outside the grid, or with a
// non-finite coordinate, is clamped to the grid's box (a NaN coordinate to its lower face):
// the samplers then return A clamp(p) + b. The cell search runs on three axes at once
// (GridCells::locate); a lane mixed up, or a clamp dropped, breaks one of these checks.
// The tracer loops find cells a run of 8 points at a time (GridCells::locateRun), each
// coordinate by the same operations as locate(): there the law is equality, bit for bit, and
// the samples by runs are each point's own sample, bit for bit.
#include <QtTest>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "pyrograph/core/grid.h"
#include "pyrograph/core/simulation.h"

using namespace pyro;

namespace {

// A grid of 7 x 11 x 5 points with unequal spacings and an offset origin, holding u = A x + b.
struct LinearField {
    GridShape shape;
    Mat3 A;
    Vec3 b{0.3f, -1.2f, 2.0f};

    LinearField() {
        shape.origin = {-0.7f, 0.25f, 1.5f};
        shape.spacing = {0.11f, 0.07f, 0.19f};
        shape.nx = 7;
        shape.ny = 11;
        shape.nz = 5;
        const float a[3][3] = {{1.5f, -0.4f, 0.9f}, {0.2f, 2.5f, -1.1f}, {-0.8f, 0.6f, 1.9f}};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) A.m[i][j] = a[i][j];
    }
    Vec3 at(Vec3 x) const { return A * x + b; }
    UniformGrid<Vec3> grid() const {
        UniformGrid<Vec3> g(shape);
        for (int k = 0; k < shape.nz; ++k)
            for (int j = 0; j < shape.ny; ++j)
                for (int i = 0; i < shape.nx; ++i) g.at(i, j, k) = at(shape.position(i, j, k));
        return g;
    }
    // p clamped to the grid's box, a NaN coordinate to the lower face.
    Vec3 clamped(Vec3 p) const {
        const Box box = shape.bounds();
        auto c = [](float v, float lo, float hi) { return v >= lo ? (v <= hi ? v : hi) : lo; };
        return {c(p.x, box.min.x, box.max.x), c(p.y, box.min.y, box.max.y), c(p.z, box.min.z, box.max.z)};
    }
};

bool near(Vec3 got, Vec3 want) {
    const float scale = 4.0f;  // |A x + b| is of this order on the grid
    return length(got - want) <= 1e-5f * scale;
}

}  // namespace

class GridSampling : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void everySamplerReproducesALinearFieldInsideTheGrid() {
        const LinearField f;
        const UniformGrid<Vec3> g = f.grid();
        const PaddedVec3Sampler padded(g);
        const GridSampler<Vec3> plain(g);
        // The eight-lane sampler of the fluid scalars, fed the field's components.
        UniformGrid<FluidSample> fluid(f.shape);
        for (std::size_t i = 0; i < g.size(); ++i) fluid.values()[i] = {g.values()[i].x, g.values()[i].y, g.values()[i].z, 1.0f, 2.0f};
        const PaddedSampler<FluidSample, 8> eight(fluid);
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> u01(0.0f, 1.0f);
        const Box box = f.shape.bounds();
        for (int n = 0; n < 2000; ++n) {
            const Vec3 p{box.min.x + u01(rng) * (box.max.x - box.min.x), box.min.y + u01(rng) * (box.max.y - box.min.y),
                         box.min.z + u01(rng) * (box.max.z - box.min.z)};
            const Vec3 want = f.at(p);
            QVERIFY2(near(padded(p), want), "padded sampler");
            QVERIFY2(near(plain(p), want), "plain sampler");
            QVERIFY2(near(g.sample(p), want), "UniformGrid::sample");
            const FluidSample s = eight(p);
            QVERIFY2(near({s.density, s.temperature, s.fuel}, want), "eight-lane sampler");
            QVERIFY2(std::fabs(s.flame - 1.0f) <= 1e-6f && std::fabs(s.smoke - 2.0f) <= 1e-6f, "constant lanes stay constant");
        }
        // The grid's own points and its far corner, where the cell index is clamped.
        for (const Vec3 p : {f.shape.position(0, 0, 0), f.shape.position(6, 10, 4), f.shape.position(3, 10, 0)})
            QVERIFY2(near(padded(p), f.at(p)), "grid point");
    }

    void positionsOutsideTheGridOrNotFiniteAreClampedToItsBox() {
        const LinearField f;
        const UniformGrid<Vec3> g = f.grid();
        const PaddedVec3Sampler padded(g);
        const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
        const Vec3 outside[] = {{-5.0f, 0.5f, 2.0f}, {5.0f, 0.5f, 2.0f},  {0.0f, -3.0f, 2.0f},  {0.0f, 9.0f, 2.0f},
                                {0.0f, 0.5f, -4.0f}, {0.0f, 0.5f, 40.0f}, {inf, 0.5f, 2.0f},   {0.0f, -inf, 2.0f},
                                {0.0f, 0.5f, nan},   {nan, nan, nan},     {-inf, inf, -inf},   {6.0f, -7.0f, 8.0f}};
        for (const Vec3 p : outside) {
            const Vec3 want = f.at(f.clamped(p));
            QVERIFY2(near(padded(p), want), qPrintable(QString("padded at (%1, %2, %3)").arg(p.x).arg(p.y).arg(p.z)));
            QVERIFY2(near(g.sample(p), want), "UniformGrid::sample");
        }
    }

    void aRunOfPointsFindsTheSameCellsAsEachPointAlone() {
        const LinearField f;
        const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
        // Shapes with unequal strides, one as large as the velocity grid's budget (128 points a side).
        GridShape big;
        big.origin = {-3.0f, 0.0f, -2.5f};
        big.spacing = {0.05f, 0.05f, 0.05f};
        big.nx = 100;
        big.ny = 128;
        big.nz = 97;
        std::mt19937 rng(11);
        std::uniform_real_distribution<float> u(-1.3f, 1.3f);  // beyond each box on every side
        for (const GridShape& shape : {f.shape, big}) {
            const GridCells cells(shape);
            const Box box = shape.bounds();
            const Vec3 mid = (box.min + box.max) * 0.5f, half = (box.max - box.min) * 0.5f;
            std::vector<Vec3> pts;
            for (int n = 0; n < 4000; ++n) pts.push_back({mid.x + u(rng) * half.x, mid.y + u(rng) * half.y, mid.z + u(rng) * half.z});
            for (const Vec3 p : {Vec3{nan, 0.0f, 0.0f}, Vec3{0.0f, nan, inf}, Vec3{-inf, inf, nan}, box.min, box.max})
                pts.insert(pts.begin() + 13, p);
            // Runs starting at every offset modulo 8, so no lane of the pattern is always the same point's.
            for (std::size_t r = 0; r + GridCells::kRun <= pts.size(); r += GridCells::kRun + 1) {
                int scaled[3 * GridCells::kRun];
                float t[3 * GridCells::kRun];
                cells.locateRun(&pts[r], scaled, t);
                for (int l = 0; l < GridCells::kRun; ++l) {
                    float tx, ty, tz;
                    const std::size_t want = cells.locate(pts[r + std::size_t(l)], tx, ty, tz);
                    QCOMPARE(std::size_t(scaled[3 * l] + scaled[3 * l + 1] + scaled[3 * l + 2]), want);
                    QVERIFY(std::memcmp(&t[3 * l], &tx, 4) == 0 && std::memcmp(&t[3 * l + 1], &ty, 4) == 0 &&
                            std::memcmp(&t[3 * l + 2], &tz, 4) == 0);
                }
            }
        }
        // And the samplers' runs give each point's own sample, in order, point by point and run
        // by run (72 points: whole groups of located runs and a part of one).
        const UniformGrid<Vec3> g = f.grid();
        const PaddedVec3Sampler padded(g);
        const PaddedVec3Sampler::View view = padded.view();
        std::vector<Vec3> pts;
        for (int n = 0; n < 72; ++n) pts.push_back(f.shape.origin + Vec3{u(rng) + 1.0f, u(rng) + 1.0f, u(rng) + 1.0f} * 0.4f);
        int calls = 0;
        view.sampleRuns(pts.data(), pts.size(), [&](std::size_t l, Vec3 got) {
            QCOMPARE(l, std::size_t(calls++));
            const Vec3 want = view(pts[l]);
            QVERIFY(std::memcmp(&got, &want, sizeof(Vec3)) == 0);
        });
        QCOMPARE(calls, 72);
        std::size_t next = 0;
        view.sampleRunsPaddedByRun(pts.data(), pts.size(), [&](std::size_t r, const PaddedVec3Sampler::Lane (&s)[GridCells::kRun]) {
            QCOMPARE(r, next);
            next += GridCells::kRun;
            for (int l = 0; l < GridCells::kRun; ++l) {
                const Vec3 want = view(pts[r + std::size_t(l)]);
                QVERIFY(s[l][0] == want.x && s[l][1] == want.y && s[l][2] == want.z && s[l][3] == 0.0f);
            }
        });
        QCOMPARE(next, pts.size());
    }
};

QTEST_APPLESS_MAIN(GridSampling)
#include "test_grid_sampling.moc"
