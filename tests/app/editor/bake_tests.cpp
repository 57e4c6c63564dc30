// GUI tests of File > Bake VDB: the settings dialog, the progress dialog and its Cancel, driven
// through the real widgets of the editor's main window (offscreen), and the .vdb files checked
// with OpenVDB itself.
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressDialog>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>


#include <set>

#include "document.h"
#include "editor_test_util.h"
#include "main_window.h"
#include "pyrograph/bake/vdb_bake.h"
#include "pyrograph/nodes/compile.h"

using namespace pyro;
using namespace pyro::editor;
using testutil::ModalScript;
using testutil::modal;

namespace {

const QString kPreset = QStringLiteral(PYROGRAPH_SOURCE_DIR "/presets/candle.json");

// "1-3, 5" -> {1, 2, 3, 5}
std::vector<int> parseFrames(const QString& text) {
    std::vector<int> out;
    for (const QString& part : text.split(", ", Qt::SkipEmptyParts)) {
        const QStringList ab = part.split('-');
        const int a = ab.front().toInt(), b = ab.back().toInt();
        for (int f = a; f <= b; ++f) out.push_back(f);
    }
    return out;
}

std::string sceneName(const Document& doc) {
    const auto r = nodes::compile(doc.graph());
    return r.scene ? r.scene->simulation.name : std::string();
}

// Fills the Bake VDB dialog and presses Bake.
void fillBakeDialog(const QString& folder, int first, int last, double voxel) {
    auto* dlg = modal<QDialog>("bakeDialog");
    QVERIFY(dlg);
    auto* dir = dlg->findChild<QLineEdit*>("bakeFolder");
    QVERIFY(dir);
    dir->selectAll();
    QTest::keyClicks(dir, folder);
    QCOMPARE(dir->text(), folder);
    dlg->findChild<QSpinBox*>("bakeLastFrame")->setValue(last);  // last first: first <= last always
    dlg->findChild<QSpinBox*>("bakeFirstFrame")->setValue(first);
    dlg->findChild<QDoubleSpinBox*>("bakeVoxelSize")->setValue(voxel);
    testutil::click(dlg->findChild<QDialogButtonBox*>("bakeButtons")->button(QDialogButtonBox::Ok));
}

}  // namespace

