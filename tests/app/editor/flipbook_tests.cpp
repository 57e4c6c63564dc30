// GUI test of File > Export Flipbook on a shown main window: the dialog is filled and confirmed
// through its widgets, the viewport renders the cells (so this runs on xcb under xvfb-run, where
// QOpenGLWidget works), and the PNG on disk is checked cell by cell.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QPushButton>
#include <QDir>
#include <QImage>
#include <QFileInfo>
#include <QFile>
#include <QJsonObject>
#include <QJsonDocument>
#include <QJsonArray>
#include <QProcess>
#include <QLineEdit>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <functional>

#include "editor_test_util.h"
#include "document.h"
#include "pyrograph/nodes/graph.h"
#include "main_window.h"
#include "viewport_widget.h"

using namespace pyro;
using namespace pyro::editor;
using testutil::ModalScript;
using testutil::modal;

namespace {

struct CellStats {
    int transparent = 0;  // alpha == 0
    int fire = 0;         // alpha >= 128
    qint64 r = 0, g = 0, b = 0;  // summed over the fire pixels (straight, not premultiplied)
};

CellStats cellStats(const QImage& sheet, QRect cell) {
    CellStats s;
    for (int y = cell.top(); y <= cell.bottom(); ++y)
        for (int x = cell.left(); x <= cell.right(); ++x) {
            const QColor c = sheet.pixelColor(x, y);
            if (c.alpha() == 0) ++s.transparent;
            if (c.alpha() >= 128) {
                ++s.fire;
                s.r += c.red();
                s.g += c.green();
                s.b += c.blue();
            }
        }
    return s;
}

// The centroid of a channel's level over a cell's pixels whose opacity (from `alphaOf`) is at
// least half: where that light falls on the smoke.
QPointF centroid(const QImage& sheet, QRect cell, int channel, const QImage& alphaOf) {
    double sx = 0, sy = 0, sw = 0;
    for (int y = cell.top(); y <= cell.bottom(); ++y)
        for (int x = cell.left(); x <= cell.right(); ++x) {
            if (alphaOf.pixelColor(x, y).alpha() < 128) continue;
            const QColor c = sheet.pixelColor(x, y);
            const double w = channel == 0 ? c.red() : channel == 1 ? c.green() : c.blue();
            sx += w * x;
            sy += w * y;
            sw += w;
        }
    return sw > 0 ? QPointF(sx / sw, sy / sw) : QPointF(-1, -1);
}

// The campfire in a shown main window whose viewport has its OpenGL context.
void openCampfire(MainWindow& w) {
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTRY_VERIFY(w.viewport()->context() != nullptr);
    QVERIFY2(w.viewport()->stats().glOk, "no OpenGL 3.3 core context (run under xvfb-run with xcb)");
    QVERIFY(w.openFile(PYROGRAPH_SOURCE_DIR "/presets/campfire.json"));
}

// What the flipbook dialog is filled with.
struct FlipbookRequest {
    QString path;
    int rows = 1, columns = 1, cell = 64, framesPerCell = 1, warmup = 0;
    QString lighting = QStringLiteral("previewed");  // the Lighting combo's choice
    std::function<void(QWidget* dialog)> checkDialog;  // more checks on the filled dialog
    int loop = 0;                          // Loop crossfade, cells
    bool motion = false;                   // Motion vectors
    QString green = QStringLiteral("up");  // their green axis
};

// File > Export Flipbook through its dialog's widgets; the export must report what it wrote.
void exportFlipbook(MainWindow& w, const FlipbookRequest& r) {
    ModalScript script;
    script.step("the flipbook dialog", [] { return modal("flipbookDialog") != nullptr; }, [&] {
        QWidget* dlg = modal("flipbookDialog");
        auto* file = dlg->findChild<QLineEdit*>("flipbookFile");
        QVERIFY(file);
        file->selectAll();
        QTest::keyClicks(file, r.path);
        dlg->findChild<QSpinBox*>("flipbookRows")->setValue(r.rows);
        dlg->findChild<QSpinBox*>("flipbookColumns")->setValue(r.columns);
        dlg->findChild<QSpinBox*>("flipbookCellSize")->setValue(r.cell);
        dlg->findChild<QSpinBox*>("flipbookFramesPerCell")->setValue(r.framesPerCell);
        dlg->findChild<QSpinBox*>("flipbookWarmup")->setValue(r.warmup);
        auto* lighting = dlg->findChild<QComboBox*>("flipbookLighting");
        QVERIFY(lighting && lighting->findData(r.lighting) >= 0);
        lighting->setCurrentIndex(lighting->findData(r.lighting));
        auto* loop = dlg->findChild<QSpinBox*>("flipbookLoop");
        QVERIFY(loop && loop->value() == 0);
        loop->setValue(r.loop);
        auto* motion = dlg->findChild<QCheckBox*>("flipbookMotion");
        auto* green = dlg->findChild<QComboBox*>("flipbookMotionGreen");
        QVERIFY(motion && green && !motion->isChecked() && !green->isEnabled());
        if (r.motion) {
            testutil::click(motion);
            QVERIFY(green->isEnabled());
            green->setCurrentIndex(green->findData(r.green));
        }
        if (r.checkDialog) r.checkDialog(dlg);
        testutil::click(dlg->findChild<QDialogButtonBox*>("flipbookButtons")->button(QDialogButtonBox::Ok));
    });
    script.start();
    w.findChild<QAction*>("flipbookAction")->trigger();
    QVERIFY2(script.finished(), qPrintable(script.failure()));
    QVERIFY2(w.statusBar()->currentMessage().startsWith("Wrote"), qPrintable(w.statusBar()->currentMessage()));
}

}  // namespace

