// GUI tests of the View menu's viewer preferences.
#include <QAction>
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
};

QTEST_MAIN(ViewTests)
#include "view_tests.moc"
