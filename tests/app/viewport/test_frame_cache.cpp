// The preview's playback cache (FrameCache): one run of consecutive frames, newest last, held
// within a budget of bytes, oldest dropped first. And the controller caches every frame it
// publishes. No GL, no X server.
#include <QtTest/QtTest>

#include "frame_cache.h"
#include "simulation_controller.h"
#include "small_scene.h"

using namespace pyro::app;
using viewporttest::smallScene;

namespace {

// A snapshot of frame `frame` holding `tracers` tracers (their arrays are what it weighs).
std::shared_ptr<const FrameSnapshot> frameOf(std::uint64_t frame, std::size_t tracers = 1000) {
    auto s = std::make_shared<FrameSnapshot>();
    s->frame = frame;
    s->tracerPosition.resize(tracers);
    s->tracerFuel.resize(tracers);
    s->tracerFlame.resize(tracers);
    s->tracerSmoke.resize(tracers);
    s->tracerTemperature.resize(tracers);
    return s;
}

}  // namespace

class FrameCacheTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // A snapshot weighs its struct and its arrays' elements: 1,000 tracers are 1,000 positions
    // (12 bytes) and four scalars (4 bytes each), 28,000 bytes.
    void aSnapshotWeighsItsArrays() {
        const auto s = frameOf(0, 1000);
        QCOMPARE(FrameCache::bytesOf(*s), sizeof(FrameSnapshot) + std::size_t(1000 * (12 + 4 * 4)));
    }

    // Ten frames into a budget that holds four: the newest four stay, in order, each the very
    // snapshot that was added.
    void theCacheKeepsTheNewestFramesWithinItsBudget() {
        const std::size_t one = FrameCache::bytesOf(*frameOf(0));
        FrameCache cache(4 * one + one / 2);
        std::vector<std::shared_ptr<const FrameSnapshot>> added;
        for (std::uint64_t f = 0; f < 10; ++f) {
            added.push_back(frameOf(f));
            cache.add(added.back());
            QVERIFY(cache.range().bytes <= cache.budget());
        }
        const FrameCache::Range r = cache.range();
        QVERIFY(!r.empty);
        QCOMPARE(r.first, std::uint64_t(6));
        QCOMPARE(r.last, std::uint64_t(9));
        QCOMPARE(r.bytes, 4 * one);
        for (std::uint64_t f = 0; f < 6; ++f) QVERIFY(!cache.at(f));
        for (std::uint64_t f = 6; f < 10; ++f) QVERIFY(cache.at(f) == added[f]);
        QVERIFY(!cache.at(10));
        // A smaller budget drops the oldest at once; the newest frame stays even past any budget.
        cache.setBudget(2 * one);
        QCOMPARE(cache.range().first, std::uint64_t(8));
        cache.setBudget(1);
        QCOMPARE(cache.range().first, std::uint64_t(9));
        QCOMPARE(cache.range().last, std::uint64_t(9));
    }

    // A frame that does not follow the newest (a reset to 0, another simulation) starts a new
    // run; the newest frame again (a live edit, the velocity view) replaces it and keeps the
    // frames before it.
    void aFrameOutOfSequenceStartsANewRunAndTheNewestAgainReplacesIt() {
        FrameCache cache;
        for (std::uint64_t f = 0; f < 5; ++f) cache.add(frameOf(f));
        const auto again = frameOf(4, 2000);
        cache.add(again);
        QCOMPARE(cache.range().first, std::uint64_t(0));
        QCOMPARE(cache.range().last, std::uint64_t(4));
        QVERIFY(cache.at(4) == again);
        QCOMPARE(cache.range().bytes, 4 * FrameCache::bytesOf(*frameOf(0)) + FrameCache::bytesOf(*again));
        cache.add(frameOf(0));
        QCOMPARE(cache.range().first, std::uint64_t(0));
        QCOMPARE(cache.range().last, std::uint64_t(0));
        cache.add(frameOf(7));  // a gap
        QCOMPARE(cache.range().first, std::uint64_t(7));
        cache.clear();
        QVERIFY(cache.range().empty);
        QVERIFY(!cache.at(7));
    }

    // The controller caches every frame it publishes, before it says the frame is ready: after
    // 12 steps the cache holds frames 0 to 12, and the newest is the snapshot latest() gives.
    void theControllerCachesEveryFrameItPublishes() {
        SimulationController c;
        c.setScene(smallScene(), true);
        QVERIFY(c.runFramesBlocking(12, 60000));
        const FrameCache::Range r = c.cache().range();
        QVERIFY(!r.empty);
        QCOMPARE(r.first, std::uint64_t(0));
        QCOMPARE(r.last, std::uint64_t(12));
        QVERIFY(c.cache().at(12) == c.latest());
        for (std::uint64_t f = 0; f <= 12; ++f) QCOMPARE(c.cache().at(f)->frame, f);
        c.reset();  // a reset's frame 0 starts a new run
        QTRY_VERIFY_WITH_TIMEOUT(c.cache().range().last == 0, 60000);
        QCOMPARE(c.cache().range().first, std::uint64_t(0));
    }
};

QTEST_GUILESS_MAIN(FrameCacheTest)
#include "test_frame_cache.moc"