class BakeTests : public QObject {
    Q_OBJECT
    std::unique_ptr<MainWindow> window;

private Q_SLOTS:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
    }
    void init() {
        window = std::make_unique<MainWindow>(testutil::noAutosave());
        QVERIFY(window->openFile(kPreset));
    }
    void cleanup() {
        window->document()->undoStack()->setClean();
        window.reset();
    }

    void aBakeFromTheDialogWritesEveryFrameAsAWholeVdbFile() {
        QTemporaryDir tmp;
        const QString out = tmp.filePath("bake out");  // does not exist yet; a space in the path
        QString resultTitle, resultText;
        ModalScript script;
        script.step("the Bake VDB dialog", [] { return modal("bakeDialog") != nullptr; },
                    [&] { fillBakeDialog(out, 1, 3, 0.1); });
        script.step("the result box", [] { return modal("bakeResult") != nullptr; }, [&] {
            auto* box = modal<QMessageBox>("bakeResult");
            resultTitle = box->windowTitle();
            resultText = box->text();
            box->accept();
        });
        script.start();
        window->findChild<QAction*>("bakeAction")->trigger();
        QVERIFY2(script.finished(), qPrintable(script.failure()));

        QCOMPARE(resultTitle, QStringLiteral("Bake finished"));
        QVERIFY2(resultText.contains("Wrote 3 frame(s) (1-3)"), qPrintable(resultText));
        QVERIFY2(resultText.contains(out), qPrintable(resultText));
        // Exactly the three frames, each a complete file with the five grids; no temporary left.
        const std::string name = sceneName(*window->document());
        QStringList expected;
        for (int f = 1; f <= 3; ++f) expected << QString::fromStdString(bake::frameFileName(name, f));
        QCOMPARE(QDir(out).entryList(QDir::Files | QDir::Hidden, QDir::Name), expected);
        for (const QString& f : expected) {
            const QString why = QString::fromStdString(bake::checkFrameFile(QDir(out).filePath(f).toStdString()));
            QVERIFY2(why.isEmpty(), qPrintable(why));
        }
    }

    void cancellingABakeSaysWhichFramesAreWholeAndLeavesOnlyThose() {
        QTemporaryDir tmp;
        const QString out = tmp.filePath("cancelled");
        constexpr int kLast = 2000;  // far more than can be written before Cancel is pressed
        QString labelAfterCancel, resultTitle, resultText;
        ModalScript script;
        script.step("the Bake VDB dialog", [] { return modal("bakeDialog") != nullptr; },
                    [&] { fillBakeDialog(out, 1, kLast, 0.1); });
        // Cancel once the first whole frame is on disk, so the bake is certainly under way.
        script.step("a first frame on disk while the progress dialog is up", [&] {
            return modal("bakeProgress") != nullptr && !QDir(out).entryList({"*.vdb"}, QDir::Files).isEmpty();
        }, [&] {
            auto* pd = modal<QProgressDialog>("bakeProgress");
            testutil::click(pd->findChild<QPushButton*>("bakeCancel"));
            // The dialog stays up and says it is stopping after the current frame.
            labelAfterCancel = pd->labelText();
            QVERIFY(pd->isVisible());
            QVERIFY(!pd->findChild<QPushButton*>("bakeCancel")->isEnabled());
        });
        script.step("the result box", [] { return modal("bakeResult") != nullptr; }, [&] {
            auto* box = modal<QMessageBox>("bakeResult");
            resultTitle = box->windowTitle();
            resultText = box->text();
            box->accept();
        });
        script.start();
        window->findChild<QAction*>("bakeAction")->trigger();
        QVERIFY2(script.finished(), qPrintable(script.failure()));

        QVERIFY2(labelAfterCancel.contains("Cancelling"), qPrintable(labelAfterCancel));
        qInfo("%s", qPrintable(resultText));
        QCOMPARE(resultTitle, QStringLiteral("Bake cancelled"));
        // "Cancelled. Whole frames in DIR: 1-4."
        const QRegularExpression re("Whole frames in (.+): ([0-9, -]+)\\.$");
        const auto m = re.match(resultText);
        QVERIFY2(m.hasMatch(), qPrintable(resultText));
        QCOMPARE(m.captured(1), out);
        const std::vector<int> frames = parseFrames(m.captured(2));
        QVERIFY(!frames.empty());
        QVERIFY2(int(frames.size()) < kLast, "the bake ran to the end: Cancel did not stop it");
        // The folder holds exactly the frames the box names, each whole, and nothing else
        // (no temporary of the frame that was being written).
        const std::string name = sceneName(*window->document());
        QStringList expected;
        for (int f : frames) expected << QString::fromStdString(bake::frameFileName(name, f));
        expected.sort();
        QCOMPARE(QDir(out).entryList(QDir::Files | QDir::Hidden, QDir::Name), expected);
        for (const QString& f : expected) {
            const QString why = QString::fromStdString(bake::checkFrameFile(QDir(out).filePath(f).toStdString()));
            QVERIFY2(why.isEmpty(), qPrintable(why));
        }
        // The frames are the first ones of the range, in order, without gaps.
        for (std::size_t i = 0; i < frames.size(); ++i) QCOMPARE(frames[i], int(i) + 1);
    }

    void aBakeWithTheLastFrameBeforeTheFirstIsRefusedWithoutWriting() {
        QTemporaryDir tmp;
        const QString out = tmp.filePath("never");
        QString warning;
        ModalScript script;
        script.step("the Bake VDB dialog", [] { return modal("bakeDialog") != nullptr; }, [&] {
            auto* dlg = modal<QDialog>("bakeDialog");
            auto* dir = dlg->findChild<QLineEdit*>("bakeFolder");
            dir->selectAll();
            QTest::keyClicks(dir, out);
            dlg->findChild<QSpinBox*>("bakeFirstFrame")->setValue(10);
            dlg->findChild<QSpinBox*>("bakeLastFrame")->setValue(5);
            testutil::click(dlg->findChild<QDialogButtonBox*>("bakeButtons")->button(QDialogButtonBox::Ok));
        });
        script.step("the warning", [] { return qobject_cast<QMessageBox*>(QApplication::activeModalWidget()) != nullptr; },
                    [&] {
                        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
                        warning = box->text();
                        box->accept();
                    });
        script.start();
        window->findChild<QAction*>("bakeAction")->trigger();
        QVERIFY2(script.finished(), qPrintable(script.failure()));
        QVERIFY2(warning.contains("before the first"), qPrintable(warning));
        QVERIFY(!QFileInfo::exists(out));
    }
};

QTEST_MAIN(BakeTests)
#include "bake_tests.moc"
