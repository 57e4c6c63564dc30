// The timeline under the viewport: scrubbing back through the preview's cached frames, stepping
// through them, and playing them again, driven through the slider's keys and the transport's
// actions. The simulation only runs forward: none of this may step it, until the view passes
// the newest cached frame.
#include <QAction>
#include <QLabel>
#include <QSettings>
#include <QSlider>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTest>

#include "document.h"
#include "editor_test_util.h"
#include "main_window.h"
#include "simulation_controller.h"
#include "timeline.h"
#include "viewport_widget.h"

using namespace pyro;
using namespace pyro::editor;

class TimelineTests : public QObject {
    Q_OBJECT
    static QAction* action(MainWindow& w, const char* name) { return w.findChild<QAction*>(QLatin1String(name)); }
    static QString frameText(MainWindow& w) { return w.findChild<QLabel*>("frameLabel")->text(); }

    // Opens the campfire and simulates `frames` frames, paused, until the timeline shows the last.
    static bool runTo(MainWindow& w, int frames) {
        if (!w.openFile(QStringLiteral(PYROGRAPH_SOURCE_DIR "/presets/campfire.json"))) return false;
        w.pushSceneNow(true);
        if (!w.controller()->runFramesBlocking(frames)) return false;
        return QTest::qWaitFor([&] { return w.timeline()->shownFrame() == std::uint64_t(frames); }, 30000);
    }

private Q_SLOTS:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().remove("loopCachePlayback");
    }
    void cleanupTestCase() { QSettings().remove("loopCachePlayback"); }

    // Home on the slider goes to the first cached frame while the fire plays: the simulation
    // pauses, the viewport draws that very cached snapshot, and the frame counter says so.
    void scrubbingTheTimelineShowsACachedFrameAndPausesTheSimulation() {
        MainWindow w(testutil::noAutosave());  // not shown: offscreen cannot host the GL viewport; keys go to the slider
        QVERIFY(runTo(w, 30));
        action(w, "playAction")->trigger();
        QVERIFY(w.controller()->isPlaying());
        QSlider* slider = w.timeline()->slider();
        QTest::keyClick(slider, Qt::Key_Home);
        QVERIFY(!w.controller()->isPlaying());
        QVERIFY(w.timeline()->isScrubbed());
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(0));
        QVERIFY(w.viewport()->snapshot() == w.controller()->cache().at(0));
        QCOMPARE(frameText(w), QStringLiteral("Frame 0 (cached)"));
        QVERIFY(!action(w, "playAction")->isChecked());
        for (int i = 0; i < 3; ++i) QTest::keyClick(slider, Qt::Key_Right);
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(3));
        QVERIFY(w.viewport()->snapshot() == w.controller()->cache().at(3));
        // Frames published before the pause reach the GUI afterwards: they must not end the scrub.
        // The step that was running when it paused may still finish (at most that one); after it
        // nothing is simulated.
        const std::uint64_t atPause = w.controller()->frame();
        QTest::qWait(300);
        QVERIFY(w.timeline()->isScrubbed());
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(3));
        QVERIFY(w.viewport()->snapshot() == w.controller()->cache().at(3));
        const std::uint64_t settled = w.controller()->frame();
        QVERIFY2(settled <= atPause + 1, qPrintable(QStringLiteral("%1 frames after the pause").arg(settled - atPause)));
        QTest::qWait(300);
        QCOMPARE(w.controller()->frame(), settled);  // nothing was simulated meanwhile
        QVERIFY(w.timeline()->isScrubbed());
    }

    // File ▸ New starts a graph that does not compile yet: the preview must not go on showing
    // the previous document's fire. It shows an empty scene, a new run, from frame 0.
    void aNewGraphShowsNothingRatherThanThePreviousFire() {
        MainWindow w(testutil::noAutosave());
        QVERIFY(runTo(w, 20));
        const auto before = w.controller()->latest();
        QVERIFY(before && !before->tracerPosition.empty());
        action(w, "newAction")->trigger();
        QVERIFY(w.document()->graph().nodes().empty());
        QVERIFY2(QTest::qWaitFor([&] {
                     const auto s = w.controller()->latest();
                     return s && s->sceneRevision != before->sceneRevision;
                 }, 30000),
                 "the preview kept the previous document's run");
        QVERIFY(w.controller()->runFramesBlocking(3));
        const auto after = w.controller()->latest();
        QVERIFY(after->tracerPosition.empty() && after->vortonPosition.empty() && after->layers.empty());
        QVERIFY2(w.statusBar()->currentMessage().contains("Nothing to preview"), qPrintable(w.statusBar()->currentMessage()));
        // A broken edit of a graph that did compile keeps its last good scene running.
        QVERIFY(runTo(w, 5));
        const auto good = w.controller()->latest();
        QVERIFY(!good->tracerPosition.empty());
        w.document()->removeNodes({"solver1"});
        QCoreApplication::processEvents();
        QVERIFY(w.controller()->runFramesBlocking(2));
        QVERIFY(!w.controller()->latest()->tracerPosition.empty());
        QCOMPARE(w.controller()->latest()->sceneRevision, good->sceneRevision);
        w.document()->undoStack()->setClean();
    }

    // Step Back and Step walk the cache one frame at a time without simulating; Step at the
    // newest cached frame simulates the next one.
    void stepAndStepBackWalkTheCacheWithoutSimulating() {
        MainWindow w(testutil::noAutosave());
        QVERIFY(runTo(w, 20));
        action(w, "stepBackAction")->trigger();
        action(w, "stepBackAction")->trigger();
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(18));
        QCOMPARE(frameText(w), QStringLiteral("Frame 18 (cached)"));
        QCOMPARE(w.controller()->frame(), std::uint64_t(20));
        action(w, "stepAction")->trigger();
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(19));
        action(w, "stepAction")->trigger();
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(20));
        QVERIFY(!w.timeline()->isScrubbed());  // the newest cached frame is the live one
        QCOMPARE(frameText(w), QStringLiteral("Frame 20"));
        QCOMPARE(w.controller()->frame(), std::uint64_t(20));
        action(w, "stepAction")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(w.timeline()->shownFrame(), std::uint64_t(21), 30000);
        QCOMPARE(w.controller()->frame(), std::uint64_t(21));
        QCOMPARE(w.controller()->cache().range().first, std::uint64_t(0));
        // Step Back stops at the first cached frame.
        w.timeline()->showFrame(0);
        action(w, "stepBackAction")->trigger();
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(0));
    }

    // Play on a cached frame plays the cache, frame after frame, then goes on simulating from
    // the newest frame: the run continues (no reset), and no cached frame is simulated again.
    void playingFromACachedFramePlaysTheCacheThenGoesOnLive() {
        MainWindow w(testutil::noAutosave());
        QVERIFY(runTo(w, 12));
        w.timeline()->showFrame(4);
        std::vector<std::pair<quint64, bool>> shown;
        connect(w.timeline(), &Timeline::frameShown, this,
                [&](quint64 f, bool cached) { shown.emplace_back(f, cached); });
        action(w, "playAction")->trigger();
        QVERIFY(action(w, "playAction")->isChecked());
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->frame() >= 16, 60000);
        action(w, "playAction")->trigger();  // pause
        QVERIFY(!w.controller()->isPlaying());
        QVERIFY(shown.size() >= 12);
        for (std::size_t i = 0; i < shown.size(); ++i) {
            QCOMPARE(shown[i].first, quint64(5 + i));  // every frame once, in order
            QCOMPARE(shown[i].second, 5 + i < 12);     // cached up to the newest, then live
        }
        QCOMPARE(w.controller()->cache().range().first, std::uint64_t(0));  // the same run
    }

    // With Loop Cache Playback on, Play on a cached frame plays to the newest and starts again
    // at the first, every frame from the cache: nothing is simulated, and the choice is kept.
    void withLoopOnTheCachePlaysRoundAndNothingIsSimulated() {
        MainWindow w(testutil::noAutosave());
        QVERIFY(runTo(w, 8));
        QAction* loop = action(w, "loopAction");
        QVERIFY(loop && loop->isCheckable() && !loop->isChecked());
        loop->trigger();
        QVERIFY(w.timeline()->loop());
        w.timeline()->showFrame(5);
        std::vector<std::pair<quint64, bool>> shown;
        connect(w.timeline(), &Timeline::frameShown, this,
                [&](quint64 f, bool cached) { shown.emplace_back(f, cached); });
        action(w, "playAction")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(shown.size() >= 14, 30000);  // 6, 7, 8, 0, ... 8, 0
        action(w, "playAction")->trigger();
        QVERIFY(!w.timeline()->isPlaying());
        for (std::size_t i = 0; i < shown.size(); ++i) {
            QCOMPARE(shown[i].first, quint64((6 + i) % 9));
            QVERIFY(shown[i].second);  // the newest frame too: the loop stays on the cache
        }
        QCOMPARE(w.controller()->frame(), std::uint64_t(8));
        QVERIFY(QSettings().value("loopCachePlayback").toBool());
        loop->trigger();
        QVERIFY(!QSettings().value("loopCachePlayback").toBool());
    }

    // Reset while scrubbed: the cache starts a new run at frame 0, shown live.
    void aResetStartsANewRun() {
        MainWindow w(testutil::noAutosave());
        QVERIFY(runTo(w, 10));
        w.timeline()->showFrame(5);
        QVERIFY(w.timeline()->isScrubbed());
        action(w, "resetAction")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(!w.timeline()->isScrubbed() && w.timeline()->shownFrame() == 0, 30000);
        QCOMPARE(w.controller()->cache().range().first, std::uint64_t(0));
        QCOMPARE(w.controller()->cache().range().last, std::uint64_t(0));
        QCOMPARE(w.timeline()->slider()->maximum(), 0);
        QCOMPARE(frameText(w), QStringLiteral("Frame 0"));
    }
};

QTEST_MAIN(TimelineTests)
#include "timeline_tests.moc"
