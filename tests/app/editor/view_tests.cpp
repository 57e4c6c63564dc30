// GUI tests of the View menu's viewer preferences.
#include <QAction>
#include <QTemporaryDir>
#include <QFile>
#include <cmath>
#include <memory>
#include <set>
#include <tuple>
#include <QApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QTest>

#include "editor_test_util.h"
#include "guides.h"
#include "node_canvas.h"
#include "document.h"
#include "main_window.h"
#include "simulation_controller.h"
#include "viewport_widget.h"

using namespace pyro;
using namespace pyro::editor;

class ViewTests : public QObject {
    Q_OBJECT
    static QAction* item(MainWindow& w, const char* key) {
        return w.findChild<QAction*>(QStringLiteral("previewResolution_") + QLatin1String(key));
    }

private Q_SLOTS:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().remove("previewResolution");
        QSettings().remove("guides");
    }
    void cleanupTestCase() {
        QSettings().remove("previewResolution");
        QSettings().remove("guides");
    }

    void thePreviewResolutionIsAutomaticUntilTheUserChoosesOne() {
        MainWindow w(testutil::noAutosave());
        QVERIFY(w.viewport()->autoRenderScale());
        QAction* automatic = item(w, "auto");
        QVERIFY(automatic && automatic->isChecked());
        for (const char* k : {"1", "0.5", "0.25"}) QVERIFY(item(w, k) && !item(w, k)->isChecked());
    }

    void aPreviewResolutionChosenInTheViewMenuDrivesTheViewportAndIsRemembered() {
        {
            MainWindow w(testutil::noAutosave());
            item(w, "0.5")->trigger();
            QCOMPARE(w.viewport()->renderScale(), 0.5);
            QVERIFY(!w.viewport()->autoRenderScale());
            QVERIFY(item(w, "0.5")->isChecked());
            QVERIFY(!item(w, "auto")->isChecked());
            QCOMPARE(QSettings().value("previewResolution").toString(), QStringLiteral("0.5"));
        }
        {
            MainWindow w(testutil::noAutosave());  // a new session reads the choice back
            QCOMPARE(w.viewport()->renderScale(), 0.5);
            QVERIFY(!w.viewport()->autoRenderScale());
            QVERIFY(item(w, "0.5")->isChecked());
            item(w, "0.25")->trigger();
            QCOMPARE(w.viewport()->renderScale(), 0.25);
            item(w, "auto")->trigger();
            QVERIFY(w.viewport()->autoRenderScale());
            QVERIFY(item(w, "auto")->isChecked());
            QVERIFY(!item(w, "0.25")->isChecked());
        }
        QSettings().setValue("previewResolution", "nonsense");  // a hand-edited setting
        MainWindow w(testutil::noAutosave());
        QVERIFY(w.viewport()->autoRenderScale());
        QVERIFY(item(w, "auto")->isChecked());
    }

    // Guides follow the selection by default: nothing until a node with a shape is selected,
    // then its outline alone in its full colour; "All Nodes" adds the others at half brightness
    // (a muted node has none); "None" clears them. The choice is remembered.
    void theGuidesFollowTheSelectionAndTheViewMenu() {
        auto guide = [](MainWindow& w, const char* key) {
            return w.findChild<QAction*>(QStringLiteral("guides_") + QLatin1String(key));
        };
        auto colours = [](const std::vector<float>& lines) {
            std::set<std::tuple<float, float, float>> c;
            for (std::size_t i = 0; i + 5 < lines.size(); i += 6) c.insert({lines[i + 3], lines[i + 4], lines[i + 5]});
            return c;
        };
        auto key = [](app::GuideColor c) { return std::tuple<float, float, float>{c.r, c.g, c.b}; };
        {
            MainWindow w(testutil::noAutosave());
            QString error;
            QVERIFY2(w.document()->load(PYROGRAPH_SOURCE_DIR "/presets/fire-whirl.json", &error), qPrintable(error));
            QVERIFY(guide(w, "selected")->isChecked());
            QVERIFY(w.viewport()->guideLines().empty());
            w.canvas()->nodeScene()->selectNodes({"whirl"});
            const auto one = w.viewport()->guideLines();
            QVERIFY(!one.empty());
            QVERIFY(colours(one) == (std::set<std::tuple<float, float, float>>{key(app::forceGuideColor(true))}));
            w.canvas()->nodeScene()->selectNodes({"solver1"});  // no shape: no guide
            QVERIFY(w.viewport()->guideLines().empty());
            guide(w, "all")->trigger();
            const auto all = w.viewport()->guideLines();
            QVERIFY(colours(all) == (std::set<std::tuple<float, float, float>>{key(app::emitterGuideColor(false)),
                                                                              key(app::forceGuideColor(false))}));
            // An edit redraws them: a wider vortex core, a longer guide.
            w.canvas()->nodeScene()->selectNodes({"whirl"});
            const std::size_t before = w.viewport()->guideLines().size();
            QVERIFY(w.document()->setParam("whirl", "height", 3.0));
            QVERIFY(w.viewport()->guideLines().size() > before);  // the column's ends and middle
            w.document()->setMuted({"whirl"}, true);
            const auto muted = w.viewport()->guideLines();
            QVERIFY(muted.size() < before);
            guide(w, "none")->trigger();
            QVERIFY(w.viewport()->guideLines().empty());
            w.document()->undoStack()->setClean();
        }
        MainWindow w(testutil::noAutosave());  // a new session reads the choice back
        QVERIFY(guide(w, "none")->isChecked());
        guide(w, "selected")->trigger();
    }

    // View > Flipbook Frame shows what a flipbook cell holds, and is remembered. The frame is
    // where a cell's picture lies in the widget: a world point lands at the same place in both,
    // up to the scale of the square (the cell is rendered with the widget's camera).
    void theFlipbookFrameIsWhereACellsPictureLiesInTheView() {
        QSettings().remove("flipbookFrame");
        {
            MainWindow w(testutil::noAutosave());
            auto* action = w.findChild<QAction*>("flipbookFrameAction");
            QVERIFY(action && !action->isChecked() && !w.viewport()->showFlipbookFrame());
            action->trigger();
            QVERIFY(w.viewport()->showFlipbookFrame());
        }
        MainWindow w(testutil::noAutosave());
        QVERIFY(w.viewport()->showFlipbookFrame());  // remembered
        const QSize widget(900, 500), cell(256, 256);
        const QRectF frame = app::ViewportWidget::flipbookFrame(widget);
        QCOMPARE(frame, QRectF(200, 0, 500, 500));
        w.viewport()->setCamera(QVector3D(0.1f, 0.5f, -0.2f), 3.0f, 30.0f, 15.0f);
        for (const Vec3 p : {Vec3{0, 0, 0}, Vec3{0.6f, 1.2f, 0.1f}, Vec3{-0.5f, 0.2f, 0.4f}}) {
            const QPointF inView = w.viewport()->project(p, widget), inCell = w.viewport()->project(p, cell);
            const QPointF expected = frame.topLeft() + inCell * (frame.width() / cell.width());
            QVERIFY2(std::hypot(inView.x() - expected.x(), inView.y() - expected.y()) < 1e-3,
                     qPrintable(QStringLiteral("(%1, %2) against (%3, %4)").arg(inView.x()).arg(inView.y()).arg(expected.x()).arg(expected.y())));
        }
        w.findChild<QAction*>("flipbookFrameAction")->trigger();
        QVERIFY(!w.viewport()->showFlipbookFrame());
        QSettings().remove("flipbookFrame");
    }

    // Ctrl+drag in the viewport turns the active Output's key light at 0.4° a pixel: a drag up
    // raises it, a drag to the right turns it right-handed about +y (azimuth atan2(z, x) falls).
    // The whole drag is one undo step, and undo gives the direction back exactly. The key light's
    // guide is shown with the Output node's guides and while dragging, and points along the edit.
    void aCtrlDragInTheViewportTurnsTheKeyLightAsOneUndoStep() {
        MainWindow w(testutil::noAutosave());
        QString error;
        QVERIFY2(w.document()->load(PYROGRAPH_SOURCE_DIR "/presets/campfire.json", &error), qPrintable(error));
        const nodes::Graph& g = w.document()->graph();
        QString output;
        for (const auto& n : g.nodes())
            if (n.type == "output") output = QString::fromStdString(n.id);
        QVERIFY(!output.isEmpty());
        const Vec3 start{-0.6f, 0.5f, 0.2f};
        QVERIFY(w.document()->setParam(output, "key_light_direction", nodes::ParamValue(start)));
        // The graph without its camera (editor.camera follows the viewport's, which the plain
        // drag below moves).
        auto text = [&g] {
            nodes::Graph copy = g;
            copy.camera = {};
            return nodes::graphToString(copy);
        };
        const auto before = text();
        const int steps = w.document()->undoStack()->count();

        QVERIFY(!w.viewport()->showKeyLightGuide());  // nothing selected
        w.canvas()->nodeScene()->selectNodes({output});
        QVERIFY(w.viewport()->showKeyLightGuide());
        const Vec3 unit = normalized(start);
        QVERIFY(length(w.viewport()->keyLightGuideDirection() - unit) < 1e-6f);  // the edit, not the drawn frame

        auto degrees = [](double r) { return r * 180.0 / 3.14159265358979323846; };
        const double azimuth0 = degrees(std::atan2(double(unit.z), double(unit.x)));
        const double elevation0 = degrees(std::asin(double(unit.y)));
        w.viewport()->resize(640, 480);
        bool draggingSeen = false;
        QObject::connect(w.viewport(), &app::ViewportWidget::keyLightDragged, &w,
                         [&] { draggingSeen = draggingSeen || w.viewport()->draggingKeyLight(); });
        // 25 px to the right and 50 px up: the azimuth falls by 10°, the elevation rises by 20°.
        testutil::dragWidget(w.viewport(), QPoint(300, 300), QPoint(325, 250), Qt::ControlModifier);
        QVERIFY(draggingSeen);
        QVERIFY(!w.viewport()->draggingKeyLight());
        const Vec3 turned = g.findNode(output.toStdString())->getVec3("key_light_direction");
        QVERIFY2(std::fabs(length(turned) - 1.0f) < 1e-5f, "the turned direction is not unit length");
        const double azimuth = degrees(std::atan2(double(turned.z), double(turned.x)));
        const double elevation = degrees(std::asin(double(turned.y)));
        QVERIFY2(std::fabs(azimuth - (azimuth0 - 10.0)) < 0.01, qPrintable(QString::number(azimuth)));
        QVERIFY2(std::fabs(elevation - (elevation0 + 20.0)) < 0.01, qPrintable(QString::number(elevation)));
        QVERIFY(length(w.viewport()->keyLightGuideDirection() - turned) < 1e-6f);
        QCOMPARE(w.document()->undoStack()->count(), steps + 1);
        // The preview's next frame is lit from there: the drag is an edit like any other.
        w.pushSceneNow(false);
        QVERIFY(w.controller()->runFramesBlocking(1));
        QVERIFY(w.controller()->latest() && w.controller()->latest()->lighting.keyDirection == turned);

        // A drag far up stops short of the zenith, where the azimuth would be lost.
        testutil::dragWidget(w.viewport(), QPoint(300, 400), QPoint(300, 0), Qt::ControlModifier);
        const Vec3 high = g.findNode(output.toStdString())->getVec3("key_light_direction");
        QVERIFY(std::fabs(degrees(std::asin(double(high.y))) - app::kKeyLightMaxElevationDeg) < 0.01);
        QCOMPARE(w.document()->undoStack()->count(), steps + 2);

        w.document()->undoStack()->undo();
        w.document()->undoStack()->undo();
        QCOMPARE(text(), before);

        // An undo in the middle of a drag ends it, and the undo stands: the moves after it orbit.
        auto send = [&](QEvent::Type t, QPoint p, Qt::MouseButtons buttons, Qt::KeyboardModifiers mods) {
            QMouseEvent e(t, QPointF(p), w.viewport()->mapToGlobal(QPointF(p)), Qt::LeftButton, buttons, mods);
            QApplication::sendEvent(w.viewport(), &e);
        };
        send(QEvent::MouseButtonPress, QPoint(300, 300), Qt::LeftButton, Qt::ControlModifier);
        send(QEvent::MouseMove, QPoint(310, 290), Qt::LeftButton, Qt::ControlModifier);
        QVERIFY(w.viewport()->draggingKeyLight());
        QVERIFY(text() != before);
        w.document()->undoStack()->undo();
        QVERIFY(!w.viewport()->draggingKeyLight());
        QCOMPARE(text(), before);
        send(QEvent::MouseMove, QPoint(330, 270), Qt::LeftButton, Qt::ControlModifier);
        send(QEvent::MouseButtonRelease, QPoint(330, 270), Qt::NoButton, Qt::ControlModifier);
        QCOMPARE(text(), before);
        QVERIFY(w.document()->undoStack()->canRedo());  // the redo is not lost to a new step
        // A drag whose release went elsewhere (a dialog opened by a Ctrl shortcut took the focus
        // and the mouse) ends when the viewport loses the focus.
        send(QEvent::MouseButtonPress, QPoint(300, 300), Qt::LeftButton, Qt::ControlModifier);
        QVERIFY(w.viewport()->draggingKeyLight());
        QFocusEvent focusOut(QEvent::FocusOut, Qt::ActiveWindowFocusReason);
        QApplication::sendEvent(w.viewport(), &focusOut);
        QVERIFY(!w.viewport()->draggingKeyLight());
        QCOMPARE(text(), before);

        // A drag without Ctrl orbits the camera and leaves the light alone.
        const float yaw = w.viewport()->cameraAxes().right.x();
        testutil::dragWidget(w.viewport(), QPoint(300, 300), QPoint(400, 300), Qt::NoModifier);
        QCOMPARE(text(), before);
        QVERIFY(w.viewport()->cameraAxes().right.x() != yaw);
        w.document()->undoStack()->setClean();
    }

    // A preset opens with the camera it was saved with (editor.camera), the camera as it is
    // goes into the next save, moving it is not an edit, and open -> save gives the same bytes.
    void aPresetOpensWithItsSavedCameraAndSavesTheCurrentOne() {
        QTemporaryDir tmp;
        const QString copy = tmp.filePath("candle.json");
        QVERIFY(QFile::copy(PYROGRAPH_SOURCE_DIR "/presets/candle.json", copy));
        QFile::setPermissions(copy, QFile::ReadOwner | QFile::WriteOwner);
        {
            MainWindow w(testutil::noAutosave());
            QVERIFY(w.openFile(copy));
            QTRY_VERIFY(std::fabs(w.viewport()->cameraDistance() - 0.7f) < 1e-6f);
            const nodes::ViewportCamera& saved = w.document()->graph().camera;
            QVERIFY(std::fabs(w.viewport()->cameraYaw() - float(saved.yaw)) < 1e-5f);
            QVERIFY(std::fabs(w.viewport()->cameraPitch() - float(saved.pitch)) < 1e-5f);
            QVERIFY(std::fabs(w.viewport()->cameraTarget().y() - saved.target.y) < 1e-6f);
            const QString again = tmp.filePath("again.json");
            QVERIFY(w.document()->save(again, nullptr));
            QFile a(copy), b(again);
            QVERIFY(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
            QCOMPARE(b.readAll(), a.readAll());  // open -> save: the same bytes, camera included

            w.viewport()->setCamera(QVector3D(0.1f, 0.3f, -0.2f), 1.25f, -40.0f, 22.5f);
            QVERIFY(!w.document()->isDirty());  // a view change is not an edit
            QVERIFY(w.document()->save(copy, nullptr));
        }
        MainWindow w(testutil::noAutosave());
        QVERIFY(w.openFile(copy));
        QTRY_VERIFY(std::fabs(w.viewport()->cameraDistance() - 1.25f) < 1e-6f);
        QVERIFY(std::fabs(w.viewport()->cameraYaw() - -40.0f) < 1e-5f);
        QVERIFY(std::fabs(w.viewport()->cameraPitch() - 22.5f) < 1e-5f);
        QVERIFY((w.viewport()->cameraTarget() - QVector3D(0.1f, 0.3f, -0.2f)).length() < 1e-6f);
    }

    // A window closed in the middle of a key-light drag goes quietly: the drag's end, signalled
    // as the viewport loses the focus, reaches nothing already destroyed.
    void aWindowClosedMidDragGoesQuietly() {
        auto w = std::make_unique<MainWindow>(testutil::noAutosave());
        w->resize(900, 700);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        QString error;
        QVERIFY2(w->document()->load(PYROGRAPH_SOURCE_DIR "/presets/candle.json", &error), qPrintable(error));
        QMouseEvent press(QEvent::MouseButtonPress, QPointF(100, 100), w->viewport()->mapToGlobal(QPointF(100, 100)),
                          Qt::LeftButton, Qt::LeftButton, Qt::ControlModifier);
        QApplication::sendEvent(w->viewport(), &press);
        QVERIFY(w->viewport()->draggingKeyLight());
        // Before ~MainWindow disconnected the viewport, this wrote into destroyed members; it
        // crashed the test binary once (glibc's "unaligned tcache chunk"), not every time.
        w.reset();
    }
};

QTEST_MAIN(ViewTests)
#include "view_tests.moc"
