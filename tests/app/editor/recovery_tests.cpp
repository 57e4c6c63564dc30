// GUI tests of crash recovery. A real crash: this executable re-runs itself as a child editor
// (PYRO_CRASH_CHILD set) that opens the user's file, edits it, waits for the autosave timer to
// write its recovery copy and then dies by SIGKILL, leaving its session folder and lock behind.
// The test then starts an editor the way main() does (MainWindow::startSession) and answers
// the recovery box through its buttons.
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include <csignal>
#include <cstdio>
#include <unistd.h>

#include "autosave.h"
#include "document.h"
#include "editor_test_util.h"
#include "main_window.h"
#include "pyrograph/nodes/preset.h"

using namespace pyro;
using namespace pyro::editor;
using testutil::ModalScript;
using testutil::modal;

namespace {

const QString kPreset = QStringLiteral(PYROGRAPH_SOURCE_DIR "/presets/candle.json");

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

MainWindow::Options options(const QString& root) {
    MainWindow::Options o;
    o.autosave = true;
    o.autosaveSeconds = 1;
    o.recoveryRoot = root;
    return o;
}

// The child: edit the user's file as an artist would, let the autosave run, then crash.
int crashChild(const QStringList& args) {
    if (args.size() < 4) return 2;
    const QString root = args[1], user = args[2], expectedOut = args[3];
    MainWindow w(options(root));
    if (!w.openFile(user) || !w.autosave()) return 3;
    Document* doc = w.document();
    doc->setParam("wick", "temperature", nodes::ParamValue(1234.0));
    if (doc->addNode("wind", {420, 260}).isEmpty()) return 4;
    doc->renameGraph("candle after the crash");
    {
        QFile f(expectedOut);
        if (!f.open(QIODevice::WriteOnly)) return 5;
        f.write(QByteArray::fromStdString(nodes::graphToString(doc->graph())));
    }
    QSignalSpy spy(w.autosave(), &Autosave::autosaved);
    if (!spy.wait(20000)) return 6;  // the 1 s autosave timer, not a direct call
    std::fflush(nullptr);
    ::kill(::getpid(), SIGKILL);  // no destructors, no clean exit: the session is left behind
    return 7;
}

struct Crash {
    QString sessionDir;
    nodes::Graph edited;  // what the child had on screen when it died
};

// Runs the child and checks that it crashed leaving one recoverable session.
void crashAnEditor(const QString& root, const QString& user, const QString& scratch, Crash* out) {
    QProcess child;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("PYRO_CRASH_CHILD", "1");
    child.setProcessEnvironment(env);
    child.setProcessChannelMode(QProcess::ForwardedChannels);
    const QString expected = QDir(scratch).filePath("expected.json");
    child.start(QCoreApplication::applicationFilePath(), {root, user, expected});
    QVERIFY(child.waitForStarted());
    QVERIFY(child.waitForFinished(60000));
    QVERIFY2(child.exitStatus() == QProcess::CrashExit,
             qPrintable(QStringLiteral("child exited normally with code %1").arg(child.exitCode())));
    // Left behind: one session folder with the dead owner's lock and its recovery copy.
    const QStringList sessions = QDir(root).entryList(QDir::Dirs | QDir::NoDotAndDotDot);
    QCOMPARE(sessions.size(), 1);
    const QDir left(QDir(root).filePath(sessions.front()));
    QVERIFY(QFileInfo::exists(left.filePath("session.lock")));
    QVERIFY(QFileInfo::exists(left.filePath("autosave.json")));
    const auto stale = Autosave::findStale(root);
    QCOMPARE(stale.size(), std::size_t(1));
    QCOMPARE(stale.front().originalPath, user);
    out->sessionDir = stale.front().dir;
    out->edited = nodes::graphFromString(readAll(expected).toStdString());
}

}  // namespace

class RecoveryTests : public QObject {
    Q_OBJECT
    QTemporaryDir tmp;
    QString root, user;
    QByteArray userBytes;
    nodes::Graph userGraph;

private Q_SLOTS:
    void init() {
        QVERIFY(tmp.isValid());
        root = tmp.filePath("recovery");
        QDir(root).removeRecursively();
        user = tmp.filePath("my candle.json");
        QFile::remove(user);
        QVERIFY(QFile::copy(kPreset, user));
        QFile(user).setPermissions(QFile::ReadOwner | QFile::WriteOwner);
        userBytes = readAll(user);
        userGraph = nodes::loadPresetFile(user.toStdString());
    }

