// The same description and seed give bitwise-identical particles on 1 and 2 threads, and the
// parallel bounding box (finiteBounds) is exactly the plain scan's.
#include <QtTest>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <vector>

#include "pyrograph/core/parallel.h"
#include "sim_test_util.h"

using namespace pyro;

namespace {

SimulationDesc everything(VelocityMethod method) {
    SimulationDesc d;
    d.solver.velocityMethod = method;
    d.solver.viscosity = 0.0005f;
    d.solver.seed = 7;
    d.fluid.thermalDiffusivity = 0.0005f;
    d.fluid.radiativeCooling = 1e-12f;
    d.combustion.enabled = true;
    d.combustion.oxygenLimited = true;
    d.flameToSmoke.enabled = true;
    EmitterDesc e;
    e.fuel = 0.6f;
    e.temperature = 900.0f;
    e.vortonRate = 600.0f;
    e.tracerRate = 60000.0f;
    e.jitter = 0.3f;
    e.vorticity = 2.0f;
    d.emitters = {e};
    InitialShapeDesc noise;
    noise.kind = InitialShapeKind::Noise;
    noise.center = {0, 0.5f, 0};
    noise.vortons = simtest::reducedSize() ? 2100 : 2500;  // > 2048 vortons: more than one chunk
    noise.tracers = simtest::reducedSize() ? 5000 : 20000;
    d.initialShapes = {noise};
    SphereBodyDesc ball;
    ball.center = {0, 1.0f, 0};
    ball.free = true;
    d.bodies = {ball};
    WindDesc w;
    w.velocity = {0.2f, 0, 0};
    w.gust = 0.1f;
    d.winds = {w};
    VortexForceDesc whirl;
    whirl.center = {0, 0.5f, 0};
    whirl.radius = 0.2f;
    whirl.height = 1.5f;
    d.vortexForces = {whirl};
    TurbulenceDesc stir;
    stir.radius = 1.0f;
    stir.scale = 0.3f;
    d.turbulences = {stir};
    d.lifetime.tracerMaxAge = 0.2f;
    return d;
}

}  // namespace

