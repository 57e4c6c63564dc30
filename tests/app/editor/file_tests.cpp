// GUI tests of saving, loading, bad files and autosave.
#include <QApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QMessageBox>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include "autosave.h"
#include "document.h"
#include "editor_test_util.h"
#include "file_actions.h"
#include "flipbook.h"
#include "pyrograph/nodes/preset.h"

using namespace pyro;
using namespace pyro::editor;

namespace {
QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}
void writeAll(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write(bytes);
}
// A small graph built through the document, as an artist would.
void buildScene(Document& doc) {
    const QString e = doc.addNode("emitter", {0, 0});
    const QString c = doc.addNode("combustion", {0, 200});
    const QString s = doc.addNode("solver", {300, 0});
    const QString l = doc.addNode("render_layer", {300, 250});
    const QString o = doc.addNode("output", {600, 0});
    QVERIFY(doc.connectPorts({e.toStdString(), "source", s.toStdString(), "sources"}));
    QVERIFY(doc.connectPorts({c.toStdString(), "physics", s.toStdString(), "physics"}));
    QVERIFY(doc.connectPorts({s.toStdString(), "simulation", o.toStdString(), "simulation"}));
    QVERIFY(doc.connectPorts({l.toStdString(), "layer", o.toStdString(), "layers"}));
    doc.setParam(e, "temperature", nodes::ParamValue(1500.0));
    doc.setParam(e, "fuel", nodes::ParamValue(0.8));
    doc.setParam(l, "species", nodes::ParamValue(std::string("flame")));
    doc.setParam(l, "color", nodes::ParamValue(nodes::Color{1.0f, 0.5f, 0.1f}));
    doc.setParam(s, "max_vortons", nodes::ParamValue(2048LL));
    doc.setMuted({c}, true);
    doc.renameGraph("test fire");
}
}  // namespace

