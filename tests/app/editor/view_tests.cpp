// GUI tests of the View menu's viewer preferences.
#include <QAction>
#include <QApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QTest>

#include "editor_test_util.h"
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
    }
    void cleanupTestCase() { QSettings().remove("previewResolution"); }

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
};

QTEST_MAIN(ViewTests)
#include "view_tests.moc"