class Threads : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void resultsAtOneAndTwoThreadsAreBitwiseIdentical() {
        for (VelocityMethod m : {VelocityMethod::Treecode, VelocityMethod::Poisson}) {
            const SimulationDesc d = everything(m);
            std::vector<Vortons> v;
            std::vector<Tracers> t;
            std::vector<std::vector<BodyState>> b;
            for (int threads : {1, 2}) {
                ThreadLimit limit(threads);
                Simulation sim(d);
                for (int i = 0; i < 15; ++i) sim.step();
                v.push_back(sim.vortons());
                t.push_back(sim.tracers());
                b.push_back(sim.bodies());
            }
            QVERIFY(v[0].size() > 2048);  // more than one chunk
            QVERIFY2(simtest::sameBits(v[0], v[1]), "vortons differ between 1 and 2 threads");
            QVERIFY2(simtest::sameBits(t[0], t[1]), "tracers differ between 1 and 2 threads");
            QCOMPARE(b[0].size(), b[1].size());
            QVERIFY(std::memcmp(&b[0][0].position, &b[1][0].position, sizeof(Vec3)) == 0);
            QVERIFY(std::memcmp(&b[0][0].velocity, &b[1][0].velocity, sizeof(Vec3)) == 0);
            QVERIFY(std::memcmp(&b[0][0].temperature, &b[1][0].temperature, sizeof(float)) == 0);
        }
    }

    // The parallel, 8-points-at-a-time bounding box is the box of exactly the finite points:
    // a point with one NaN or infinite coordinate is left out whole, whichever of its three
    // coordinates it is, at the start, middle or end of a run of 8, in the second chunk, and in
    // the ragged tail.
    void theBoundingBoxOfFinitePointsLeavesOutExactlyTheNonFiniteOnes() {
        const std::size_t n = 2 * kDefaultGrain + 8 * 3 + 5;  // several chunks and a ragged tail
        std::vector<Vec3> base(n);
        for (std::size_t i = 0; i < n; ++i)
            base[i] = {std::sin(0.37f * float(i)) * 3.0f, std::cos(0.11f * float(i)) * 2.0f - 1.0f, float(i % 97) * 0.01f};
        auto plain = [](const std::vector<Vec3>& pts) {
            Box b;
            for (const Vec3& p : pts)
                if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) b.include(p);
            return b;
        };
        auto same = [](const Box& a, const Box& b) {
            return std::memcmp(&a.min, &b.min, sizeof(Vec3)) == 0 && std::memcmp(&a.max, &b.max, sizeof(Vec3)) == 0;
        };
        QVERIFY(same(finiteBounds(base), plain(base)));
        const float bad[3] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
        // The extreme point of the set is the one spoiled, so leaving it in would show.
        for (std::size_t at : {std::size_t{0}, std::size_t{3}, std::size_t{7}, kDefaultGrain + 5, n - 1, n - 3})
            for (int axis = 0; axis < 3; ++axis)
                for (float v : bad) {
                    std::vector<Vec3> pts = base;
                    pts[at] = {40.0f, -40.0f, 40.0f};
                    (axis == 0 ? pts[at].x : axis == 1 ? pts[at].y : pts[at].z) = v;
                    const Box got = finiteBounds(pts), want = plain(pts);
                    QVERIFY2(same(got, want), qPrintable(QString("non-finite coordinate %1 of point %2").arg(axis).arg(at)));
                    QVERIFY(got.max.x < 40.0f && got.min.y > -40.0f);
                }
        QVERIFY(finiteBounds(std::vector<Vec3>(9, Vec3{NAN, 0.0f, 0.0f})).empty());
    }

    // runOnThisThread keeps a branch's loops on the thread that runs it: inside it, every chunk
    // of a loop, of a reduction and of a nested pair of branches runs on the calling thread,
    // while the other branch of a parallelInvoke may still spread; the reduction gives what it
    // gives spread over the threads (its chunks do not depend on them).
    void loopsInsideRunOnThisThreadStayOnTheCallingThread() {
        ThreadLimit limit(2);
        const std::size_t n = 64 * 1024;
        std::vector<std::thread::id> ranOn(n);
        std::vector<float> values(n);
        for (std::size_t i = 0; i < n; ++i) values[i] = std::sin(0.01f * float(i));
        auto sum = [&] {
            return parallelReduce(
                n, 0.0f,
                [&](std::size_t b, std::size_t e) {
                    float acc = 0.0f;
                    for (std::size_t i = b; i < e; ++i) acc += values[i];
                    return acc;
                },
                [](float a, float b) { return a + b; }, 64);
        };
        const float spread = sum();
        float here = 0.0f;
        std::thread::id caller, other[2];
        std::atomic<int> otherChunks{0};
        parallelInvoke(
            [&] {
                runOnThisThread([&] {
                    caller = std::this_thread::get_id();
                    parallelFor(n, [&](std::size_t b, std::size_t e) {
                        for (std::size_t i = b; i < e; ++i) ranOn[i] = std::this_thread::get_id();
                    }, 16);
                    here = sum();
                    parallelInvoke([&] { other[0] = std::this_thread::get_id(); },
                                   [&] { other[1] = std::this_thread::get_id(); });
                });
            },
            [&] {
                parallelFor(n, [&](std::size_t, std::size_t) { ++otherChunks; }, 16);
            });
        QCOMPARE(std::count(ranOn.begin(), ranOn.end(), caller), std::ptrdiff_t(n));
        QCOMPARE(other[0], caller);
        QCOMPARE(other[1], caller);
        QVERIFY(std::memcmp(&here, &spread, sizeof(float)) == 0);
        QVERIFY(otherChunks.load() >= int(n / 16));  // the other branch ran every chunk of its loop
    }
};

QTEST_APPLESS_MAIN(Threads)
#include "test_threads.moc"