    void startingAfterACrashOffersRecoveryAndRecoveringRestoresTheGraph() {
        Crash crash;
        crashAnEditor(root, user, tmp.path(), &crash);
        if (QTest::currentTestFailed()) return;
        QVERIFY(testutil::canonical(crash.edited) != testutil::canonical(userGraph));
        QCOMPARE(readAll(user), userBytes);  // the autosave never touched the user's file

        MainWindow w(options(root));
        QString shown;
        ModalScript script;
        script.step("the recovery box", [] { return modal("recoveryBox") != nullptr; }, [&] {
            auto* box = modal<QMessageBox>("recoveryBox");
            shown = box->text() + "\n" + box->informativeText();
            testutil::click(box->findChild<QPushButton*>("recoverButton"));
        });
        script.start();
        const bool recovered = w.startSession(user, true);
        QVERIFY2(script.finished(), qPrintable(script.failure()));
        QVERIFY(recovered);
        QVERIFY2(shown.contains("did not close normally") && shown.contains(user), qPrintable(shown));

        // The graph on screen is the crashed editor's, edits included; it is the user's file's
        // document, still unsaved, and the file itself is untouched.
        Document* doc = w.document();
        QCOMPARE(testutil::canonical(doc->graph()), testutil::canonical(crash.edited));
        QCOMPARE(QString::fromStdString(doc->graph().name), QStringLiteral("candle after the crash"));
        QCOMPARE(doc->filePath(), user);
        QVERIFY(doc->isDirty());
        QCOMPARE(readAll(user), userBytes);
        // The old session is gone, but only after this session holds its own recovery copy
        // (a second crash right after recovering must not lose the work).
        QVERIFY(!QFileInfo::exists(crash.sessionDir));
        QVERIFY(QFileInfo::exists(w.autosave()->recoveryFile()));
        QCOMPARE(testutil::canonical(nodes::loadPresetFile(w.autosave()->recoveryFile().toStdString())),
                 testutil::canonical(crash.edited));
        QVERIFY(Autosave::findStale(root).empty());  // this live session is not offered

        // Saving is the user's decision; then the file has the recovered graph and the copy goes.
        QString error;
        QVERIFY2(doc->save(user, &error), qPrintable(error));
        QCOMPARE(testutil::canonical(nodes::loadPresetFile(user.toStdString())), testutil::canonical(crash.edited));
        QVERIFY(!QFileInfo::exists(w.autosave()->recoveryFile()));
        QVERIFY(w.close());
        QVERIFY(QDir(root).entryList(QDir::Dirs | QDir::NoDotAndDotDot).isEmpty());
    }

    void decliningRecoveryKeepsTheAutosaveOutOfTheUsersFile() {
        Crash crash;
        crashAnEditor(root, user, tmp.path(), &crash);
        if (QTest::currentTestFailed()) return;

        // "Later": the file opens as it is on disk and the copy is offered again next time.
        {
            MainWindow w(options(root));
            ModalScript script;
            script.step("the recovery box", [] { return modal("recoveryBox") != nullptr; },
                        [&] { testutil::click(modal("recoveryBox")->findChild<QPushButton*>("laterButton")); });
            script.start();
            QVERIFY(!w.startSession(user, true));
            QVERIFY2(script.finished(), qPrintable(script.failure()));
            QCOMPARE(testutil::canonical(w.document()->graph()), testutil::canonical(userGraph));
            QVERIFY(!w.document()->isDirty());
            QVERIFY(QFileInfo::exists(crash.sessionDir));
            QVERIFY(w.close());
        }

        // "Discard": the user's file opens unchanged and the copy is deleted.
        MainWindow w(options(root));
        ModalScript script;
        script.step("the recovery box again", [] { return modal("recoveryBox") != nullptr; },
                    [&] { testutil::click(modal("recoveryBox")->findChild<QPushButton*>("discardButton")); });
        script.start();
        QVERIFY(!w.startSession(user, true));
        QVERIFY2(script.finished(), qPrintable(script.failure()));
        Document* doc = w.document();
        QCOMPARE(testutil::canonical(doc->graph()), testutil::canonical(userGraph));
        QCOMPARE(doc->filePath(), user);
        QVERIFY(!doc->isDirty());
        QCOMPARE(readAll(user), userBytes);
        QVERIFY(!QFileInfo::exists(crash.sessionDir));
        QVERIFY(Autosave::findStale(root).empty());

        // Editing on: the new session's autosave writes its own copy, never the user's file.
        QSignalSpy spy(w.autosave(), &Autosave::autosaved);
        doc->setParam("wick", "fuel", nodes::ParamValue(0.5));
        QVERIFY(spy.wait(20000));
        const QString copy = spy.front().front().toString();
        QVERIFY2(copy.startsWith(QFileInfo(root).absoluteFilePath() + "/"), qPrintable(copy));
        QVERIFY(QFileInfo(copy).absoluteFilePath() != QFileInfo(user).absoluteFilePath());
        QCOMPARE(readAll(user), userBytes);

        // Nothing is offered to the next editor while this one runs.
        MainWindow next(options(root));
        ModalScript none;
        bool offered = false;
        none.step("any modal box", [] { return QApplication::activeModalWidget() != nullptr; }, [&] {
            offered = true;
            qobject_cast<QDialog*>(QApplication::activeModalWidget())->reject();
        });
        none.start();
        QVERIFY(!next.startSession(user, true));
        none.stop();
        QVERIFY(!offered);
        doc->undoStack()->setClean();  // let the windows close without asking
        QVERIFY(w.close());
        QVERIFY(next.close());
    }
};

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QStandardPaths::setTestModeEnabled(true);
    if (qEnvironmentVariableIsSet("PYRO_CRASH_CHILD")) return crashChild(app.arguments());
    RecoveryTests t;
    return QTest::qExec(&t, argc, argv);
}

#include "recovery_tests.moc"