class FileTests : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void saveThenLoadGivesTheSameGraph() {
        QTemporaryDir dir;
        Document doc;
        buildScene(doc);
        QVERIFY(doc.isDirty());
        const QString path = dir.filePath("fire.json");
        QString error;
        QVERIFY2(doc.save(path, &error), qPrintable(error));
        QVERIFY(!doc.isDirty());
        QCOMPARE(doc.filePath(), path);
        // Only the file itself is left: the temporary of the atomic save was renamed.
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden), QStringList{"fire.json"});
        Document other;
        QVERIFY2(other.load(path, &error), qPrintable(error));
        QVERIFY(other.graph() == doc.graph());
        QCOMPARE(other.undoStack()->count(), 0);
        QVERIFY(!other.isDirty());
        // And saving the loaded graph again writes the same bytes.
        const QString again = dir.filePath("again.json");
        QVERIFY(other.save(again, &error));
        QCOMPARE(readAll(again), readAll(path));
    }

    void openingABadFileKeepsTheCurrentGraph() {
        QTemporaryDir dir;
        Document doc;
        buildScene(doc);
        const QString good = dir.filePath("good.json");
        QVERIFY(doc.save(good, nullptr));
        doc.setParam(QString::fromStdString(doc.graph().nodes().front().id), "fuel", nodes::ParamValue(0.25));
        const std::string before = nodes::graphToString(doc.graph());
        const int undoCount = doc.undoStack()->count();

        QStringList bad;
        bad << dir.filePath("truncated.json");
        writeAll(bad.back(), "{\"format\": \"pyrograph-preset\", \"version\": 2, \"nodes\": [");
        bad << dir.filePath("array.json");
        writeAll(bad.back(), "[1, 2, 3]");
        bad << dir.filePath("empty.json");
        writeAll(bad.back(), "");
        bad << dir.filePath("missing.json");
        bad << dir.path();  // a directory
        for (const QFileInfo& fi : QDir(PYROGRAPH_SOURCE_DIR "/tests/data/bad").entryInfoList({"*.json"}, QDir::Files))
            if (fi.size() < 1024 * 1024) bad << fi.absoluteFilePath();

        for (const QString& path : bad) {
            QString shown;
            bool sawBox = false;
            // The dialog is modal: answer it from the event loop and record what it said.
            QTimer::singleShot(0, [&] {
                auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
                if (!box) return;
                sawBox = true;
                shown = box->text() + "\n" + box->informativeText();
                box->accept();
            });
            const bool ok = openFileReportingErrors(doc, path, nullptr);
            if (ok) {
                // Some corpus files are valid JSON that only fail validation; those load.
                QVERIFY2(!path.startsWith(dir.path()), qPrintable(path));
                doc.load(good, nullptr);
                doc.setParam(QString::fromStdString(doc.graph().nodes().front().id), "fuel", nodes::ParamValue(0.25));
                continue;
            }
            QVERIFY2(sawBox, qPrintable(path));
            QVERIFY2(shown.contains(QFileInfo(path).fileName()), qPrintable(shown));
            QCOMPARE(nodes::graphToString(doc.graph()), before);
            QCOMPARE(doc.filePath(), good);
            QVERIFY(doc.isDirty());
            if (path.startsWith(dir.path())) QCOMPARE(doc.undoStack()->count(), undoCount);
        }
    }

    void autosaveWritesTheRecoveryFileNotTheUsers() {
        QTemporaryDir dir;
        const QString root = dir.filePath("recovery");
        Document doc;
        buildScene(doc);
        const QString user = dir.filePath("mine.json");
        QVERIFY(doc.save(user, nullptr));
        const QByteArray userBytes = readAll(user);
        const QDateTime userTime = QFileInfo(user).lastModified();

        Autosave autosave(&doc, root);
        QVERIFY(!autosave.saveNow());  // nothing unsaved: nothing written
        doc.setParam(QString::fromStdString(doc.graph().nodes().front().id), "temperature", nodes::ParamValue(999.0));
        QVERIFY(autosave.saveNow());
        const QString rec = autosave.recoveryFile();
        QVERIFY(QFileInfo(rec).absoluteFilePath().startsWith(QFileInfo(root).absoluteFilePath() + "/"));
        QVERIFY(QFileInfo(rec).absoluteFilePath() != QFileInfo(user).absoluteFilePath());
        // The recovery copy holds the unsaved edit; the user's file is untouched.
        QVERIFY(nodes::loadPresetFile(rec.toStdString()) == doc.graph());
        QCOMPARE(readAll(user), userBytes);
        QCOMPARE(QFileInfo(user).lastModified(), userTime);
        QVERIFY(!autosave.saveNow());  // no change since the last autosave

        // A live session is not offered for recovery...
        QVERIFY(Autosave::findStale(root).empty());
        // ...but a session whose process is gone is, with the file it was editing.
        const QString dead = QDir(root).filePath("crashed");
        QVERIFY(QDir().mkpath(dead));
        QVERIFY(QFile::copy(rec, dead + "/autosave.json"));
        writeAll(dead + "/autosave.meta.json", QByteArray("{\"originalPath\": \"") + user.toUtf8() + "\"}");
        const auto stale = Autosave::findStale(root);
        QCOMPARE(stale.size(), std::size_t(1));
        QCOMPARE(stale.front().originalPath, user);
        QVERIFY(nodes::loadPresetFile(stale.front().graphFile.toStdString()) == doc.graph());
        Autosave::discard(stale.front());
        QVERIFY(!QFileInfo::exists(dead));

        // Saving makes the recovery copy obsolete; a clean exit removes the session.
        QVERIFY(doc.save(user, nullptr));
        QVERIFY(!QFileInfo::exists(rec));
        autosave.finishCleanly();
        QVERIFY(!QFileInfo::exists(autosave.sessionDir()));
    }

    void aFlipbookSheetPlacesFramesRowByRowWithAlpha() {
        FlipbookLayout l{2, 3, QSize(8, 8)};
        std::vector<QImage> frames;
        for (int i = 0; i < 6; ++i) {
            QImage f(8, 8, QImage::Format_ARGB32_Premultiplied);
            f.fill(Qt::transparent);
            f.setPixelColor(0, 0, QColor(i * 40, 0, 0, 255));
            frames.push_back(f);
        }
        const QImage sheet = composeSpriteSheet(frames, l);
        QCOMPARE(sheet.size(), QSize(24, 16));
        QVERIFY(sheet.hasAlphaChannel());
        for (int i = 0; i < 6; ++i) {
            const QPoint c = flipbookCell(i, l);
            QCOMPARE(sheet.pixelColor(c.x() * 8, c.y() * 8).red(), i * 40);
            QCOMPARE(sheet.pixelColor(c.x() * 8 + 4, c.y() * 8 + 4).alpha(), 0);
        }
        QCOMPARE(flipbookCell(3, l), QPoint(0, 1));
    }

    // A looping sheet: cell i < K is (1 - i/K)·frames[N + i] + (i/K)·frames[i], so the cell after
    // the last is the frame that follows it; the other cells are their own frames.
    void aLoopingSheetCrossfadesTheFramesAfterItsLastIntoItsFirst() {
        std::vector<QImage> frames;
        for (int i = 0; i < 6; ++i) {
            QImage f(2, 2, QImage::Format_RGBA8888_Premultiplied);
            f.fill(QColor(20 * i, 0, 200 - 20 * i, 255));
            frames.push_back(f);
        }
        const std::vector<QImage> looped = loopFrames(frames, 4, 2);
        QCOMPARE(looped.size(), std::size_t(4));
        QCOMPARE(looped[0], frames[4]);  // weight 0 on frames[0]
        QCOMPARE(looped[1].pixelColor(1, 1), QColor((100 + 20) / 2, 0, (100 + 180) / 2, 255));
        QCOMPARE(looped[2], frames[2]);
        QCOMPARE(looped[3], frames[3]);
        QCOMPARE(looped[1].format(), frames[1].format());
        QCOMPARE(loopFrames(frames, 6, 0).size(), std::size_t(6));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, loopFrames(frames, 5, 2));  // 7 frames needed
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, loopFrames(frames, 2, 4));  // longer than the sheet
        // Premultiplied blending: half of opaque red over clear stays red, at half the alpha.
        QImage red(1, 1, QImage::Format_ARGB32_Premultiplied), clear(1, 1, QImage::Format_ARGB32_Premultiplied);
        red.fill(QColor(255, 0, 0, 255));
        clear.fill(Qt::transparent);
        QCOMPARE(blendFrames(red, clear, 0.5f).pixelColor(0, 0), QColor(255, 0, 0, 128));
        // Straight frames (six-way maps) blend channel by channel: a light level where the alpha
        // (the emission) is 0 is kept, not lost.
        QImage lit(1, 1, QImage::Format_ARGB32), dim(1, 1, QImage::Format_ARGB32);
        lit.fill(QColor(200, 150, 100, 0));
        dim.fill(QColor(100, 50, 0, 60));
        QCOMPARE(blendFrames(lit, dim, 0.0f).pixelColor(0, 0), QColor(200, 150, 100, 0));
        QCOMPARE(blendFrames(lit, dim, 0.5f).pixelColor(0, 0), QColor(150, 100, 50, 30));
        QCOMPARE(blendFrames(lit, dim, 0.5f).format(), QImage::Format_ARGB32);
    }

    // Frames with straight alpha (six-way lightmaps, motion vectors) keep their colour exactly
    // where the alpha is low or 0: a motion vector's 0.5 "no motion" must survive a clear pixel.
    void aStraightAlphaSheetKeepsTheColourOfClearPixels() {
        FlipbookLayout l{1, 2, QSize(4, 4)};
        std::vector<QImage> frames;
        for (int i = 0; i < 2; ++i) {
            QImage f(4, 4, QImage::Format_RGBA8888);
            f.fill(QColor(128, 128, 0, 0));
            f.setPixelColor(1, 1, QColor(200, 100 + i, 50, 3));
            frames.push_back(f);
        }
        const QImage sheet = composeSpriteSheet(frames, l);
        QVERIFY(!sheet.pixelFormat().premultiplied());
        // A frame that failed (null) leaves its cell clear.
        const QImage holed = composeSpriteSheet({frames[0], QImage()}, l);
        QCOMPARE(holed.pixelColor(1, 1), QColor(200, 100, 50, 3));
        QCOMPARE(holed.pixelColor(5, 1), QColor(0, 0, 0, 0));
        for (int i = 0; i < 2; ++i) {
            QCOMPARE(sheet.pixelColor(4 * i, 0), QColor(128, 128, 0, 0));
            QCOMPARE(sheet.pixelColor(4 * i + 1, 1), QColor(200, 100 + i, 50, 3));
        }
    }
};

QTEST_MAIN(FileTests)
#include "file_tests.moc"
