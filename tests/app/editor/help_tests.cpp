// The Help menu: the user guide opens rendered, the shortcuts window lists every shortcut the
// window's actions have (read from the actions themselves), and About names the version and the
// libraries. Each window is opened through its menu action and read while it is up.
#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QKeySequence>
#include <QMenuBar>
#include <QStandardPaths>
#include <QTest>
#include <QTextBrowser>
#include <QTimer>

#include "help.h"
#include "editor_test_util.h"
#include "main_window.h"

using namespace pyro::editor;

namespace {

// Triggers `action` and returns what the modal dialog it opens shows (its object name and its
// text as plain text), closing the dialog.
struct Shown {
    QString name, text, html;
};
Shown openAndRead(QAction* action) {
    Shown shown;
    QTimer poll;
    QObject::connect(&poll, &QTimer::timeout, [&] {
        auto* dlg = qobject_cast<QDialog*>(QApplication::activeModalWidget());
        if (!dlg) return;
        poll.stop();
        shown.name = dlg->objectName();
        if (auto* b = dlg->findChild<QTextBrowser*>("helpText")) {
            shown.text = b->toPlainText();
            shown.html = b->toHtml();
        }
        dlg->reject();
    });
    poll.start(10);
    action->trigger();
    return shown;
}

}  // namespace

class HelpTests : public QObject {
    Q_OBJECT

private Q_SLOTS:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
    }

    // F1 opens docs/user-guide.md rendered from Markdown: its title and a section heading show
    // as text, without the Markdown marks.
    void theUserGuideOpensRendered() {
        MainWindow w(testutil::noAutosave());
        QAction* guide = w.findChild<QAction*>("userGuideAction");
        QVERIFY(guide);
        QVERIFY(guide->shortcuts().contains(QKeySequence(QKeySequence::HelpContents)));
        const Shown s = openAndRead(guide);
        QCOMPARE(s.name, QStringLiteral("helpUserGuide"));
        QVERIFY2(s.text.startsWith("Pyrograph user guide"), qPrintable(s.text.left(200)));
        QVERIFY(s.text.contains("Autosave and recovery"));
        QVERIFY(!s.text.contains("## "));
    }

    // Every action of the menus that has a shortcut appears with it, and the table is built
    // from the actions: a shortcut given to an action now shows up in it.
    void theShortcutsWindowListsEveryMenuShortcut() {
        MainWindow w(testutil::noAutosave());
        QList<QAction*> withKeys;
        for (QAction* m : w.menuBar()->actions())
            if (m->menu())
                for (QAction* a : m->menu()->actions())
                    if (!a->menu() && !a->shortcuts().isEmpty()) withKeys << a;
        QVERIFY(withKeys.size() >= 15);
        const Shown s = openAndRead(w.findChild<QAction*>("shortcutsAction"));
        QCOMPARE(s.name, QStringLiteral("helpShortcuts"));
        for (QAction* a : withKeys) {
            QString text = a->text();
            text.remove('&');
            text.remove(QChar(0x2026));
            QVERIFY2(s.text.contains(text.trimmed()), qPrintable(text));
            QVERIFY2(s.text.contains(a->shortcut().toString(QKeySequence::NativeText)), qPrintable(text));
        }
        QVERIFY(s.text.contains("Step Back"));
        QAction* about = w.findChild<QAction*>("aboutAction");
        QVERIFY(about->shortcuts().isEmpty());
        about->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_F12));
        QVERIFY(shortcutsHtml({about}).contains(about->shortcut().toString(QKeySequence::NativeText)));
        QVERIFY(!shortcutsHtml({w.findChild<QAction*>("userGuideAction")}).isEmpty());
    }

    // About names the version CMake gives the project and the libraries of this build.
    void aboutNamesTheVersionAndTheLibraries() {
        MainWindow w(testutil::noAutosave());
        const Shown s = openAndRead(w.findChild<QAction*>("aboutAction"));
        QCOMPARE(s.name, QStringLiteral("helpAbout"));
        QVERIFY2(s.text.contains(QStringLiteral("Pyrograph " PYROGRAPH_EXPECTED_VERSION)), qPrintable(s.text));
        QVERIFY2(s.text.contains(QStringLiteral("Qt ") + qVersion()), qPrintable(s.text));
        QVERIFY(s.text.contains("oneTBB"));
        QVERIFY(s.text.contains("nlohmann-json"));
#ifdef PYROGRAPH_HAVE_BAKE
        QVERIFY(s.text.contains("OpenVDB 1"));
#endif
    }
};

QTEST_MAIN(HelpTests)
#include "help_tests.moc"
