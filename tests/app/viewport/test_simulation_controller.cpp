// The simulation controller: a worker thread steps, the GUI thread only posts commands and
// reads immutable snapshots. No timing assertions: only which thread did what, and that frames advance.
#include <QtTest/QtTest>

#include <thread>

#include "simulation_controller.h"
#include "small_scene.h"

using namespace pyro::app;
using viewporttest::smallScene;

class ControllerTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void theControllerStepsOnItsOwnThreadAndNeverBlocksTheGui() {
        SimulationController c;
        QVERIFY(c.workerThreadId() != std::thread::id());
        QVERIFY(c.workerThreadId() != std::this_thread::get_id());
        QThread* gui = QThread::currentThread();
        int deliveredOnGui = 0, deliveredElsewhere = 0;
        connect(&c, &SimulationController::frameReady, this, [&] {
            (QThread::currentThread() == gui ? deliveredOnGui : deliveredElsewhere)++;
        });
        QSignalSpy playing(&c, &SimulationController::playingChanged);
        c.setScene(smallScene(), true);
        c.play();
        QCOMPARE(playing.count(), 1);
        QVERIFY(c.isPlaying());
        // The GUI thread keeps running its event loop while frames advance on the worker.
        QTRY_VERIFY_WITH_TIMEOUT(c.frame() >= 5, 60000);
        QTRY_VERIFY_WITH_TIMEOUT(deliveredOnGui >= 3, 60000);
        QCOMPARE(deliveredElsewhere, 0);
        auto s = c.latest();
        QVERIFY(s);
        QVERIFY(s->frame >= 1);
        QVERIFY(!s->tracerPosition.empty());
        QCOMPARE(s->tracerPosition.size(), s->tracerSmoke.size());
        QCOMPARE(s->layers.size(), std::size_t(3));
        // Live tuning while playing: the particles and the frame count carry on.
        auto tuned = smallScene();
        tuned.simulation.emitters[0].tracerRate = 3000.0f;
        const auto before = c.frame();
        c.setScene(tuned, false);
        QTRY_VERIFY_WITH_TIMEOUT(c.frame() > before + 2, 60000);
        c.pause();
        QVERIFY(!c.isPlaying());
    }

    void stepAndResetAreExact() {
        SimulationController c;
        c.setScene(smallScene(), true);
        QVERIFY(c.runFramesBlocking(3, 60000));
        QCOMPARE(c.frame(), std::uint64_t(3));
        c.stepOnce();
        QTRY_COMPARE_WITH_TIMEOUT(c.frame(), std::uint64_t(4), 60000);
        c.reset();
        QTRY_COMPARE_WITH_TIMEOUT(c.latest()->frame, std::uint64_t(0), 60000);
        QVERIFY(c.runFramesBlocking(2, 60000));
        QCOMPARE(c.latest()->frame, std::uint64_t(2));
    }

    // Frames carry the velocity grid only while the velocity-slice view asks for it (the whole
    // grid costs the simulation a second solve of the points no particle reads); asking for it
    // while paused publishes the frame on screen again, with the whole grid.
    void framesCarryTheVelocityGridOnlyWhenAskedFor() {
        SimulationController c;
        c.setScene(smallScene(), true);
        QVERIFY(c.runFramesBlocking(4, 60000));
        QVERIFY(c.latest()->velocity.empty());
        c.setVelocityWanted(true);
        QTRY_VERIFY_WITH_TIMEOUT(!c.latest()->velocity.empty(), 60000);
        const auto s = c.latest();
        QCOMPARE(s->frame, std::uint64_t(4));  // the same frame, not a new step
        QCOMPARE(s->velocity.size(), s->diagnostics.gridPoints);
        QVERIFY(s->diagnostics.gridPointsComputed <= s->diagnostics.gridPoints);
        QVERIFY(c.runFramesBlocking(1, 60000));
        QVERIFY(!c.latest()->velocity.empty());
        c.setVelocityWanted(false);
        QVERIFY(c.runFramesBlocking(1, 60000));
        QVERIFY(c.latest()->velocity.empty());
    }

    void aBadSceneBecomesASimulationErrorSignal() {
        SimulationController c;
        QSignalSpy errors(&c, &SimulationController::simulationError);
        auto bad = smallScene();
        bad.simulation.solver.timeStep = -1.0f;  // invalid: core throws InvalidDescriptionError
        c.setScene(bad, true);
        c.play();
        QTRY_COMPARE_WITH_TIMEOUT(errors.count(), 1, 60000);
        QVERIFY(!errors.first().first().toString().isEmpty());
        QVERIFY(!c.hasSimulation());
        QVERIFY(!c.runFramesBlocking(1, 60000));
        // A good scene afterwards works.
        c.setScene(smallScene(), true);
        c.play();
        QTRY_VERIFY_WITH_TIMEOUT(c.frame() >= 1, 60000);
    }

    void runningWithoutASceneFailsQuickly() {
        SimulationController c;
        QVERIFY(!c.runFramesBlocking(1, 60000));
        QVERIFY(!c.latest());
    }
};

QTEST_GUILESS_MAIN(ControllerTest)
#include "test_simulation_controller.moc"