class FlipbookTests : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void aFlipbookExportWritesTheChosenCellsWithATransparentBackgroundAndOpaqueFire() {
        MainWindow w(testutil::noAutosave());
        openCampfire(w);
        if (QTest::currentTestFailed()) return;

        QTemporaryDir tmp;
        const QString path = tmp.filePath("campfire sheet.png");
        constexpr int kRows = 2, kCols = 3, kCell = 96;
        FlipbookRequest request{path, kRows, kCols, kCell, 3, 20, QStringLiteral("previewed"), {}};
        request.checkDialog = [](QWidget* dlg) { QVERIFY(dlg->findChild<QCheckBox*>("flipbookTransparent")->isChecked()); };
        exportFlipbook(w, request);
        if (QTest::currentTestFailed()) return;

        // Only the sheet is left in the folder (the atomic save's temporary was renamed).
        QCOMPARE(QDir(tmp.path()).entryList(QDir::Files | QDir::Hidden), QStringList{"campfire sheet.png"});
        const QImage sheet(path);
        QVERIFY(!sheet.isNull());
        QCOMPARE(sheet.size(), QSize(kCols * kCell, kRows * kCell));
        QVERIFY(sheet.hasAlphaChannel());
        const int area = kCell * kCell;
        std::vector<QImage> cells;
        for (int r = 0; r < kRows; ++r)
            for (int c = 0; c < kCols; ++c) {
                const QRect cell(c * kCell, r * kCell, kCell, kCell);
                const QString where = QStringLiteral("cell row %1 column %2").arg(r).arg(c);
                const CellStats s = cellStats(sheet, cell);
                // Mostly clear background around the effect...
                QVERIFY2(s.transparent > area / 4, qPrintable(where + QStringLiteral(": %1 clear pixels").arg(s.transparent)));
                for (const QPoint corner : {cell.topLeft(), cell.topRight(), cell.bottomLeft(), cell.bottomRight()})
                    QVERIFY2(sheet.pixelColor(corner).alpha() == 0, qPrintable(where + ": a corner is not clear"));
                // ...and a fire that is not see-through, and warm (red over green over blue).
                QVERIFY2(s.fire > area / 200, qPrintable(where + QStringLiteral(": %1 opaque pixels").arg(s.fire)));
                QVERIFY2(s.r > s.g && s.g > s.b, qPrintable(where + QStringLiteral(": rgb sums %1 %2 %3").arg(s.r).arg(s.g).arg(s.b)));
                cells.push_back(sheet.copy(cell));
            }
        // Each cell is a later frame: no two neighbours are the same picture.
        for (std::size_t i = 1; i < cells.size(); ++i)
            QVERIFY2(cells[i] != cells[i - 1], qPrintable(QStringLiteral("cells %1 and %2 are identical").arg(i - 1).arg(i)));
        sheet.save(QStringLiteral(PYROGRAPH_BINARY_DIR "/editor-flipbook-test.png"));
    }

    void sixWayLightmapsAreBrightOnTheSideFacingEachLight() {
        MainWindow w(testutil::noAutosave());
        openCampfire(w);
        if (QTest::currentTestFailed()) return;

        QTemporaryDir tmp;
        constexpr int kRows = 1, kCols = 2, kCell = 128;
        FlipbookRequest request{tmp.filePath("fire.png"), kRows, kCols, kCell, 10, 90, QStringLiteral("six_way"), {}};
        request.checkDialog = [](QWidget* dlg) {
            QVERIFY(!dlg->findChild<QCheckBox*>("flipbookTransparent")->isEnabled());  // always transparent
        };
        exportFlipbook(w, request);
        if (QTest::currentTestFailed()) return;

        QCOMPARE(QDir(tmp.path()).entryList(QDir::Files | QDir::Hidden),
                 (QStringList{"fire-left-bottom-front-emission.png", "fire-right-top-back-alpha.png"}));
        const QImage positive(tmp.filePath("fire-right-top-back-alpha.png"));
        const QImage negative(tmp.filePath("fire-left-bottom-front-emission.png"));
        QCOMPARE(positive.size(), QSize(kCols * kCell, kRows * kCell));
        QCOMPARE(negative.size(), positive.size());
        positive.save(QStringLiteral(PYROGRAPH_BINARY_DIR "/editor-six-way-positive-test.png"));
        negative.save(QStringLiteral(PYROGRAPH_BINARY_DIR "/editor-six-way-negative-test.png"));
        for (int c = 0; c < kCols; ++c) {
            const QRect cell(c * kCell, 0, kCell, kCell);
            const QString where = QStringLiteral("cell %1: ").arg(c);
            // The smoke shadows itself: each light's brightness sits towards the side it shines from.
            const QPointF right = centroid(positive, cell, 0, positive), left = centroid(negative, cell, 0, positive);
            const QPointF top = centroid(positive, cell, 1, positive), bottom = centroid(negative, cell, 1, positive);
            QVERIFY2(right.x() >= 0 && left.x() >= 0, qPrintable(where + "no opaque smoke"));
            QVERIFY2(right.x() > left.x() + 1.0, qPrintable(where + QStringLiteral("right-lit x %1, left-lit x %2").arg(right.x()).arg(left.x())));
            QVERIFY2(top.y() + 1.0 < bottom.y(), qPrintable(where + QStringLiteral("top-lit y %1, bottom-lit y %2").arg(top.y()).arg(bottom.y())));
            // The flame glows in the emission channel; the corners are clear in both sheets.
            int glowing = 0;
            for (int y = cell.top(); y <= cell.bottom(); ++y)
                for (int x = cell.left(); x <= cell.right(); ++x) glowing += negative.pixelColor(x, y).alpha() > 64;
            QVERIFY2(glowing > kCell * kCell / 400, qPrintable(where + QStringLiteral("%1 glowing pixels").arg(glowing)));
            for (const QPoint corner : {cell.topLeft(), cell.bottomRight()}) {
                QCOMPARE(positive.pixelColor(corner).alpha(), 0);
                QCOMPARE(negative.pixelColor(corner).alpha(), 0);
            }
        }
    }

    // A looping sheet of 4 cells with a 2-cell crossfade, against a plain sheet of the 6 frames
    // in sequence (the export restarts the simulation, which is deterministic): its first cell is
    // the plain sheet's fifth (the frame after its last), its second the half-and-half blend of
    // the sixth and the second, its last two the plain ones.
    void aLoopingSheetStartsWithTheFrameAfterItsLast() {
        MainWindow w(testutil::noAutosave());
        openCampfire(w);
        if (QTest::currentTestFailed()) return;
        QTemporaryDir tmp;
        constexpr int kCell = 48;
        exportFlipbook(w, FlipbookRequest{tmp.filePath("plain.png"), 1, 6, kCell, 2, 20, QStringLiteral("previewed"), {}});
        if (QTest::currentTestFailed()) return;
        FlipbookRequest looping{tmp.filePath("loop.png"), 1, 4, kCell, 2, 20, QStringLiteral("previewed"), {}};
        looping.loop = 2;
        exportFlipbook(w, looping);
        if (QTest::currentTestFailed()) return;
        QVERIFY2(w.statusBar()->currentMessage().contains("2-cell crossfade"), qPrintable(w.statusBar()->currentMessage()));
        const QImage plain = QImage(tmp.filePath("plain.png")).convertToFormat(QImage::Format_RGBA8888_Premultiplied);
        const QImage loop = QImage(tmp.filePath("loop.png")).convertToFormat(QImage::Format_RGBA8888_Premultiplied);
        QCOMPARE(loop.size(), QSize(4 * kCell, kCell));
        auto cell = [&](const QImage& sheet, int i) { return sheet.copy(i * kCell, 0, kCell, kCell); };
        QVERIFY(cell(plain, 4) != cell(plain, 0));  // the blend has something to show
        QVERIFY2(cell(loop, 0) == cell(plain, 4), "the first cell is not the frame after the last");
        QVERIFY(cell(loop, 2) == cell(plain, 2));
        QVERIFY(cell(loop, 3) == cell(plain, 3));
        const QImage half = cell(loop, 1), a = cell(plain, 5), b = cell(plain, 1);
        int worst = 0;
        for (int y = 0; y < kCell; ++y)
            for (int x = 0; x < 4 * kCell; ++x) {
                const int expected = (int(a.constScanLine(y)[x]) + int(b.constScanLine(y)[x]) + 1) / 2;
                worst = std::max(worst, std::abs(int(half.constScanLine(y)[x]) - expected));
            }
        QVERIFY2(worst <= 2, qPrintable(QStringLiteral("the half blend is off by %1 levels").arg(worst)));

        // The settings of an export that wrote its sheets are the Output node's, one undo step
        // each export, and the next dialog opens with them.
        const nodes::Node* output = w.document()->graph().findNode("output1");
        QVERIFY(output);
        QCOMPARE(output->getInt("flipbook_loop"), 2LL);
        QCOMPARE(output->getInt("flipbook_columns"), 4LL);
        QCOMPARE(output->getInt("flipbook_cell_size"), static_cast<long long>(kCell));
        QCOMPARE(w.document()->undoStack()->undoText(), QStringLiteral("Flipbook settings"));
        ModalScript reopen;
        reopen.step("the flipbook dialog again", [] { return modal("flipbookDialog") != nullptr; }, [&] {
            QWidget* dlg = modal("flipbookDialog");
            QCOMPARE(dlg->findChild<QSpinBox*>("flipbookLoop")->value(), 2);
            QCOMPARE(dlg->findChild<QSpinBox*>("flipbookColumns")->value(), 4);
            QCOMPARE(dlg->findChild<QSpinBox*>("flipbookCellSize")->value(), kCell);
            testutil::click(dlg->findChild<QDialogButtonBox*>("flipbookButtons")->button(QDialogButtonBox::Cancel));
        });
        reopen.start();
        w.findChild<QAction*>("flipbookAction")->trigger();
        QVERIFY2(reopen.finished(), qPrintable(reopen.failure()));
        w.document()->undoStack()->undo();  // the looping export's settings
        QCOMPARE(output->getInt("flipbook_loop"), 0LL);
        QCOMPARE(output->getInt("flipbook_columns"), 6LL);  // the plain export's
        w.document()->undoStack()->setClean();
    }

    // Motion vectors beside the sheet: a third PNG of the sheet's size, whose scale is in its
    // text. The campfire's buoyant fire and smoke rise, so over the covered pixels the mean
    // vertical motion points up (green above 0.5 with green up); and no two cells are the same.
    void motionVectorsShowTheFireRising() {
        MainWindow w(testutil::noAutosave());
        openCampfire(w);
        if (QTest::currentTestFailed()) return;

        QTemporaryDir tmp;
        constexpr int kRows = 1, kCols = 2, kCell = 96;
        FlipbookRequest request{tmp.filePath("fire.png"), kRows, kCols, kCell, 4, 60, QStringLiteral("previewed"), {}};
        request.motion = true;
        exportFlipbook(w, request);
        if (QTest::currentTestFailed()) return;
        QVERIFY2(w.statusBar()->currentMessage().contains("motion vectors scaled by"), qPrintable(w.statusBar()->currentMessage()));
        QCOMPARE(QDir(tmp.path()).entryList(QDir::Files | QDir::Hidden), (QStringList{"fire-motion.png", "fire.png"}));
        const QImage motion(tmp.filePath("fire-motion.png"));
        QCOMPARE(motion.size(), QSize(kCols * kCell, kRows * kCell));
        bool ok = false;
        const double scale = motion.text("MotionScale").toDouble(&ok);
        QVERIFY2(ok && scale > 0.0 && scale < 1.0, qPrintable(motion.text("MotionScale")));
        QCOMPARE(motion.text("MotionGreen"), QStringLiteral("up"));
        motion.save(QStringLiteral(PYROGRAPH_BINARY_DIR "/editor-motion-test.png"));
        for (int c = 0; c < kCols; ++c) {
            double up = 0.0, weight = 0.0;
            int covered = 0;
            for (int y = 0; y < kCell; ++y)
                for (int x = c * kCell; x < (c + 1) * kCell; ++x) {
                    const QColor p = motion.pixelColor(x, y);
                    if (p.alpha() < 32) continue;
                    ++covered;
                    up += p.alpha() * (p.green() / 255.0 * 2.0 - 1.0) * scale;
                    weight += p.alpha();
                }
            QVERIFY2(covered > kCell * kCell / 100, qPrintable(QStringLiteral("cell %1: %2 covered pixels").arg(c).arg(covered)));
            QVERIFY2(up / weight > 0.0, qPrintable(QStringLiteral("cell %1: mean motion up %2 cells").arg(c).arg(up / weight)));
            QCOMPARE(motion.pixelColor(c * kCell, 0).alpha(), 0);  // a clear corner
        }
        QVERIFY(motion.copy(0, 0, kCell, kCell) != motion.copy(kCell, 0, kCell, kCell));

        // The motion lies where the picture is: each cell's coverage has its centroid where the
        // colour sheet's alpha has it (the same sprites, camera and cell), and the two agree on
        // which pixels are the effect. A flipped or shifted field would be tens of pixels off.
        const QImage colour(tmp.filePath("fire.png"));
        for (int c = 0; c < kCols; ++c) {
            const QRect cell(c * kCell, 0, kCell, kCell);
            double sx[2] = {0, 0}, sy[2] = {0, 0}, sw[2] = {0, 0};
            int both = 0, either = 0;
            for (int y = cell.top(); y <= cell.bottom(); ++y)
                for (int x = cell.left(); x <= cell.right(); ++x) {
                    const int a[2] = {colour.pixelColor(x, y).alpha(), motion.pixelColor(x, y).alpha()};
                    for (int k = 0; k < 2; ++k) {
                        sx[k] += a[k] * x;
                        sy[k] += a[k] * y;
                        sw[k] += a[k];
                    }
                    both += a[0] >= 64 && a[1] >= 64;
                    either += a[0] >= 64 || a[1] >= 64;
                }
            const double dx = sx[0] / sw[0] - sx[1] / sw[1], dy = sy[0] / sw[0] - sy[1] / sw[1];
            const QString where = QStringLiteral("cell %1: centroids %2 px apart, overlap %3 of %4")
                                      .arg(c).arg(std::hypot(dx, dy)).arg(both).arg(either);
            qInfo("%s", qPrintable(where));
            QVERIFY2(std::hypot(dx, dy) < 2.0, qPrintable(where));
            QVERIFY2(both >= 0.8 * either, qPrintable(where));
        }
    }

    // pyrograph FILE --flipbook OUT.png renders the file's own flipbook (its Output node's
    // settings) and exits 0; a graph that does not compile exits 1 naming the file and the problem,
    // and writes nothing.
    void theFlipbookCommandRendersTheFilesOwnSettings() {
        QTemporaryDir tmp;
        auto preset = [&](const char* name, int loop, int cell = 64) {
            QFile in(PYROGRAPH_SOURCE_DIR "/presets/candle.json");
            if (!in.open(QIODevice::ReadOnly)) return QString();
            auto doc = QJsonDocument::fromJson(in.readAll()).object();
            QJsonArray nodes = doc.value("nodes").toArray();
            for (int i = 0; i < nodes.size(); ++i) {
                QJsonObject n = nodes[i].toObject();
                if (n.value("type").toString() != "output") continue;
                QJsonObject p = n.value("params").toObject();
                p["flipbook_rows"] = 1;
                p["flipbook_columns"] = 3;
                p["flipbook_cell_size"] = cell;
                p["flipbook_warmup"] = 10;
                p["flipbook_loop"] = loop;
                p["flipbook_motion"] = true;
                n["params"] = p;
                nodes[i] = n;
            }
            doc["nodes"] = nodes;
            const QString path = tmp.filePath(name);
            QFile out(path);
            if (!out.open(QIODevice::WriteOnly)) return QString();
            out.write(QJsonDocument(doc).toJson());
            return path;
        };
        auto run = [](const QStringList& args, QString* out, QString* err) {
            QProcess p;
            p.start(QStringLiteral(PYROGRAPH_BINARY_DIR "/app/editor/pyrograph"), args);
            if (!p.waitForFinished(300000)) return -1;
            *out = QString::fromUtf8(p.readAllStandardOutput());
            *err = QString::fromUtf8(p.readAllStandardError());
            return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
        };
        QString out, err;
        const QString good = preset("good.json", 1);
        QVERIFY(!good.isEmpty());
        QCOMPARE(run({good, "--flipbook", tmp.filePath("good.png")}, &out, &err), 0);
        QVERIFY2(out.contains("Wrote") && out.contains("1-cell crossfade"), qPrintable(out + err));
        const QImage sheet(tmp.filePath("good.png")), motion(tmp.filePath("good-motion.png"));
        QCOMPARE(sheet.size(), QSize(3 * 64, 64));
        QCOMPARE(motion.size(), sheet.size());
        QVERIFY(!motion.text("MotionScale").isEmpty());
        // The candle is in every cell (its saved camera looks at it): each has opaque pixels.
        for (int c = 0; c < 3; ++c) {
            int opaque = 0;
            for (int y = 0; y < 64; ++y)
                for (int x = 64 * c; x < 64 * (c + 1); ++x) opaque += sheet.pixelColor(x, y).alpha() >= 128;
            QVERIFY2(opaque > 10, qPrintable(QStringLiteral("cell %1: %2 opaque pixels").arg(c).arg(opaque)));
        }

        // Settings that cannot make a sheet exit 2, naming the preset and the problem.
        const QString tooLong = preset("too-long.json", 4);  // 4 cells of crossfade on a sheet of 3
        QCOMPARE(run({tooLong, "--flipbook", tmp.filePath("bad.png")}, &out, &err), 2);
        QVERIFY2(err.contains("too-long.json: error:") && err.contains("loop crossfade"), qPrintable(err));
        const QString tooWide = preset("too-wide.json", 0, 8192);  // 3 x 8192 px
        QCOMPARE(run({tooWide, "--flipbook", tmp.filePath("bad.png")}, &out, &err), 2);
        QVERIFY2(err.contains("too-wide.json: error:") && err.contains("too large"), qPrintable(err));
        QVERIFY(!QFileInfo::exists(tmp.filePath("bad.png")));
        QCOMPARE(run({tmp.filePath("missing.json"), "--flipbook", tmp.filePath("bad.png")}, &out, &err), 1);
        QVERIFY2(err.contains("missing.json"), qPrintable(err));
    }
};

QTEST_MAIN(FlipbookTests)
#include "flipbook_tests.moc"
