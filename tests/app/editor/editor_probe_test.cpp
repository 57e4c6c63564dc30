// QA probes of the editor: small, impatient-artist scenarios driven through the real widgets,
// actions and the Document API, looking for crashes, hangs and lost work.
//
// Every probe is named after what it checks. The first run (twenty-third pass) found eight
// defects, all fixed since (docs/reliability.md, findings 15-22; later sections i and j, the
// timeline and the presets browser, found more); a probe whose comment starts
// "DEFECT (if it fails)" guards one of them and says what went wrong. Probes that could take
// the whole process down run in a child process (this executable re-run with
// PYRO_PROBE_CHILD=<name>), so a crash is reported as a failed probe instead of killing the
// suite. No probe asserts a time: a hang is ctest's timeout; durations are only printed.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QClipboard>
#include <QColorDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLineEdit>
#include <QListWidget>
#include <QLabel>
#include <QMessageBox>
#include <QMimeData>
#include <QPointer>
#include <QProcess>
#include <QProgressDialog>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <QUndoStack>

#include <cmath>
#include <functional>
#include <limits>
#include <sys/stat.h>
#include <unistd.h>

#include "autosave.h"
#include "clipboard.h"
#include "document.h"
#include "editor_test_util.h"
#include "file_actions.h"
#include "inspector.h"
#include "main_window.h"
#include "node_canvas.h"
#include "presets_browser.h"
#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/declaration.h"
#include "pyrograph/nodes/preset.h"
#include "simulation_controller.h"
#include "timeline.h"  // section I
#include "viewport_widget.h"

using namespace pyro;
using namespace pyro::editor;
using testutil::noAutosave;

namespace {

const QString kPresets = QStringLiteral(PYROGRAPH_SOURCE_DIR "/presets");
const QString kCandle = kPresets + "/candle.json";
const QString kCampfire = kPresets + "/campfire.json";

std::string exact(const Document& d) { return nodes::graphToString(d.graph()); }
std::string exact(const Document* d) { return nodes::graphToString(d->graph()); }

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}
bool writeAll(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) return false;
    return f.write(bytes) == bytes.size();
}

// The first difference between two texts, for failure messages.
QString firstDiff(const std::string& a, const std::string& b) {
    std::size_t i = 0;
    while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
    const std::size_t from = i > 60 ? i - 60 : 0;
    return QStringLiteral("differs at %1:\n--- want ...%2\n--- got  ...%3")
        .arg(i)
        .arg(QString::fromStdString(a.substr(from, 160)))
        .arg(QString::fromStdString(b.substr(from, 160)));
}

// Answers every modal widget that comes up while a blocking call runs, and records it.
// The handler returns true when it dealt with the widget; otherwise a QMessageBox gets its
// escape/Cancel/No button (or OK) and any other dialog is rejected.
class Responder : public QObject {
public:
    using Handler = std::function<bool(QWidget*)>;
    explicit Responder(Handler h = {}) : handler_(std::move(h)) {
        connect(&timer_, &QTimer::timeout, this, [this] { tick(); });
        timer_.start(10);
    }
    QStringList log;  // "objectName|title|text|informative"
    int count() const { return int(log.size()); }
    bool saw(const QString& needle) const {
        for (const auto& l : log)
            if (l.contains(needle, Qt::CaseInsensitive)) return true;
        return false;
    }
    void setHandler(Handler h) { handler_ = std::move(h); }

private:
    void tick() {
        QWidget* w = QApplication::activeModalWidget();
        if (!w || w == last_) return;
        // A widget we answered may stay up for a moment: only act once per widget.
        last_ = w;
        QString line = w->objectName() + "|" + w->windowTitle();
        if (auto* b = qobject_cast<QMessageBox*>(w)) line += "|" + b->text() + "|" + b->informativeText();
        log << line;
        QPointer<QWidget> guard(w);
        if (handler_ && handler_(w)) return;
        if (!guard) return;
        if (auto* b = qobject_cast<QMessageBox*>(w)) {
            for (auto which : {QMessageBox::Cancel, QMessageBox::No, QMessageBox::Ok}) {
                if (QAbstractButton* btn = b->button(which)) {
                    btn->click();
                    return;
                }
            }
            if (b->escapeButton()) {
                b->escapeButton()->click();
                return;
            }
            b->reject();
            return;
        }
        if (auto* d = qobject_cast<QDialog*>(w)) d->reject();
    }
    Handler handler_;
    QTimer timer_;
    QPointer<QWidget> last_;
};

bool clickBoxButton(QWidget* w, QMessageBox::StandardButton which) {
    auto* b = qobject_cast<QMessageBox*>(w);
    if (!b || !b->button(which)) return false;
    b->button(which)->click();
    return true;
}

// A file dialog answer: select `path` and accept.
bool answerFileDialog(QWidget* w, const QString& path) {
    auto* fd = qobject_cast<QFileDialog*>(w);
    if (!fd) return false;
    if (path.isEmpty()) {
        fd->reject();
        return true;
    }
    fd->selectFile(path);
    static_cast<QDialog*>(fd)->accept();
    return true;
}

void pump(int ms) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) {
        QApplication::processEvents(QEventLoop::AllEvents, 5);
        QTest::qWait(1);
    }
}

QAction* actionByText(QWidget* w, const QString& text) {
    for (QAction* a : w->findChildren<QAction*>())
        if (a->text() == text) return a;
    return nullptr;
}

// A campfire-like graph built with the document's own edits; returns ids.
struct Built {
    QString e, c, s, l1, l2, l3, o;
};
Built buildScene(Document& doc) {
    Built b;
    b.e = doc.addNode("emitter", {0, 0});
    b.c = doc.addNode("combustion", {0, 200});
    b.s = doc.addNode("solver", {300, 0});
    b.l1 = doc.addNode("render_layer", {300, 250});
    b.l2 = doc.addNode("render_layer", {300, 400});
    b.l3 = doc.addNode("render_layer", {300, 550});
    b.o = doc.addNode("output", {600, 0});
    doc.connectPorts({b.e.toStdString(), "source", b.s.toStdString(), "sources"});
    doc.connectPorts({b.c.toStdString(), "physics", b.s.toStdString(), "physics"});
    doc.connectPorts({b.s.toStdString(), "simulation", b.o.toStdString(), "simulation"});
    doc.connectPorts({b.l1.toStdString(), "layer", b.o.toStdString(), "layers"});
    doc.connectPorts({b.l2.toStdString(), "layer", b.o.toStdString(), "layers"});
    doc.connectPorts({b.l3.toStdString(), "layer", b.o.toStdString(), "layers"});
    doc.setParam(b.l1, "species", nodes::ParamValue(std::string("flame")));
    doc.setParam(b.l2, "species", nodes::ParamValue(std::string("smoke")));
    return b;
}

std::vector<std::string> compiledLayerOrder(const Document& doc) {
    std::vector<std::string> out;
    const auto r = nodes::compile(doc.graph());
    if (r.scene)
        for (const auto& l : r.scene->layers) out.push_back(l.name);
    return out;
}

// ---- child-process probes (may crash) -----------------------------------------------------

QString clipboardWith(const QString& nodeFields, const QString& connections = "[]") {
    return QStringLiteral(R"({"format": "pyrograph-clipboard", "version": 1, "nodes": [{"id": "a", "type": "emitter"%1}], "connections": %2})")
        .arg(nodeFields, connections);
}

// Pastes args[1] into a small graph: 0 if refused cleanly (no ids, a message, graph and undo
// stack unchanged) or pasted; 12 if refused without a message; 13 if refused but changed.
int childPasteText(const QStringList& args) {
    Document doc;
    doc.addNode("solver", {0, 0});
    const std::string before = exact(doc);
    const int count = doc.undoStack()->count();
    QString error;
    const QStringList ids = doc.paste(args.value(1), {0, 0}, &error);
    if (!ids.isEmpty()) return 0;
    if (error.isEmpty()) return 12;
    if (exact(doc) != before || doc.undoStack()->count() != count) return 13;
    return 0;
}

int childCanvasCtrlVWrongTypes(const QStringList&) {
    // The artist's path: text on the system clipboard, Ctrl+V over the canvas.
    Document doc;
    NodeCanvasView view(&doc);
    view.resize(800, 600);
    view.show();
    if (!QTest::qWaitForWindowExposed(&view)) return 20;
    view.setFocus();
    QApplication::clipboard()->setText(clipboardWith(R"(, "muted": "yes")"));
    QTest::keyClick(&view, Qt::Key_V, Qt::ControlModifier);
    return doc.graph().nodes().empty() ? 0 : 21;
}

int childOpenFifo(const QStringList& args) {
    // File > Open on a named pipe nobody writes to (e.g. picked by mistake in the dialog).
    Document doc;
    QString error;
    QTimer::singleShot(0, [] {});
    const bool ok = doc.load(args.value(1), &error);
    std::fprintf(stderr, "load returned %d: %s\n", ok, qPrintable(error));
    return ok ? 30 : 0;
}

int runChildMain(const QString& name, const QStringList& args) {
    if (name == "pasteText") return childPasteText(args);
    if (name == "canvasCtrlVWrongTypes") return childCanvasCtrlVWrongTypes(args);
    if (name == "openFifo") return childOpenFifo(args);
    return 99;
}

struct ChildResult {
    bool started = false, finished = false, crashed = false;
    int exitCode = -1;
    QString output;
};

ChildResult runChild(const QString& name, const QStringList& args = {}, int timeoutMs = 30000) {
    ChildResult r;
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("PYRO_PROBE_CHILD", name);
    p.setProcessEnvironment(env);
    p.setProcessChannelMode(QProcess::MergedChannels);
    p.start(QCoreApplication::applicationFilePath(), QStringList{name} + args);
    r.started = p.waitForStarted();
    r.finished = p.waitForFinished(timeoutMs);
    if (!r.finished) {
        p.kill();
        p.waitForFinished(5000);
    }
    r.crashed = p.exitStatus() == QProcess::CrashExit;
    r.exitCode = p.exitCode();
    r.output = QString::fromLocal8Bit(p.readAll()).right(2000);
    return r;
}

QString describe(const ChildResult& r) {
    if (!r.finished) return "child HUNG (killed after timeout). Output:\n" + r.output;
    if (r.crashed) return "child CRASHED. Output:\n" + r.output;
    return QStringLiteral("child exit code %1. Output:\n%2").arg(r.exitCode).arg(r.output);
}

}  // namespace

class EditorProbes : public QObject {
    Q_OBJECT
    QTemporaryDir tmp;

private Q_SLOTS:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QVERIFY(tmp.isValid());
    }

    // ================================ A. Undo / redo ========================================

    // Undo after every kind of edit, one step at a time, back to the empty graph: each
    // intermediate graph must be EXACTLY (byte for byte, wire order included) what it was
    // before that edit; then redo forward again, matching every state on the way.
    // DEFECT (if it fails): undo restores wires by appending them (Graph::connect), so the wire
    // order - which the Output node's layers input uses as draw order - changes.
    void a01_undoRedoOfEveryEditKindRestoresExactJson() {
        Document doc;
        NodeCanvasView view(&doc);
        std::vector<std::string> states{exact(doc)};
        std::vector<QString> what{"start"};
        auto record = [&](const QString& w) {
            states.push_back(exact(doc));
            what.push_back(w);
        };
        const Built b = buildScene(doc);
        record("build");  // several steps: only compare at step granularity below
        // Undo counts per recorded state, so we can walk the stack in the same units.
        std::vector<int> counts{0, doc.undoStack()->count()};
        auto step = [&](const QString& w, const std::function<void()>& edit) {
            edit();
            record(w);
            counts.push_back(doc.undoStack()->count());
        };
        step("move", [&] { doc.moveNodes({{b.e.toStdString(), QPointF(-50, 20)}}, 0); });
        step("param", [&] { doc.setParam(b.e, "temperature", nodes::ParamValue(1234.5)); });
        step("mute", [&] { doc.setMuted({b.c}, true); });
        step("delete middle layer", [&] { doc.removeNodes({b.l2}); });
        step("rename node", [&] { QVERIFY(doc.renameNode(b.s, "main_solver")); });
        step("disconnect", [&] { QVERIFY(doc.disconnectPorts({b.e.toStdString(), "source", "main_solver", "sources"})); });
        step("paste", [&] {
            view.nodeScene()->selectNodes({b.e, b.l1});
            view.copySelection();
            QVERIFY(!doc.paste(QApplication::clipboard()->mimeData()->text(), {30, 30}).isEmpty());
        });
        step("duplicate", [&] { QVERIFY(!doc.duplicate({b.l3}).isEmpty()); });
        step("rename graph", [&] { doc.renameGraph("probe fire"); });
        step("delete node + wire together", [&] {
            doc.removeItems({b.l1}, {{b.c.toStdString(), "physics", "main_solver", "physics"}});
        });
        QUndoStack* u = doc.undoStack();
        // Walk back.
        for (int i = int(states.size()) - 1; i > 0; --i) {
            while (u->index() > counts[i - 1]) u->undo();
            if (exact(doc) != states[i - 1])
                QFAIL(qPrintable("undo of '" + what[i] + "' did not restore the graph exactly: " +
                                 firstDiff(states[i - 1], exact(doc))));
        }
        // And forward again.
        for (std::size_t i = 1; i < states.size(); ++i) {
            while (u->index() < counts[i]) u->redo();
            if (exact(doc) != states[i])
                QFAIL(qPrintable("redo of '" + what[i] + "' did not give the same graph: " +
                                 firstDiff(states[i], exact(doc))));
        }
    }

    // The artist deletes the middle render layer by mistake and presses Ctrl+Z.
    // DEFECT (if it fails): the layer comes back last, so it is drawn in a different order
    // (output.layers is "drawn in wire order") and the saved file differs.
    void a02_deleteMiddleRenderLayerThenUndoKeepsDrawOrder() {
        Document doc;
        const Built b = buildScene(doc);
        const std::string before = exact(doc);
        const auto layersBefore = compiledLayerOrder(doc);
        QCOMPARE(layersBefore.size(), std::size_t(3));
        NodeCanvasView view(&doc);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        view.nodeScene()->selectNodes({b.l2});
        view.setFocus();
        QTest::keyClick(&view, Qt::Key_Delete);
        QCOMPARE(compiledLayerOrder(doc).size(), std::size_t(2));
        QTest::keyClick(&view, Qt::Key_Z, Qt::ControlModifier);  // no action on a bare view: use the stack
        if (doc.undoStack()->index() == doc.undoStack()->count()) doc.undoStack()->undo();
        const auto layersAfter = compiledLayerOrder(doc);
        QVERIFY2(layersAfter == layersBefore,
                 qPrintable(QStringLiteral("layer draw order after undo: %1 (was %2)")
                                .arg(QString::fromStdString(layersAfter.empty() ? "" : layersAfter[0] + "," + layersAfter[1] + "," + layersAfter[2]))
                                .arg(QString::fromStdString(layersBefore[0] + "," + layersBefore[1] + "," + layersBefore[2]))));
        QVERIFY2(exact(doc) == before, qPrintable(firstDiff(before, exact(doc))));
    }

    // Rename a node that has wires, undo: the file must be what it was.
    void a03_renameNodeThenUndoRestoresExactJson() {
        Document doc;
        const Built b = buildScene(doc);
        const std::string before = exact(doc);
        QVERIFY(doc.renameNode(b.l1, "flames"));
        doc.undoStack()->undo();
        QVERIFY2(exact(doc) == before, qPrintable(firstDiff(before, exact(doc))));
        doc.undoStack()->redo();
        doc.undoStack()->undo();
        QVERIFY2(exact(doc) == before, qPrintable(firstDiff(before, exact(doc))));
    }

    // Connecting a second solver into output.simulation (a single input) replaces the wire;
    // undo must bring the old wire back where it was.
    void a04_replacingASingleInputWireThenUndoRestoresExactJson() {
        Document doc;
        const Built b = buildScene(doc);
        const QString s2 = doc.addNode("solver", {300, -300});
        const std::string before = exact(doc);
        QVERIFY(doc.connectPorts({s2.toStdString(), "simulation", b.o.toStdString(), "simulation"}));
        QCOMPARE(doc.graph().inputsOf(b.o.toStdString(), "simulation").size(), std::size_t(1));
        doc.undoStack()->undo();
        QVERIFY2(exact(doc) == before, qPrintable(firstDiff(before, exact(doc))));
        // The same through "drop a wire on empty canvas, add a node": addNodeConnected.
        const QString s3 = doc.addNodeConnected("solver", {0, -600}, b.o.toStdString(), "simulation", false);
        QVERIFY(!s3.isEmpty());
        doc.undoStack()->undo();
        QVERIFY2(exact(doc) == before, qPrintable(firstDiff(before, exact(doc))));
    }

    void a05_undoPastTheSavePointMarksTheDocumentModified() {
        MainWindow w(noAutosave());
        Document* doc = w.document();
        buildScene(*doc);
        const QString path = tmp.filePath("a05.json");
        QString error;
        QVERIFY2(doc->save(path, &error), qPrintable(error));
        QVERIFY(!doc->isDirty());
        QVERIFY(!w.isWindowModified());
        QVERIFY(w.windowTitle().contains("[*]"));  // Qt shows its modified mark there
        doc->setParam(QString::fromStdString(doc->graph().nodes().front().id), "fuel", nodes::ParamValue(0.3));
        QVERIFY(doc->isDirty());
        QVERIFY(w.isWindowModified());
        doc->undoStack()->undo();  // back at the save point
        QVERIFY(!doc->isDirty());
        QVERIFY(!w.isWindowModified());
        doc->undoStack()->undo();  // past it
        QVERIFY(doc->isDirty());
        QVERIFY2(w.isWindowModified(), qPrintable(w.windowTitle()));
        doc->undoStack()->redo();
        QVERIFY(!doc->isDirty());
        // A rename of the graph alone also marks it modified and shows in the title.
        doc->renameGraph("renamed");
        QVERIFY(doc->isDirty());
        QVERIFY(w.isWindowModified());
        doc->undoStack()->setClean();
    }

    void a06_redoAfterANewEditIsRefused() {
        MainWindow w(noAutosave());
        Document* doc = w.document();
        const QString e = doc->addNode("emitter", {0, 0});
        doc->setParam(e, "fuel", nodes::ParamValue(0.1));
        doc->undoStack()->undo();
        QVERIFY(doc->undoStack()->canRedo());
        doc->setParam(e, "fuel", nodes::ParamValue(0.9));
        QVERIFY(!doc->undoStack()->canRedo());
        QAction* redo = actionByText(&w, doc->undoStack()->redoText().isEmpty() ? "&Redo" : "&Redo");
        for (QAction* a : w.findChildren<QAction*>())
            if (a->text().startsWith("&Redo")) redo = a;
        QVERIFY(redo);
        QVERIFY(!redo->isEnabled());
        const std::string before = exact(doc);
        redo->trigger();
        QCOMPARE(exact(doc), before);
        QCOMPARE(doc->graph().findNode(e.toStdString())->getFloat("fuel"), 0.9);
        doc->undoStack()->setClean();
    }

    // Ctrl+Z in the middle of a node drag, then keep dragging and release; undo everything.
    void a07_undoInTheMiddleOfANodeDrag() {
        Document doc;
        NodeCanvasView view(&doc);
        view.resize(1000, 700);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        view.resetTransform();
        view.centerOn(QPointF(200, 100));
        const QString e = doc.addNode("emitter", {0, 0});
        const std::string start = exact(doc);
        NodeItem* item = view.nodeScene()->nodeItem(e.toStdString());
        const QPointF grip = item->scenePos() + QPointF(60, 10);
        testutil::drag(&view, grip, grip + QPointF(100, 50), 5, false);
        doc.undoStack()->undo();  // the drag so far
        testutil::drag(&view, grip + QPointF(100, 50), grip + QPointF(200, 80), 5, true);
        while (doc.undoStack()->canUndo()) doc.undoStack()->undo();
        QVERIFY(doc.graph().nodes().empty());
        while (doc.undoStack()->canRedo()) doc.undoStack()->redo();
        QVERIFY(doc.graph().findNode(e.toStdString()));
        Q_UNUSED(start);
    }

    // A wire is being dragged from the emitter's output; meanwhile its node disappears (undo of
    // the add). Releasing over the solver must neither crash nor connect anything.
    void a08_wireDragWhileItsSourceNodeIsUndoneAway() {
        Document doc;
        NodeCanvasView view(&doc);
        view.resize(1200, 800);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        view.resetTransform();
        view.centerOn(QPointF(300, 100));
        const QString s = doc.addNode("solver", {400, 0});
        const QString e = doc.addNode("emitter", {0, 0});
        PortItem* from = view.nodeScene()->nodeItem(e.toStdString())->port("source", true);
        const QPointF to = view.nodeScene()->nodeItem(s.toStdString())->port("sources", false)->anchor();
        testutil::drag(&view, from->anchor(), to + QPointF(0, 30), 4, false);
        QVERIFY(view.nodeScene()->isDraggingWire());
        doc.undoStack()->undo();  // removes the emitter (and its PortItem)
        QVERIFY(!doc.graph().findNode(e.toStdString()));
        testutil::release(&view, to);
        QVERIFY(doc.graph().connections().empty());
        QVERIFY(!view.nodeScene()->isDraggingWire());
    }

    // ============================ B. Connections ===========================================

    void b01_everyIllegalConnectionIsRefusedWithAReasonAndNoUndoStep() {
        Document doc;
        const Built b = buildScene(doc);
        const QString m1 = doc.addNode("merge", {-300, 0});
        const QString m2 = doc.addNode("merge", {-300, 200});
        QVERIFY(doc.connectPorts({m1.toStdString(), "out", m2.toStdString(), "in"}));
        const std::string before = exact(doc);
        const int count = doc.undoStack()->count();
        const std::vector<std::pair<const char*, nodes::Connection>> bad = {
            {"type mismatch", {b.e.toStdString(), "source", b.s.toStdString(), "bodies"}},
            {"cycle", {m2.toStdString(), "out", m1.toStdString(), "in"}},
            {"self", {m1.toStdString(), "out", m1.toStdString(), "in"}},
            {"deleted node", {"emitter99", "source", b.s.toStdString(), "sources"}},
            {"duplicate", {m1.toStdString(), "out", m2.toStdString(), "in"}},
            {"unknown port", {b.e.toStdString(), "nope", b.s.toStdString(), "sources"}},
            {"output to output", {b.e.toStdString(), "source", b.s.toStdString(), "simulation"}},
            {"input to input", {b.s.toStdString(), "sources", m1.toStdString(), "in"}},
            {"empty", {"", "", "", ""}},
        };
        for (const auto& [what, c] : bad) {
            QString reason;
            QVERIFY2(!doc.connectPorts(c, &reason), what);
            QVERIFY2(!reason.isEmpty(), what);
        }
        QCOMPARE(doc.undoStack()->count(), count);
        QCOMPARE(exact(doc), before);
        // Disconnecting a wire that does not exist is refused too.
        QVERIFY(!doc.disconnectPorts({b.e.toStdString(), "source", m1.toStdString(), "in"}));
        QCOMPARE(doc.undoStack()->count(), count);
    }

    // Connect to a node, delete that node, then undo the delete and redo the connect chain.
    void b02_connectThenDeleteTargetThenUndoRedoChain() {
        Document doc;
        const QString e = doc.addNode("emitter", {0, 0});
        const QString s = doc.addNode("solver", {300, 0});
        QVERIFY(doc.connectPorts({e.toStdString(), "source", s.toStdString(), "sources"}));
        doc.removeNodes({s});
        const std::string afterDelete = exact(doc);
        for (int i = 0; i < 5; ++i) {
            doc.undoStack()->undo();
            QCOMPARE(doc.graph().connections().size(), std::size_t(1));
            doc.undoStack()->redo();
            QCOMPARE(exact(doc), afterDelete);
        }
        while (doc.undoStack()->canUndo()) doc.undoStack()->undo();
        QVERIFY(doc.graph().nodes().empty());
        while (doc.undoStack()->canRedo()) doc.undoStack()->redo();
        QCOMPARE(exact(doc), afterDelete);
    }

    // ============================ C. Inspector ==============================================

    // Select a node so the inspector shows it; delete it from the canvas with the inspector
    // open; then poke the stale widgets, undo, redo.
    void c01_deleteNodeWhileItsInspectorIsOpen() {
        MainWindow w(noAutosave());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Document* doc = w.document();
        const QString e = doc->addNode("emitter", {0, 0});
        w.canvas()->nodeScene()->selectNodes({e});
        QCOMPARE(w.inspector()->nodeId(), e);
        QPointer<QDoubleSpinBox> spin = w.inspector()->findChild<QDoubleSpinBox*>("param_temperature");
        QPointer<QSlider> slider = w.inspector()->findChild<QSlider*>("slider_temperature");
        QVERIFY(spin && slider);
        w.canvas()->setFocus();
        QTest::keyClick(w.canvas(), Qt::Key_Delete);
        QVERIFY(!doc->graph().findNode(e.toStdString()));
        QVERIFY(w.inspector()->nodeId().isEmpty());
        // Before the deferred delete runs, the old widgets still exist: editing them must be a no-op.
        const int count = doc->undoStack()->count();
        if (spin) spin->setValue(999.0);
        if (slider) slider->setValue(10);
        QCOMPARE(doc->undoStack()->count(), count);
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        QVERIFY(!spin);
        doc->undoStack()->undo();
        QVERIFY(doc->graph().findNode(e.toStdString()));
        w.canvas()->nodeScene()->selectNodes({e});
        QCOMPARE(w.inspector()->nodeId(), e);
        doc->undoStack()->redo();
        QVERIFY(w.inspector()->nodeId().isEmpty());
        doc->undoStack()->setClean();
    }

    // Typing NaN, inf, huge and negative numbers into a float parameter's spin box.
    void c02_typingNonFiniteOrOutOfRangeIntoASpinBoxKeepsTheParameterValid() {
        Document doc;
        const QString e = doc.addNode("emitter", {0, 0});
        Inspector insp(&doc);
        insp.show();
        insp.setNode(e);
        auto* spin = insp.findChild<QDoubleSpinBox*>("param_temperature");
        QVERIFY(spin);
        const nodes::ParamDecl* d = nodes::findNodeType("emitter")->param("temperature");
        for (const char* text : {"nan", "inf", "-inf", "1e999", "-1e30", "99999999999", "-5", "", "abc", "1,5e3"}) {
            QLineEdit* le = spin->findChild<QLineEdit*>();
            le->selectAll();
            QTest::keyClicks(le, text);
            QTest::keyClick(le, Qt::Key_Return);
            const double v = doc.graph().findNode(e.toStdString())->getFloat("temperature");
            QVERIFY2(std::isfinite(v) && v >= d->min && v <= d->max,
                     qPrintable(QStringLiteral("after typing '%1' the model holds %2").arg(text).arg(v)));
        }
        // Vec3 component spin boxes too.
        auto* vx = insp.findChild<QDoubleSpinBox*>("param_velocity_0");
        QVERIFY(vx);
        vx->setValue(std::numeric_limits<double>::quiet_NaN());
        const Vec3 v = doc.graph().findNode(e.toStdString())->getVec3("velocity");
        QVERIFY2(std::isfinite(v.x), "NaN reached a Vec3 parameter through its spin box");
    }

    // An integer parameter whose declared range is beyond int (solver seed: 0..2^53-1) holding a
    // large valid value. The inspector's QSpinBox is int-only.
    // DEFECT (if it fails): the spin box cannot show the value (int(x) overflow); the shown value
    // is wrong, and one click on the spin box arrow overwrites the user's seed.
    void c03_inspectorShowsALargeValidIntegerParameter() {
        Document doc;
        const QString s = doc.addNode("solver", {0, 0});
        const long long big = 5000000000LL;  // within the declared 0..9007199254740991
        doc.setParam(s, "seed", nodes::ParamValue(big));
        QCOMPARE(doc.graph().findNode(s.toStdString())->getInt("seed"), big);
        Inspector insp(&doc);
        insp.show();
        insp.setNode(s);
        auto* spin = insp.findChild<QAbstractSpinBox*>("param_seed");
        QVERIFY(spin);
        const QString shown = spin->text();
        // Stepping once should give big+1 (or at least keep the magnitude), never reset it.
        spin->stepUp();
        const long long after = doc.graph().findNode(s.toStdString())->getInt("seed");
        QVERIFY2(shown.contains("5000000000") && (after == big || after == big + 1),
                 qPrintable(QStringLiteral("model %1, inspector shows '%2'; one step up made the seed %3")
                                .arg(big).arg(shown).arg(after)));
    }

    // The colour picker is open on a render layer; meanwhile the layer is deleted (undo of its
    // add, e.g. by the autosave timer firing a queued edit or a second window). Picking a colour
    // afterwards must not crash or edit another node.
    void c04_colourDialogOpenWhileTheNodeIsDeleted() {
        Document doc;
        const QString keep = doc.addNode("render_layer", {0, 200});
        const QString l = doc.addNode("render_layer", {0, 0});
        Inspector insp(&doc);
        insp.show();
        insp.setNode(l);
        auto* swatch = insp.findChild<QPushButton*>("swatch_color");
        QVERIFY(swatch);
        const std::string keepBefore = nodes::graphToString([&] {
            nodes::Graph g;
            g.insertNode(*doc.graph().findNode(keep.toStdString()));
            return g;
        }());
        bool sawDialog = false;
        Responder r([&](QWidget* w) {
            auto* cd = qobject_cast<QColorDialog*>(w);
            if (!cd) return false;
            sawDialog = true;
            doc.undoStack()->undo();  // the layer goes away while the dialog is up
            pump(20);
            cd->setCurrentColor(Qt::green);
            cd->accept();
            return true;
        });
        swatch->click();
        QVERIFY(sawDialog);
        QVERIFY(!doc.graph().findNode(l.toStdString()));
        nodes::Graph g;
        g.insertNode(*doc.graph().findNode(keep.toStdString()));
        QCOMPARE(nodes::graphToString(g), keepBefore);
        pump(20);
    }

    // The Document API accepts any double: a script or a future widget passes NaN / inf.
    // DEFECT (if it fails): the value is stored; Save then writes a file that cannot be opened
    // again (and the autosave copy cannot be recovered) - the work is lost.
    void c05_nonFiniteParameterViaTheApiCannotMakeAnUnloadableFile() {
        QStringList lost;
        for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
            Document doc;
            buildScene(doc);
            const QString e = QString::fromStdString(doc.graph().nodes().front().id);
            doc.setParam(e, "temperature", nodes::ParamValue(bad));
            const QString path = tmp.filePath("c05.json");
            QString error;
            const bool saved = doc.save(path, &error);
            if (!saved) continue;  // refusing to save is acceptable (the work is still on screen)
            Document again;
            if (!again.load(path, &error))
                lost << QStringLiteral("setParam(%1) was accepted, Save reported success, but the saved file "
                                       "cannot be opened: %2").arg(bad).arg(error);
        }
        QVERIFY2(lost.isEmpty(), qPrintable(lost.join("\n")));
    }

    // Renaming through the inspector's name field with bad names keeps the node and says why.
    void c06_renamingToBadNamesViaTheInspectorIsRefused() {
        Document doc;
        const QString e = doc.addNode("emitter", {0, 0});
        const QString s = doc.addNode("solver", {300, 0});
        QVERIFY(doc.connectPorts({e.toStdString(), "source", s.toStdString(), "sources"}));
        Inspector insp(&doc);
        insp.show();
        insp.setNode(e);
        const std::string before = exact(doc);
        for (const QString& name : {QString(""), QString("   "), QString("a b"), s, QString("fläme"),
                                    QString("x/y"), QString("a.b")}) {
            auto* edit = insp.findChild<QLineEdit*>("nodeName");
            QVERIFY(edit);
            edit->setText(name);
            Q_EMIT edit->editingFinished();
            pump(5);
            QVERIFY2(exact(doc) == before, qPrintable("renamed to '" + name + "'"));
            QCOMPARE(insp.nodeId(), e);
        }
        // A very long valid name works and can be undone.
        auto* edit = insp.findChild<QLineEdit*>("nodeName");
        edit->setText(QString(5000, 'n'));
        Q_EMIT edit->editingFinished();
        pump(5);
        QVERIFY(doc.graph().findNode(std::string(5000, 'n')));
        doc.undoStack()->undo();
        QCOMPARE(exact(doc), before);
    }

    // ============================ D. Clipboard ==============================================

    void d01_pastingGarbageIsRefusedAndKeepsTheGraph() {
        Document doc;
        buildScene(doc);
        const std::string before = exact(doc);
        const int count = doc.undoStack()->count();
        const QStringList garbage = {
            "", " ", "null", "[]", "{}", "42", "\"text\"", "{\"format\": 1}",
            QString::fromLatin1(QByteArray("\xff\xfe\x00\x01garbage", 12)),
            R"({"format": "pyrograph-clipboard", "nodes": {}})",
            R"({"format": "pyrograph-clipboard", "nodes": [1, 2]})",
            R"({"format": "pyrograph-clipboard", "nodes": [{"id": "a"}]})",
            R"({"format": "pyrograph-clipboard", "nodes": [{"id": "a", "type": "dragon"}]})",
            R"({"format": "pyrograph-clipboard", "nodes": [{"id": "a", "type": "emitter"}, {"id": "a", "type": "emitter"}]})",
            R"({"format": "pyrograph-clipboard", "nodes": [{"id": "a", "type": "emitter", "params": {"temperature": "hot"}}]})",
            R"({"format": "pyrograph-clipboard", "nodes": [{"id": "a", "type": "emitter", "params": {"velocity": [1, 2]}}]})",
            R"({"format": "pyrograph-clipboard", "nodes": [{"id": "a", "type": "solver", "params": {"max_vortons": 1.5}}]})",
            R"({"format": "pyrograph-clipboard", "nodes": [], "connections": 7})",
            R"({"format": "pyrograph-preset", "version": 5, "nodes": []})",
            R"({"format": "pyrograph-clipboard", "nodes": [)",
            QString(100000, '[') + QString(100000, ']'),
        };
        // Each in a child process first: a paste that throws something other than a
        // ClipboardError terminates the editor.
        QStringList crashed;
        for (const QString& t : garbage) {
            if (t.size() > 1000) continue;  // too long for a command line; checked in-process below
            const ChildResult r = runChild("pasteText", {t});
            if (!r.finished || r.crashed || r.exitCode != 0)
                crashed << QStringLiteral("'%1' -> %2").arg(t.left(80), describe(r).left(300));
        }
        QVERIFY2(crashed.isEmpty(), qPrintable("pasting these crashed or misbehaved:\n" + crashed.join("\n")));
        for (const QString& t : garbage) {
            QString error;
            const QStringList ids = doc.paste(t, {0, 0}, &error);
            QVERIFY2(ids.isEmpty(), qPrintable("pasted: " + t.left(80)));
            QVERIFY2(!error.isEmpty(), qPrintable("no message for: " + t.left(80)));
            QCOMPARE(exact(doc), before);
            QCOMPARE(doc.undoStack()->count(), count);
        }
    }

    // A clipboard whose fields have the wrong JSON type (a hand-edited or foreign snippet).
    // DEFECT (if it fails): nlohmann::json::value() throws type_error, which is not a
    // ClipboardError, escapes Document::paste and terminates the editor.
    void d02_pastingWrongJsonTypesDoesNotCrash() {
        const QStringList texts = {
            clipboardWith(R"(, "muted": "yes")"),
            clipboardWith(R"(, "muted": 1)"),
            clipboardWith(R"(, "x": "left")"),
            clipboardWith(R"(, "y": [1, 2])"),
            clipboardWith(R"(, "id": 5)"),
            clipboardWith(R"(, "params": {"temperature": null})"),
            clipboardWith("", R"([{"from": 1, "fromPort": "source", "to": "a", "toPort": "x"}])"),
            clipboardWith("", R"([{"from": "a", "fromPort": null, "to": "a", "toPort": "x"}])"),
            R"({"format": ["pyrograph-clipboard"], "nodes": []})",
        };
        QStringList bad;
        for (const QString& t : texts) {
            const ChildResult r = runChild("pasteText", {t});
            if (!r.finished || r.crashed || r.exitCode != 0) bad << QStringLiteral("%1\n   -> %2").arg(t, describe(r).left(400));
        }
        QVERIFY2(bad.isEmpty(), qPrintable(QStringLiteral("%1 of %2 wrong-typed clipboards crashed or misbehaved:\n")
                                               .arg(bad.size()).arg(texts.size()) + bad.join("\n")));
    }

    // The same through the canvas: the text is on the system clipboard, Ctrl+V.
    void d03_ctrlVOfWrongTypedTextOnTheCanvasDoesNotCrash() {
        const ChildResult r = runChild("canvasCtrlVWrongTypes");
        QVERIFY(r.started);
        QVERIFY2(r.finished && !r.crashed && r.exitCode == 0, qPrintable(describe(r)));
    }

    // Values a preset could never hold, pasted: huge colour (overflows float), huge position,
    // unknown enum option, NaN-like strings. Whatever the paste does, the result must still
    // save and load (no lost work).
    // DEFECT (if it fails): the paste accepts values that the preset loader refuses (enum
    // options, non-finite floats), so Save writes a file that cannot be opened again.
    void d04_pastedValuesTheLoaderRefusesCannotMakeAnUnloadableFile() {
        const QStringList snippets = {
            clipboardWith(R"(, "params": {"shape": "hexagon"})"),
            clipboardWith(R"(, "params": {"velocity": [1e300, 0, 0]})"),
            clipboardWith(R"(, "params": {"temperature": 1e308})"),
            clipboardWith(R"(, "x": 1e308, "y": -1e308)"),
        };
        QStringList lost;
        for (const QString& t : snippets) {
            Document doc;
            buildScene(doc);
            QString error;
            const QStringList ids = doc.paste(t, {0, 0}, &error);
            if (ids.isEmpty()) continue;  // refused: fine
            const QString path = tmp.filePath("d04.json");
            if (!doc.save(path, &error)) continue;  // refused to save: the work is still on screen
            Document again;
            if (!again.load(path, &error)) lost << t + "\n   -> saved fine, but the file cannot be opened: " + error;
        }
        QVERIFY2(lost.isEmpty(), qPrintable(lost.join("\n")));
    }

    // Paste the same nodes twice into a graph that already uses their ids; wires among them kept.
    void d05_pastingCollidingIdsGivesFreshIdsAndKeepsTheirWires() {
        Document doc;
        const Built b = buildScene(doc);
        const QString json = bundleToJson(bundleFromGraph(doc.graph(), {b.e.toStdString(), b.s.toStdString()}));
        const std::size_t wires = doc.graph().connections().size();
        const QStringList a = doc.paste(json, {10, 10});
        const QStringList c = doc.paste(json, {20, 20});
        QCOMPARE(a.size(), 2);
        QCOMPARE(c.size(), 2);
        QSet<QString> all;
        for (const auto& n : doc.graph().nodes()) all.insert(QString::fromStdString(n.id));
        QCOMPARE(all.size(), int(doc.graph().nodes().size()));
        QCOMPARE(doc.graph().connections().size(), wires + 2);
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        QCOMPARE(doc.graph().connections().size(), wires);
    }

    // A big paste (2,000 nodes with wires) and its undo must not freeze the editor. The law,
    // stated without any clock: one edit validates the graph ONCE and emits issuesChanged and
    // graphChanged ONCE, however many nodes it inserts or removes (paste, undo, redo), and the
    // views still end up right (an item and a correct badge per node, an item per wire).
    // DEFECT (if it fails): every inserted node and wire re-validated the whole graph and
    // refreshed every canvas badge and the inspector's problem list (quadratic: 11 s for the
    // paste and 11 s for its undo), so the window hung.
    void d06_aBigPasteAndItsUndoStayResponsive() {
        Document doc;
        NodeCanvasView view(&doc);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        constexpr int kPairs = 1000;
        QString nodesText, wiresText;
        for (int i = 0; i < kPairs; ++i) {
            nodesText += QStringLiteral(R"(%1{"id": "e%2", "type": "emitter", "x": %3, "y": 0}, {"id": "m%2", "type": "merge", "x": %3, "y": 200})")
                             .arg(i ? "," : "").arg(i).arg(i * 10);
            wiresText += QStringLiteral(R"(%1{"from": "e%2", "fromPort": "source", "to": "m%2", "toPort": "in"})")
                             .arg(i ? "," : "").arg(i);
        }
        const QString text = QStringLiteral(R"({"format": "pyrograph-clipboard", "version": 1, "nodes": [%1], "connections": [%2]})")
                                 .arg(nodesText, wiresText);
        NodeScene* scene = view.nodeScene();
        // The canvas shows exactly the graph: one item per node with the badge its issues
        // call for, one item per wire.
        auto canvasMatches = [&]() -> QString {
            if (scene->wireItems().size() != doc.graph().connections().size())
                return QStringLiteral("%1 wire items for %2 wires").arg(scene->wireItems().size()).arg(doc.graph().connections().size());
            int items = 0;
            for (QGraphicsItem* it : scene->items())
                if (dynamic_cast<NodeItem*>(it)) ++items;
            if (std::size_t(items) != doc.graph().nodes().size())
                return QStringLiteral("%1 node items for %2 nodes").arg(items).arg(doc.graph().nodes().size());
            for (const auto& n : doc.graph().nodes()) {
                NodeItem* item = scene->nodeItem(n.id);
                if (!item) return "no item for " + QString::fromStdString(n.id);
                if (item->hasErrorBadge() != !doc.issuesFor(n.id).empty())
                    return "stale badge on " + QString::fromStdString(n.id);
            }
            return {};
        };
        // One edit = one validation, one issuesChanged, one graphChanged.
        // After a failure the rest is skipped (a QCOMPARE in a lambda only leaves the lambda).
        auto once = [&](const char* what, const std::function<void()>& edit) {
            if (QTest::currentTestFailed()) return;
            QSignalSpy issues(&doc, &Document::issuesChanged), changes(&doc, &Document::graphChanged);
            const quint64 validations = doc.validationCount();
            QElapsedTimer t;  // reported, never asserted
            t.start();
            edit();
            qInfo("%s of %d nodes: %lld ms", what, 2 * kPairs, t.elapsed());
            QCOMPARE(doc.validationCount() - validations, quint64(1));
            QCOMPARE(issues.count(), 1);
            QCOMPARE(changes.count(), 1);
            // ... and the issues are the current graph's.
            QStringList cached, fresh;
            for (const auto& i : doc.issues()) cached << QString::fromStdString(i.toString());
            for (const auto& i : nodes::validate(doc.graph())) fresh << QString::fromStdString(i.toString());
            QCOMPARE(cached, fresh);
            const QString mismatch = canvasMatches();
            QVERIFY2(mismatch.isEmpty(), qPrintable(QStringLiteral("%1: canvas %2").arg(what, mismatch)));
        };
        const std::string before = exact(doc);
        QStringList ids;
        once("paste", [&] {
            QString error;
            ids = doc.paste(text, {0, 0}, &error);
        });
        QCOMPARE(ids.size(), 2 * kPairs);
        QCOMPARE(doc.graph().nodes().size(), std::size_t(2 * kPairs));
        QCOMPARE(doc.graph().connections().size(), std::size_t(kPairs));
        QCOMPARE(doc.undoStack()->count(), 1);
        const std::string after = exact(doc);
        once("undo", [&] { doc.undoStack()->undo(); });
        QVERIFY(doc.graph().nodes().empty());
        QCOMPARE(exact(doc), before);
        once("redo", [&] { doc.undoStack()->redo(); });
        QCOMPARE(exact(doc), after);
        // Deleting them all is one edit too, and its undo gives the same JSON back.
        once("delete", [&] { doc.removeNodes(ids); });
        QVERIFY(doc.graph().nodes().empty());
        once("undo of delete", [&] { doc.undoStack()->undo(); });
        QCOMPARE(exact(doc), after);
        if (QTest::currentTestFailed()) return;
        // A whole main window (inspector on its graph page, which rebuilds its problem list on
        // every issuesChanged): 500 nodes, one issuesChanged.
        {
            MainWindow w(noAutosave());
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            QString small = text;
            const QString cut = QStringLiteral(R"({"id": "e250")");
            const int at = small.indexOf(cut);
            QVERIFY(at > 0);
            small = small.left(at - 1) + "], \"connections\": []}";  // 500 nodes, no wires
            QSignalSpy issues(w.document(), &Document::issuesChanged);
            QElapsedTimer t;
            t.start();
            QCOMPARE(w.document()->paste(small, {0, 0}).size(), 500);
            qInfo("  main window: paste of 500 nodes %lld ms", t.elapsed());
            QCOMPARE(issues.count(), 1);
            QCOMPARE(w.document()->graph().nodes().size(), std::size_t(500));
            w.document()->undoStack()->setClean();
        }
    }

    // Two wires into the same single input in one paste, and a duplicate wire.
    void d07_pastedWireConflictsAreResolvedAndUndoable() {
        Document doc;
        const std::string before = exact(doc);
        const QString text = R"({"format": "pyrograph-clipboard", "version": 1, "nodes": [
            {"id": "s1", "type": "solver"}, {"id": "s2", "type": "solver"}, {"id": "o", "type": "output"},
            {"id": "e", "type": "emitter"}],
          "connections": [
            {"from": "s1", "fromPort": "simulation", "to": "o", "toPort": "simulation"},
            {"from": "s2", "fromPort": "simulation", "to": "o", "toPort": "simulation"},
            {"from": "e", "fromPort": "source", "to": "s1", "toPort": "sources"},
            {"from": "e", "fromPort": "source", "to": "s1", "toPort": "sources"},
            {"from": "e", "fromPort": "source", "to": "o", "toPort": "layers"},
            {"from": "o", "fromPort": "simulation", "to": "s1", "toPort": "sources"}]})";
        QString error;
        const QStringList ids = doc.paste(text, {0, 0}, &error);
        QCOMPARE(ids.size(), 4);
        const std::string after = exact(doc);
        QCOMPARE(doc.graph().connections().size(), std::size_t(2));
        QVERIFY(nodes::validate(doc.graph()).size() < 100);
        doc.undoStack()->undo();
        QCOMPARE(exact(doc), before);
        doc.undoStack()->redo();
        QCOMPARE(exact(doc), after);
    }

    // ============================ E. Files ==================================================

    // File > Open on every kind of bad path, from a saved, unmodified document: the graph, its
    // path and its clean state stay as they were, and a box names the file.
    void e01_openingBadPathsKeepsTheGraphItsPathAndItsCleanState() {
        MainWindow w(noAutosave());
        QVERIFY(w.openFile(kCandle));
        Document* doc = w.document();
        const std::string before = exact(doc);
        QVERIFY(!doc->isDirty());
        QStringList bad;
        bad << tmp.filePath("missing.json") << tmp.path() << "" << "/" << "/dev/null" << "/proc/self/status";
        if (::geteuid() != 0) {  // root reads anything: the permission case needs a normal user
            const QString unreadable = tmp.filePath("unreadable.json");
            QVERIFY(QFile::copy(kCandle, unreadable));
            QFile(unreadable).setPermissions(QFileDevice::Permissions());
            bad << unreadable;
        }
        const QString huge = tmp.filePath("huge.json");
        {
            QFile f(huge);
            QVERIFY(f.open(QIODevice::WriteOnly));
            QByteArray chunk(1024 * 1024, ' ');
            f.write("{\"format\": \"pyrograph-preset\", \"version\": 5, \"nodes\": [");
            for (int i = 0; i < 20; ++i) f.write(chunk);
            f.write("]}");
        }
        bad << huge;
        const QString bin = tmp.filePath("binary.json");
        writeAll(bin, QByteArray("\x00\x01\x02\xff\xfe", 5));
        bad << bin;
        const QString many = tmp.filePath("many-nodes.json");
        {
            QByteArray t = "{\"format\": \"pyrograph-preset\", \"version\": 5, \"nodes\": [";
            for (int i = 0; i < 10001; ++i)
                t += (i ? "," : "") + QByteArray("{\"id\": \"e") + QByteArray::number(i) + "\", \"type\": \"emitter\"}";
            t += "], \"connections\": []}";
            writeAll(many, t);
        }
        bad << many;
        for (const QString& path : bad) {
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Ok); });
            QElapsedTimer t;
            t.start();
            const bool ok = w.openFile(path);
            QVERIFY2(!ok, qPrintable("opened: " + path));
            QVERIFY2(r.saw("openErrorBox"), qPrintable("no error box for: " + path));
            QCOMPARE(exact(doc), before);
            QCOMPARE(doc->filePath(), kCandle);
            QVERIFY2(!doc->isDirty(), qPrintable(path));
            qInfo("%s: %lld ms", qPrintable(path), qlonglong(t.elapsed()));  // a hang is ctest's timeout, not a timing assertion
        }
    }

    // File > Open on a named pipe: must not hang the editor.
    // DEFECT (if it fails): reading blocks forever in open() of the FIFO.
    void e02_openingANamedPipeDoesNotHang() {
        const QString fifo = tmp.filePath("pipe.json");
        QFile::remove(fifo);
        QCOMPARE(::mkfifo(fifo.toLocal8Bit().constData(), 0600), 0);
        const ChildResult r = runChild("openFifo", {fifo}, 8000);
        QVERIFY2(r.finished && !r.crashed && r.exitCode == 0, qPrintable(describe(r)));
    }

    void e03_savingToAnUnwritablePlaceKeepsTheWorkModifiedAndThePathUnchanged() {
        Document doc;
        buildScene(doc);
        const QString good = tmp.filePath("e03.json");
        QVERIFY(doc.save(good, nullptr));
        doc.renameGraph("edited after save");
        const QByteArray goodBytes = readAll(good);
        const QString roDir = tmp.filePath("readonly");
        QDir().mkpath(roDir);
        QFile(roDir).setPermissions(QFileDevice::ReadOwner | QFileDevice::ExeOwner);
        const QString dirTarget = tmp.filePath("a-directory.json");
        QDir().mkpath(dirTarget);
        QStringList targets = {dirTarget, "/dev/full", tmp.filePath("no/such/dir/x.json"), "", good + "/child.json",
                               "/proc/version", "/sys/x.json"};
        if (::geteuid() != 0) targets << roDir + "/x.json";  // root writes anywhere
        for (const QString& t : targets) {
            QString error;
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Ok); });
            const bool ok = saveFileReportingErrors(doc, t, nullptr);
            QVERIFY2(!ok, qPrintable("saved to " + t));
            QVERIFY2(r.saw("saveErrorBox"), qPrintable(t));
            QVERIFY(doc.isDirty());
            QCOMPARE(doc.filePath(), good);
            QCOMPARE(readAll(good), goodBytes);
            QVERIFY2(QFileInfo(dirTarget).isDir(), "save replaced a directory with a file");
        }
        QFile(roDir).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
        doc.undoStack()->setClean();
    }

    // Every factory preset: open, save, reopen, save again: byte-identical, and equal graphs.
    void e04_saveReloadSaveIsByteIdenticalForEveryPreset() {
        for (const QFileInfo& fi : QDir(kPresets).entryInfoList({"*.json"}, QDir::Files)) {
            Document a;
            QString error;
            QVERIFY2(a.load(fi.absoluteFilePath(), &error), qPrintable(error));
            const QString p1 = tmp.filePath("e04-1-" + fi.fileName()), p2 = tmp.filePath("e04-2-" + fi.fileName());
            QVERIFY(a.save(p1, &error));
            Document b;
            QVERIFY(b.load(p1, &error));
            QVERIFY2(b.graph() == a.graph(), qPrintable(fi.fileName()));
            QVERIFY(b.save(p2, &error));
            QVERIFY2(readAll(p1) == readAll(p2), qPrintable(fi.fileName()));
        }
    }

    // Ctrl+S on a factory preset goes to Save As (read-only); cancelling leaves it modified.
    // Saving into the factory folder through Save As is refused.
    void e05_saveOnAFactoryPresetAsksForANewPlaceAndCancelKeepsTheWork() {
        MainWindow w(noAutosave());
        QVERIFY(w.openFile(kCandle));
        Document* doc = w.document();
        doc->renameGraph("edited candle");
        const QByteArray factory = readAll(kCandle);
        QAction* save = actionByText(&w, "&Save");
        QVERIFY(save);
        {
            bool sawFileDialog = false;
            Responder r([&](QWidget* m) {
                if (qobject_cast<QFileDialog*>(m)) sawFileDialog = true;
                return answerFileDialog(m, QString());
            });
            save->trigger();
            QVERIFY(sawFileDialog);
        }
        QVERIFY(doc->isDirty());
        QCOMPARE(readAll(kCandle), factory);
        {
            Responder r([&](QWidget* m) {
                if (answerFileDialog(m, kPresets + "/mine.json")) return true;
                return clickBoxButton(m, QMessageBox::Ok);
            });
            save->trigger();
            QVERIFY2(r.saw("read-only"), qPrintable(r.log.join("\n")));
        }
        QVERIFY(!QFileInfo::exists(kPresets + "/mine.json"));
        QVERIFY(doc->isDirty());
        doc->undoStack()->setClean();
    }

    // Closing a modified window: Cancel keeps it open with the work; Save on an untitled graph
    // whose Save As is cancelled also keeps it open.
    void e06_closingAModifiedWindowNeverLosesWorkSilently() {
        MainWindow w(noAutosave());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Document* doc = w.document();
        buildScene(*doc);
        const std::string work = exact(doc);
        {
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Cancel); });
            QVERIFY(!w.close());
        }
        QVERIFY(w.isVisible());
        QCOMPARE(exact(doc), work);
        {
            Responder r([](QWidget* m) {
                if (clickBoxButton(m, QMessageBox::Save)) return true;
                return answerFileDialog(m, QString());
            });
            QVERIFY(!w.close());
            QVERIFY2(r.count() >= 2, qPrintable(r.log.join("\n")));
        }
        QCOMPARE(exact(doc), work);
        QVERIFY(doc->isDirty());
        // File > New and a presets-browser open ask too.
        {
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Cancel); });
            actionByText(&w, "&New")->trigger();
        }
        QCOMPARE(exact(doc), work);
        doc->undoStack()->setClean();
        QVERIFY(w.close());
    }

    // ============================ F. Autosave / recovery ====================================

    // Leaves a dead session in `root` with the given autosave and meta contents.
    static QString makeStaleSession(const QString& root, const QString& name, const QByteArray* graph,
                                    const QByteArray* meta) {
        const QString dir = QDir(root).filePath(name);
        QDir().mkpath(dir);
        if (graph) writeAll(dir + "/autosave.json", *graph);
        if (meta) writeAll(dir + "/autosave.meta.json", *meta);
        return dir;
    }

    // A crash left a truncated recovery copy. Starting the editor must not crash, must say
    // the copy is damaged, and must open the user's file as it is on disk.
    void f01_aTruncatedRecoveryCopyIsReportedAndTheUsersFileStillOpens() {
        const QString root = tmp.filePath("f01-recovery");
        QDir(root).removeRecursively();
        const QString user = tmp.filePath("f01 user.json");
        QFile::remove(user);
        QVERIFY(QFile::copy(kCandle, user));
        QFile(user).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
        const QByteArray full = readAll(kCandle);
        const QByteArray truncated = full.left(full.size() / 2);
        const QByteArray meta = "{\"originalPath\": \"" + user.toUtf8() + "\"}";
        const QString dir = makeStaleSession(root, "dead-1", &truncated, &meta);
        MainWindow::Options o;
        o.autosave = true;
        o.autosaveSeconds = 3600;
        o.recoveryRoot = root;
        MainWindow w(o);
        Responder r([](QWidget* m) {
            if (m->objectName() == "recoveryBox") {
                m->findChild<QPushButton*>("recoverButton")->click();
                return true;
            }
            return clickBoxButton(m, QMessageBox::Ok);
        });
        const bool recovered = w.startSession(user, true);
        QVERIFY(!recovered);
        QVERIFY2(r.saw("recoveryBox") && r.saw("Recovery failed"), qPrintable(r.log.join("\n")));
        QCOMPARE(w.document()->filePath(), user);
        QCOMPARE(exact(w.document()), nodes::graphToString(nodes::loadPresetFile(user.toStdString())));
        // The damaged copy is kept (it may be repaired by hand), not silently deleted.
        QVERIFY(QFileInfo::exists(dir + "/autosave.json"));
        w.autosave()->finishCleanly();
    }

    // Recovery copies with an empty file, a directory in its place, garbage metadata, no
    // metadata, and metadata naming a file that no longer exists.
    void f02_damagedRecoverySessionsNeverCrashTheStart() {
        const QString root = tmp.filePath("f02-recovery");
        QDir(root).removeRecursively();
        const QByteArray good = readAll(kCandle);
        const QByteArray empty;
        const QByteArray garbageMeta = "\x01\x02not json";
        const QByteArray arrayMeta = "[1,2,3]";
        const QByteArray goneMeta = "{\"originalPath\": \"/no/such/file.json\", \"savedAt\": \"yesterday\"}";
        makeStaleSession(root, "s-empty", &empty, nullptr);
        makeStaleSession(root, "s-garbage-meta", &good, &garbageMeta);
        makeStaleSession(root, "s-array-meta", &good, &arrayMeta);
        makeStaleSession(root, "s-gone-meta", &good, &goneMeta);
        makeStaleSession(root, "s-no-meta", &good, nullptr);
        QDir().mkpath(root + "/s-dir/autosave.json");  // a directory named like the copy
        writeAll(root + "/not-a-session", "a file in the root");
        MainWindow::Options o;
        o.autosave = true;
        o.autosaveSeconds = 3600;
        o.recoveryRoot = root;
        int offers = 0;
        for (int round = 0; round < 2; ++round) {
            MainWindow w(o);
            Responder r([&](QWidget* m) {
                if (m->objectName() == "recoveryBox") {
                    ++offers;
                    m->findChild<QPushButton*>("laterButton")->click();
                    return true;
                }
                return clickBoxButton(m, QMessageBox::Ok);
            });
            QVERIFY(!w.startSession(QString(), true));
            w.autosave()->finishCleanly();
        }
        QVERIFY(offers >= 4);
        // Now recover the one that names a vanished file: the graph comes back untitled-ish,
        // modified, and saving asks for a place (no crash on the missing original).
        MainWindow w(o);
        Responder r([&](QWidget* m) {
            if (m->objectName() == "recoveryBox") {
                auto* box = qobject_cast<QMessageBox*>(m);
                if (box->informativeText().contains("/no/such/file.json"))
                    m->findChild<QPushButton*>("recoverButton")->click();
                else
                    m->findChild<QPushButton*>("laterButton")->click();
                return true;
            }
            return clickBoxButton(m, QMessageBox::Ok);
        });
        QVERIFY(w.startSession(QString(), true));
        QVERIFY(w.document()->isDirty());
        QCOMPARE(w.document()->filePath(), QStringLiteral("/no/such/file.json"));
        w.document()->setForcedDirty(false);
        w.autosave()->finishCleanly();
    }

    // An autosave of a graph holding a non-finite value must be recoverable.
    // DEFECT (if it fails): the recovery copy is written with null for the value and the
    // recovery then fails to load it: the crash loses the work the autosave was meant to keep.
    void f03_theAutosaveOfAnyGraphTheDocumentAcceptsIsRecoverable() {
        const QString root = tmp.filePath("f03-recovery");
        QDir(root).removeRecursively();
        Document doc;
        buildScene(doc);
        doc.setParam(QString::fromStdString(doc.graph().nodes().front().id), "temperature",
                     nodes::ParamValue(std::numeric_limits<double>::infinity()));
        Autosave a(&doc, root);
        QVERIFY(a.saveNow());
        QString error;
        Document back;
        QVERIFY2(back.load(a.recoveryFile(), &error), qPrintable("recovery copy unreadable: " + error));
        a.finishCleanly();
    }

    // The recovery root is not writable (a file stands where the folder should be).
    void f04_anUnwritableRecoveryRootReportsAutosaveFailureWithoutCrashing() {
        const QString root = tmp.filePath("f04-root-is-a-file");
        writeAll(root, "file");
        Document doc;
        buildScene(doc);
        Autosave a(&doc, root);
        QSignalSpy failed(&a, &Autosave::autosaveFailed);
        QVERIFY(!a.saveNow());
        QCOMPARE(failed.size(), 1);
        a.finishCleanly();
        QVERIFY(QFileInfo(root).isFile());
    }

    // The autosave must follow the document to its new name after Save As, so a crash after
    // editing a saved-as file recovers into the right file.
    void f05_theRecoveryCopyNamesTheFileAfterSaveAs() {
        const QString root = tmp.filePath("f05-recovery");
        QDir(root).removeRecursively();
        Document doc;
        buildScene(doc);
        Autosave a(&doc, root);
        QVERIFY(a.saveNow());
        const QString path = tmp.filePath("f05 saved.json");
        QVERIFY(doc.save(path, nullptr));
        QVERIFY(!QFileInfo::exists(a.recoveryFile()));
        doc.renameGraph("after save as");
        QVERIFY(a.saveNow());
        QFile mf(a.sessionDir() + "/autosave.meta.json");
        QVERIFY(mf.open(QIODevice::ReadOnly));
        QVERIFY2(mf.readAll().contains(QFileInfo(path).fileName().toUtf8()), "meta does not name the saved-as file");
        a.finishCleanly();
    }

    // ============================ G. Simulation =============================================

    // Reset / Play / Step hammered through the real actions while frames arrive.
    void g01_hammeringPlayStepResetNeitherCrashesNorWedgesTheSimulation() {
        MainWindow w(noAutosave());
        QVERIFY(w.openFile(kCandle));
        w.pushSceneNow(true);
        QAction* play = actionByText(&w, "Play");
        QAction* step = actionByText(&w, "Step");
        QAction* reset = actionByText(&w, "Reset");
        QVERIFY(play && step && reset);
        for (int i = 0; i < 300; ++i) {
            switch (i % 5) {
            case 0: play->trigger(); break;
            case 1: step->trigger(); break;
            case 2: reset->trigger(); break;
            case 3: play->trigger(); play->trigger(); break;
            case 4: w.pushSceneNow(i % 2); break;
            }
            if (i % 10 == 0) QApplication::processEvents();
        }
        w.controller()->pause();
        QElapsedTimer t;
        t.start();
        QVERIFY2(w.controller()->runFramesBlocking(3, 60000), "the simulation no longer steps");
        qInfo("%lld ms", qlonglong(t.elapsed()));  // reported; a hang is ctest's timeout
        QVERIFY(w.close());
    }

    // Edits while the simulation plays: params, delete the solver (graph invalid), undo it,
    // paste, new graph, open another preset.
    void g02_editingTheGraphWhilePlaying() {
        MainWindow w(noAutosave());
        QVERIFY(w.openFile(kCandle));
        Document* doc = w.document();
        w.controller()->play();
        pump(100);
        std::string solver, emitter;
        for (const auto& n : doc->graph().nodes()) {
            if (n.type == "solver") solver = n.id;
            if (n.type == "emitter") emitter = n.id;
        }
        QVERIFY(!solver.empty() && !emitter.empty());
        for (int i = 0; i < 40; ++i) {
            doc->setParam(QString::fromStdString(emitter), "temperature", nodes::ParamValue(500.0 + 20 * i));
            if (i % 7 == 0) doc->setParam(QString::fromStdString(solver), "grid_resolution", nodes::ParamValue(8LL + i));
            if (i % 5 == 0) doc->removeNodes({QString::fromStdString(solver)});
            pump(5);
            if (i % 5 == 0) doc->undoStack()->undo();
            pump(5);
        }
        while (doc->undoStack()->canUndo()) {
            doc->undoStack()->undo();
            QApplication::processEvents();
        }
        // Order-insensitive here: the wire-order defect of undo is probed by a01-a04.
        QCOMPARE(testutil::canonical(doc->graph()), testutil::canonical(nodes::loadPresetFile(kCandle.toStdString())));
        doc->newGraph();
        pump(50);
        QVERIFY(w.openFile(kCampfire));
        pump(100);
        w.controller()->pause();
        pump(20);
        QVERIFY(w.controller()->runFramesBlocking(2, 60000));
        QVERIFY(w.close());
    }

    // Close (and destroy) the window while the simulation thread is running flat out.
    void g03_closingTheWindowWhileTheSimulationRuns() {
        for (int i = 0; i < 3; ++i) {
            auto w = std::make_unique<MainWindow>(noAutosave());
            w->show();
            QVERIFY(w->openFile(kCampfire));
            w->pushSceneNow(true);
            w->controller()->play();
            pump(150);
            QElapsedTimer t;
            t.start();
            QVERIFY(w->close());
            w.reset();
            qInfo("closing: %lld ms", qlonglong(t.elapsed()));  // reported; a hang is ctest's timeout
        }
    }

    // Switch presets in the presets browser while playing, with a modified graph: the unsaved
    // box comes up; Cancel keeps the work; Discard switches.
    void g04_switchingPresetsInTheBrowserMidSimulation() {
        MainWindow w(noAutosave());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.openFile(kCandle));
        w.controller()->play();
        auto* browser = w.findChild<PresetsBrowser*>();
        QVERIFY(browser);
        QListWidget* list = browser->list();
        // The list is rebuilt whenever a thumbnail is taken (after 120 frames of play), so look
        // items up by path each time rather than keeping pointers.
        QStringList paths;
        for (int i = 0; i < list->count(); ++i)
            if (!list->item(i)->data(Qt::UserRole + 1).toString().isEmpty()) paths << list->item(i)->data(Qt::UserRole + 1).toString();
        QVERIFY(paths.size() >= 3);
        auto itemFor = [&](const QString& path) -> QListWidgetItem* {
            for (int i = 0; i < list->count(); ++i)
                if (list->item(i)->data(Qt::UserRole + 1).toString() == path) return list->item(i);
            return nullptr;
        };
        Document* doc = w.document();
        doc->renameGraph("unsaved work");
        const std::string work = exact(doc);
        {
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Cancel); });
            Q_EMIT list->itemActivated(itemFor(paths[1]));
            QVERIFY(r.count() >= 1);
        }
        QCOMPARE(exact(doc), work);
        for (int round = 0; round < 2; ++round)
            for (const QString& path : paths) {
                Responder r([](QWidget* m) {
                    if (clickBoxButton(m, QMessageBox::Discard)) return true;
                    return clickBoxButton(m, QMessageBox::Ok);
                });
                QListWidgetItem* it = itemFor(path);
                QVERIFY(it);
                Q_EMIT list->itemActivated(it);
                QCOMPARE(doc->filePath(), path);
                doc->renameGraph("dirty again");
                pump(30);
            }
        w.controller()->pause();
        doc->undoStack()->setClean();
        QVERIFY(w.close());
    }

    // Parameters at the top of their declared ranges (the inspector allows them), then Step.
    // The simulation may refuse, but the editor must stay alive and responsive.
    void g05_extremeButDeclaredSolverSettingsDoNotTakeTheEditorDown() {
        MainWindow w(noAutosave());
        QVERIFY(w.openFile(kCandle));
        Document* doc = w.document();
        std::string solver;
        for (const auto& n : doc->graph().nodes())
            if (n.type == "solver") solver = n.id;
        const QString s = QString::fromStdString(solver);
        doc->setParam(s, "grid_resolution", nodes::ParamValue(512LL));
        doc->setParam(s, "max_vortons", nodes::ParamValue(4000000LL));
        doc->setParam(s, "max_tracers", nodes::ParamValue(50000000LL));
        doc->setParam(s, "time_step", nodes::ParamValue(1.0));
        doc->setParam(s, "max_substeps", nodes::ParamValue(256LL));
        doc->setParam(s, "substeps", nodes::ParamValue(64LL));
        const auto compiled = nodes::compile(doc->graph());
        if (!compiled.scene) {
            QString why;
            for (const auto& i : compiled.issues)
                if (i.severity == nodes::Severity::Error) why += QString::fromStdString(i.toString()) + "\n";
            QFAIL(qPrintable("the declared maxima do not compile:\n" + why));
        }
        QSignalSpy errors(w.controller(), &app::SimulationController::simulationError);
        w.pushSceneNow(true);
        QElapsedTimer t;
        t.start();
        const bool stepped = w.controller()->runFramesBlocking(1, 120000);
        qInfo("one step at the declared maxima: %s after %lld ms, %lld error(s)", stepped ? "done" : "refused",
              t.elapsed(), qlonglong(errors.size()));
        doc->undoStack()->setClean();
        QVERIFY(w.close());
    }

    // runFramesBlocking right after setScene on a fresh controller (what the flipbook export,
    // --screenshot and renderScreenshot do). A scene that takes a moment to build (a larger
    // grid) widens the window between the worker taking the pending scene and publishing
    // simulationExists.
    // DEFECT (if it fails): runFramesBlocking sees neither a pending scene nor a simulation in
    // that window and returns false at once ("The simulation failed during the warm-up").
    void g06_runFramesBlockingRightAfterSetSceneDoesNotFailSpuriously() {
        nodes::Graph g = nodes::loadPresetFile(kCampfire.toStdString());
        for (const auto& n : g.nodes())
            if (n.type == "solver") {
                g.setParam(n.id, "grid_resolution", nodes::ParamValue(128LL));
                g.setParam(n.id, "max_tracers", nodes::ParamValue(2000000LL));
            }
        const auto r = nodes::compile(g);
        QVERIFY(r.scene);
        int spurious = 0;
        QString detail;
        constexpr int kRuns = 20;
        for (int i = 0; i < kRuns; ++i) {
            app::SimulationController c;
            c.setScene(*r.scene, true);
            QThread::msleep(i % 3);  // let the worker pick the scene up (or not)
            QElapsedTimer t;
            t.start();
            const bool ok = c.runFramesBlocking(1, 120000);
            if (!ok) {
                ++spurious;
                detail += QStringLiteral(" run %1: false after %2 ms (hasSimulation later: ").arg(i).arg(t.elapsed());
                QThread::msleep(2000);
                detail += c.hasSimulation() ? "yes)" : "no)";
            }
        }
        QVERIFY2(spurious == 0, qPrintable(QStringLiteral("%1 of %2 runFramesBlocking calls failed:").arg(spurious).arg(kRuns) + detail));
    }

    // ============================ H. Bake / flipbook ========================================

    // While the flipbook renders, the progress dialog (with its Cancel) must be up and the main
    // window blocked (the export loop calls processEvents, so an unblocked window takes edits,
    // Play, Open, Close and a second export in the middle of the first).
    // DEFECT (if it fails): QProgressDialog only starts its show timer on a setValue(minimum);
    // the export's first setValue is 10, so the dialog never appears: no Cancel, no modality.
    void h03_theFlipbookProgressDialogShowsAndBlocksTheWindow() {
        MainWindow w(noAutosave());
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.openFile(kCandle));
        pump(200);
        if (!w.viewport()->context() || !w.viewport()->stats().glOk) QSKIP("no OpenGL 3.3 context (needs xvfb-run + xcb)");
        const QString target = tmp.filePath("h03.png");
        bool visible = false, modalUp = false;
        int polls = 0;
        Responder r([&](QWidget* m) {
            if (m->objectName() == "flipbookProgress") return true;  // the dialog under test: leave it up
            if (m->objectName() != "flipbookDialog") return false;
            m->findChild<QLineEdit*>("flipbookFile")->setText(target);
            m->findChild<QSpinBox*>("flipbookWarmup")->setValue(3000);
            m->findChild<QSpinBox*>("flipbookRows")->setValue(1);
            m->findChild<QSpinBox*>("flipbookColumns")->setValue(1);
            m->findChild<QDialogButtonBox*>("flipbookButtons")->button(QDialogButtonBox::Ok)->click();
            return true;
        });
        QElapsedTimer clock;
        QTimer probe;
        QObject::connect(&probe, &QTimer::timeout, [&] {
            auto* pd = w.findChild<QProgressDialog*>("flipbookProgress");
            if (!pd) return;
            if (!clock.isValid()) clock.start();
            ++polls;
            visible = visible || pd->isVisible();
            modalUp = modalUp || QApplication::activeModalWidget() == pd;
            if (clock.elapsed() > 2500) pd->cancel();  // end it either way
        });
        probe.start(20);
        w.findChild<QAction*>("flipbookAction")->trigger();
        QVERIFY(polls > 0);
        QVERIFY2(visible && modalUp,
                 qPrintable(QStringLiteral("during %1 ms of rendering the progress dialog was %2visible and %3the "
                                           "active modal widget")
                                .arg(clock.elapsed()).arg(visible ? "" : "never ").arg(modalUp ? "" : "never ")));
        QVERIFY(!QFileInfo::exists(target));
        QVERIFY(w.close());
    }


    // Bake into a folder that cannot be created (a file is in the way), and cancel another.
    void h01_bakeIntoAnImpossibleFolderFailsCleanly() {
#ifndef PYROGRAPH_HAVE_BAKE
        QSKIP("no bake library");
#else
        MainWindow w(noAutosave());
        w.show();
        QVERIFY(w.openFile(kCandle));
        const QString blocker = tmp.filePath("h01-file");
        writeAll(blocker, "x");
        QString result;
        Responder r([&](QWidget* m) {
            if (m->objectName() == "bakeDialog") {
                auto* dir = m->findChild<QLineEdit*>("bakeFolder");
                dir->setText(blocker + "/sub");
                m->findChild<QSpinBox*>("bakeLastFrame")->setValue(2);
                m->findChild<QSpinBox*>("bakeFirstFrame")->setValue(1);
                m->findChild<QDialogButtonBox*>("bakeButtons")->button(QDialogButtonBox::Ok)->click();
                return true;
            }
            if (m->objectName() == "bakeResult") {
                result = qobject_cast<QMessageBox*>(m)->windowTitle() + ": " + qobject_cast<QMessageBox*>(m)->text();
                qobject_cast<QMessageBox*>(m)->accept();
                return true;
            }
            return false;
        });
        w.findChild<QAction*>("bakeAction")->trigger();
        QVERIFY2(result.contains("failed", Qt::CaseInsensitive), qPrintable(result + "\n" + r.log.join("\n")));
        QVERIFY(QFileInfo(blocker).isFile());
        // Last frame before the first: refused with a box, nothing baked.
        r.setHandler([&](QWidget* m) {
            if (m->objectName() == "bakeDialog") {
                m->findChild<QLineEdit*>("bakeFolder")->setText(tmp.filePath("h01-never"));
                m->findChild<QSpinBox*>("bakeFirstFrame")->setValue(50);
                m->findChild<QSpinBox*>("bakeLastFrame")->setValue(10);
                m->findChild<QDialogButtonBox*>("bakeButtons")->button(QDialogButtonBox::Ok)->click();
                return true;
            }
            return clickBoxButton(m, QMessageBox::Ok);
        });
        w.findChild<QAction*>("bakeAction")->trigger();
        QVERIFY(!QFileInfo::exists(tmp.filePath("h01-never")));
        QVERIFY(w.close());
#endif
    }

    void h02_flipbookWithBadPathsAndCancel() {
        MainWindow w(noAutosave());
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.openFile(kCandle));
        pump(200);
        QAction* flip = w.findChild<QAction*>("flipbookAction");
        QVERIFY(flip);
        if (!w.viewport()->context() || !w.viewport()->stats().glOk) {
            // Without GL the action must explain itself, not crash.
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Ok); });
            flip->trigger();
            QVERIFY(r.count() >= 1);
            QSKIP("no OpenGL 3.3 context here (run under xvfb-run with QT_QPA_PLATFORM=xcb for the rest)");
        }
        auto fill = [&](QWidget* m, const QString& path, int cell) {
            m->findChild<QLineEdit*>("flipbookFile")->setText(path);
            m->findChild<QSpinBox*>("flipbookRows")->setValue(2);
            m->findChild<QSpinBox*>("flipbookColumns")->setValue(2);
            m->findChild<QSpinBox*>("flipbookCellSize")->setValue(cell);
            m->findChild<QSpinBox*>("flipbookFramesPerCell")->setValue(1);
            m->findChild<QSpinBox*>("flipbookWarmup")->setValue(2);
            m->findChild<QDialogButtonBox*>("flipbookButtons")->button(QDialogButtonBox::Ok)->click();
        };
        const QString dirAsFile = tmp.filePath("h02-dir.png");
        QDir().mkpath(dirAsFile);
        for (const QString& bad : {tmp.filePath("no/such/dir/sheet.png"), dirAsFile, QString("/proc/sheet.png"), QString("   ")}) {
            Responder r([&](QWidget* m) {
                if (m->objectName() == "flipbookDialog") {
                    fill(m, bad, 32);
                    return true;
                }
                return clickBoxButton(m, QMessageBox::Ok);
            });
            flip->trigger();
            QVERIFY2(r.count() >= 2, qPrintable(bad + ": " + r.log.join("\n")));  // the dialog and an error box
            QVERIFY(QFileInfo(dirAsFile).isDir());
        }
        // Cancel in the middle of the rendering: nothing is written.
        const QString target = tmp.filePath("h02-cancelled.png");
        {
            Responder r([&](QWidget* m) {
                if (m->objectName() == "flipbookDialog") {
                    m->findChild<QLineEdit*>("flipbookFile")->setText(target);
                    m->findChild<QSpinBox*>("flipbookWarmup")->setValue(10000);
                    m->findChild<QDialogButtonBox*>("flipbookButtons")->button(QDialogButtonBox::Ok)->click();
                    return true;
                }
                return false;
            });
            int cancels = 0;
            QTimer cancel;
            QObject::connect(&cancel, &QTimer::timeout, [&] {
                auto* pd = w.findChild<QProgressDialog*>("flipbookProgress");
                if (!pd || pd->value() < 20 || cancels) return;
                qInfo("progress dialog: visible %d, value %d", pd->isVisible(), pd->value());
                ++cancels;
                // The artist's path: the dialog's Cancel button.
                for (QPushButton* b : pd->findChildren<QPushButton*>())
                    if (b->text().contains("Cancel")) b->click();
                if (!pd->wasCanceled()) pd->cancel();
            });
            cancel.start(50);
            QElapsedTimer t;
            t.start();
            flip->trigger();
            qInfo("flipbook with cancel: %lld ms, %d cancel(s) sent, status '%s'", t.elapsed(), cancels,
                  qPrintable(w.statusBar()->currentMessage()));
        }
        QVERIFY2(!QFileInfo::exists(target), qPrintable("written despite Cancel; status: " + w.statusBar()->currentMessage()));
        QVERIFY(w.close());
    }

    // ============================ I. Timeline and frame cache ================================
    // The timeline under the viewport (Timeline, FrameCache): scrubbing, stepping and replaying
    // the preview's cached frames while the artist keeps working. Whatever happens, the frame
    // label, the Play action, the slider and the viewport's snapshot must agree with what the
    // timeline says it shows (iDisagreement).

private:
    static QAction* iAction(MainWindow& w, const char* name) { return w.findChild<QAction*>(QLatin1String(name)); }
    static QString iLabel(MainWindow& w) { return w.findChild<QWidget*>("frameLabel")->property("text").toString(); }
    static QString iEmitter(MainWindow& w) {
        for (const auto& n : w.document()->graph().nodes())
            if (n.type == "emitter") return QString::fromStdString(n.id);
        return {};
    }

    // Opens `preset` and simulates `frames` frames, paused, until the timeline shows the last.
    static bool iRunTo(MainWindow& w, const QString& preset, int frames) {
        if (!w.openFile(preset)) return false;
        w.pushSceneNow(true);
        if (!w.controller()->runFramesBlocking(frames)) return false;
        return QTest::qWaitFor([&] {
            return w.timeline()->shownFrame() == std::uint64_t(frames) && w.viewport()->snapshot() == w.controller()->latest();
        }, 30000);
    }

    // Simulates the open scene 20 frames at a time until the cache holds `bytes` or 1,500 frames
    // have run; the frames run, or -1 when a run failed.
    static int iRunUntilCached(MainWindow& w, std::size_t bytes) {
        int frames = 0;
        while (w.controller()->cache().range().bytes < bytes && frames < 1500) {
            if (!w.controller()->runFramesBlocking(20)) return -1;
            frames += 20;
        }
        return frames;
    }

    // Pumps events until no frame has been published for `quietMs` (at most a minute).
    static void iSettle(MainWindow& w, int quietMs = 300) {
        auto latest = w.controller()->latest();
        QElapsedTimer quiet, total;
        quiet.start();
        total.start();
        while (total.elapsed() < 60000) {
            pump(20);
            auto now = w.controller()->latest();
            if (now != latest) {
                latest = now;
                quiet.restart();
            } else if (quiet.elapsed() >= quietMs) {
                break;
            }
        }
        QApplication::processEvents();
    }

    // Empty when the label, the Play action, the slider and the viewport agree with the timeline.
    // While the live simulation plays, frames keep arriving: only what cannot race is checked.
    static QString iDisagreement(MainWindow& w) {
        Timeline* t = w.timeline();
        app::SimulationController* c = w.controller();
        QStringList bad;
        const bool live = c->isPlaying();
        const app::FrameCache::Range r = c->cache().range();
        const std::uint64_t shown = t->shownFrame();
        const bool scrubbed = t->isScrubbed();
        const QString label = iLabel(w);
        const QString want = scrubbed ? QStringLiteral("Frame %1 (cached)").arg(shown) : QStringLiteral("Frame %1").arg(shown);
        if (!live && label != want) bad << QStringLiteral("the label says '%1', the timeline '%2'").arg(label, want);
        QSlider* s = t->slider();
        if (!live && !r.empty && (s->minimum() != int(r.first) || s->maximum() != int(r.last)))
            bad << QStringLiteral("slider range %1-%2, cache %3-%4").arg(s->minimum()).arg(s->maximum()).arg(r.first).arg(r.last);
        if (!live && !r.empty && s->value() != int(shown))
            bad << QStringLiteral("slider at %1, timeline shows %2").arg(s->value()).arg(shown);
        const auto snap = w.viewport()->snapshot();
        const QString drawn = snap ? QString::number(snap->frame) : QStringLiteral("nothing");
        if (scrubbed) {
            const auto cached = c->cache().at(shown);
            if (!cached) bad << QStringLiteral("scrubbed to frame %1, which is not in the cache (%2-%3); the viewport draws %4")
                                    .arg(shown).arg(r.first).arg(r.last).arg(drawn);
            else if (snap != cached) bad << QStringLiteral("scrubbed to %1 but the viewport draws %2 (not the cached snapshot)").arg(shown).arg(drawn);
            if (!r.empty && shown >= r.last) bad << QStringLiteral("scrubbed at %1, not before the newest %2").arg(shown).arg(r.last);
            if (live) bad << "the live simulation plays while a cached frame is shown";
        } else if (!live) {
            const auto latest = c->latest();
            if (snap != latest) bad << QStringLiteral("live, but the viewport draws %1 and the latest is %2").arg(drawn).arg(latest ? latest->frame : 0);
            if (latest && shown != latest->frame) bad << QStringLiteral("live at %1, the latest frame is %2").arg(shown).arg(latest->frame);
            if (!r.empty && latest && (r.last != latest->frame || c->cache().at(r.last) != latest))
                bad << "the newest cached frame is not the latest";
        }
        QAction* play = iAction(w, "playAction");
        const bool playing = t->isPlaying();
        if (play->isChecked() != playing)
            bad << QStringLiteral("Play is %1checked while the timeline is %2playing").arg(play->isChecked() ? "" : "un", playing ? "" : "not ");
        if (play->text() != (playing ? QStringLiteral("Pause") : QStringLiteral("Play")))
            bad << QStringLiteral("Play reads '%1' while %2playing").arg(play->text(), playing ? "" : "not ");
        return bad.join("; ");
    }
#define I_AGREE(w) do { const QString why_ = iDisagreement(w); QVERIFY2(why_.isEmpty(), qPrintable(why_)); } while (0)

    // Simulation > Cache Budget… answered with `mb` (clamped by the dialog to its range).
    static int iBudgetDialog(MainWindow& w, int mb) {
        Responder r([mb](QWidget* m) {
            auto* d = qobject_cast<QInputDialog*>(m);
            if (!d) return false;
            d->setIntValue(std::max(mb, d->intMinimum()));
            d->accept();
            return true;
        });
        iAction(w, "cacheBudgetAction")->trigger();
        return r.count();
    }

    // Puts the Cache Budget setting back to the default when it goes (a failed probe included).
    struct IBudgetRestorer {
        MainWindow& w;
        ~IBudgetRestorer() { iBudgetDialog(w, int(app::FrameCache::kDefaultBudgetBytes >> 20)); }
    };

    // Plays the cache from `from` and waits until the timeline has shown `atLeast`.
    static bool iPlayCacheFrom(MainWindow& w, std::uint64_t from, std::uint64_t atLeast) {
        w.timeline()->showFrame(from);
        if (!w.timeline()->isScrubbed()) return false;
        iAction(w, "playAction")->trigger();
        return QTest::qWaitFor([&] { return w.timeline()->shownFrame() >= atLeast; }, 30000) && w.timeline()->isScrubbed();
    }

    // Runs this very probe in a child process (PYRO_PROBE_I_CHILD set): a crash fails the probe
    // instead of taking the suite down. Returns true in the child (run the body), false in the
    // parent after checking the child's verdict.
    static bool iInChild(const char* probe) {
        if (qEnvironmentVariableIsSet("PYRO_PROBE_I_CHILD")) return true;
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("PYRO_PROBE_I_CHILD", "1");
        p.setProcessEnvironment(env);
        p.setProcessChannelMode(QProcess::MergedChannels);
        p.start(QCoreApplication::applicationFilePath(), {QString::fromLatin1(probe)});
        const bool finished = p.waitForStarted() && p.waitForFinished(240000);
        if (!finished) p.kill();
        p.waitForFinished(5000);
        const QString out = QString::fromLocal8Bit(p.readAll()).right(2500);
        if (!finished) qWarning("child HUNG:\n%s", qPrintable(out));
        else if (p.exitStatus() == QProcess::CrashExit) qWarning("child CRASHED:\n%s", qPrintable(out));
        else if (p.exitCode() != 0) qWarning("child failed (%d):\n%s", p.exitCode(), qPrintable(out));
        [&] { QVERIFY2(finished && p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0, "the child failed, see above"); }();
        return false;
    }

private Q_SLOTS:
    // Scrubbing with the slider's keys while the fire plays live: the simulation pauses, the
    // frames still in flight only grow the cache, and view, label, slider and Play agree.
    void i01_scrubbingWhileTheFirePlaysLiveAgrees() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 10));
        iAction(w, "playAction")->trigger();
        QVERIFY(w.timeline()->isPlaying());
        QCOMPARE(iAction(w, "playAction")->text(), QStringLiteral("Pause"));
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->frame() >= 16, 60000);
        QSlider* s = w.timeline()->slider();
        QTest::keyClick(s, Qt::Key_Home);
        for (int i = 0; i < 3; ++i) QTest::keyClick(s, Qt::Key_Right);
        QVERIFY(w.timeline()->isScrubbed());
        QVERIFY(!w.controller()->isPlaying());
        const std::uint64_t shown = w.timeline()->shownFrame();
        QCOMPARE(shown, w.controller()->cache().range().first + 3);
        iSettle(w);
        QVERIFY(w.timeline()->isScrubbed());
        QCOMPARE(w.timeline()->shownFrame(), shown);
        I_AGREE(w);
        // Scrub again, with the fire playing from a cached frame's "live" end.
        QTest::keyClick(s, Qt::Key_End);
        QVERIFY(!w.timeline()->isScrubbed());
        iAction(w, "playAction")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(w.timeline()->shownFrame() >= shown + 20, 60000);
        QTest::keyClick(s, Qt::Key_PageDown);
        iSettle(w);
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // Arrow keys on the slider while the cache plays: playback stops on the frame they land on.
    void i02_keysOnTheSliderDuringCachePlaybackStopItWhereTheyLand() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 40));
        QVERIFY(iPlayCacheFrom(w, 2, 6));
        QVERIFY(iAction(w, "playAction")->isChecked());
        QTest::keyClick(w.timeline()->slider(), Qt::Key_Left);
        QVERIFY(!w.timeline()->isPlaying());
        QVERIFY(w.timeline()->isScrubbed());
        const std::uint64_t shown = w.timeline()->shownFrame();
        I_AGREE(w);
        pump(400);
        QCOMPARE(w.timeline()->shownFrame(), shown);
        QCOMPARE(w.controller()->frame(), std::uint64_t(40));  // nothing simulated
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // Dragging the handle during cache playback (what QSlider does for a mouse drag): every
    // position shows that frame, playback stops, and nothing is simulated.
    void i03_draggingTheSliderDuringCachePlayback() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 40));
        QVERIFY(iPlayCacheFrom(w, 2, 5));
        QSlider* s = w.timeline()->slider();
        s->setSliderDown(true);
        for (int v : {20, 7, 33, 3, 39, 40, 12}) {
            s->setSliderPosition(v);
            pump(30);
            QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(v));
            QVERIFY(!w.timeline()->isPlaying());
            I_AGREE(w);
        }
        s->setSliderDown(false);
        pump(300);
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(12));
        QCOMPARE(w.controller()->frame(), std::uint64_t(40));
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // Grabbing the handle during cache playback, before the mouse moves.
    // DEFECT (if it fails): only valueChanged stops the cache's playback, so while the artist
    // holds the handle the frames keep advancing and the handle runs away from under the mouse
    // (Timeline: nothing listens to QSlider::sliderPressed).
    void i04_grabbingTheHandleDuringCachePlaybackHoldsTheFrame() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 60));
        QVERIFY(iPlayCacheFrom(w, 2, 4));
        QSlider* s = w.timeline()->slider();
        s->setSliderDown(true);  // mouse press on the handle
        const std::uint64_t grabbed = w.timeline()->shownFrame();
        pump(300);
        const std::uint64_t held = w.timeline()->shownFrame();
        s->setSliderDown(false);
        w.timeline()->pause();
        QVERIFY2(held == grabbed, qPrintable(QStringLiteral("grabbed at %1, after 300 ms of holding the handle still the "
                                                            "timeline shows %2").arg(grabbed).arg(held)));
        QVERIFY(w.close());
    }

    // Live tuning (a parameter that does not restart) while scrubbed: the newest frame is
    // published again, the view goes back to it, the history stays, nothing is stepped.
    void i05_liveTuningWhileScrubbed() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 20));
        w.timeline()->showFrame(5);
        const auto before = w.controller()->latest();
        QVERIFY(w.document()->setParam(iEmitter(w), "temperature", nodes::ParamValue(1234.0)));
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->latest() != before, 30000);
        iSettle(w);
        qInfo("after the edit: scrubbed %d, shown %llu, cache %llu-%llu", w.timeline()->isScrubbed(),
              qulonglong(w.timeline()->shownFrame()), qulonglong(w.controller()->cache().range().first),
              qulonglong(w.controller()->cache().range().last));
        I_AGREE(w);
        QCOMPARE(w.controller()->frame(), std::uint64_t(20));
        QCOMPARE(w.controller()->cache().range().first, std::uint64_t(0));
        QVERIFY(!w.timeline()->isPlaying());
        w.document()->undoStack()->setClean();
        QVERIFY(w.close());
    }

    // Live tuning while the cache plays.
    void i06_liveTuningDuringCachePlayback() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 60));
        QVERIFY(iPlayCacheFrom(w, 2, 5));
        const auto before = w.controller()->latest();
        QVERIFY(w.document()->setParam(iEmitter(w), "temperature", nodes::ParamValue(1234.0)));
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->latest() != before, 30000);
        pump(100);
        qInfo("after the edit: scrubbed %d, playing %d (live %d), shown %llu", w.timeline()->isScrubbed(),
              w.timeline()->isPlaying(), w.controller()->isPlaying(), qulonglong(w.timeline()->shownFrame()));
        I_AGREE(w);
        w.timeline()->pause();
        iSettle(w);
        I_AGREE(w);
        w.document()->undoStack()->setClean();
        QVERIFY(w.close());
    }

    // Undo and redo (a live parameter, then a structural edit) while scrubbed.
    void i07_undoRedoWhileScrubbed() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 5));
        QVERIFY(w.document()->setParam(iEmitter(w), "temperature", nodes::ParamValue(1111.0)));
        iSettle(w);
        QVERIFY(w.controller()->runFramesBlocking(15));
        iSettle(w);
        QUndoStack* undo = w.document()->undoStack();
        for (int round = 0; round < 2; ++round) {
            w.timeline()->showFrame(4 + round);
            QVERIFY(w.timeline()->isScrubbed());
            undo->undo();
            iSettle(w);
            I_AGREE(w);
            w.timeline()->showFrame(3);
            undo->redo();
            iSettle(w);
            I_AGREE(w);
        }
        // A structural edit (removing a render layer), undone while scrubbed.
        std::string layer;
        for (const auto& n : w.document()->graph().nodes())
            if (n.type == "render_layer") layer = n.id;
        QVERIFY(!layer.empty());
        QVERIFY(w.controller()->runFramesBlocking(10));
        iSettle(w);
        w.timeline()->showFrame(2);
        w.document()->removeNodes({QString::fromStdString(layer)});
        iSettle(w);
        I_AGREE(w);
        QVERIFY(w.controller()->runFramesBlocking(6));
        iSettle(w);
        w.timeline()->showFrame(1);
        undo->undo();
        iSettle(w);
        I_AGREE(w);
        undo->setClean();
        QVERIFY(w.close());
    }

    // Reset during cache playback: a new run from frame 0, shown live; everything agrees.
    void i08_resetDuringCachePlayback() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 40));
        QVERIFY(iPlayCacheFrom(w, 2, 5));
        iAction(w, "resetAction")->trigger();
        iSettle(w);
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(0));
        QVERIFY(!w.timeline()->isScrubbed());
        QCOMPARE(w.controller()->cache().range().last, std::uint64_t(0));
        I_AGREE(w);
        // And Reset while the cache plays, twice in a row without events in between.
        QVERIFY(w.controller()->runFramesBlocking(20));
        iSettle(w);
        QVERIFY(iPlayCacheFrom(w, 1, 3));
        iAction(w, "resetAction")->trigger();
        iAction(w, "resetAction")->trigger();
        iSettle(w);
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // Another preset opened, and File > New, while scrubbed (and while the cache plays).
    void i09_openingAnotherPresetOrNewWhileScrubbed() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 15));
        w.timeline()->showFrame(3);
        QVERIFY(w.openFile(kCandle));
        iSettle(w);
        QVERIFY(!w.timeline()->isScrubbed());
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(0));
        QCOMPARE(w.controller()->cache().range().last, std::uint64_t(0));
        I_AGREE(w);
        QVERIFY(w.controller()->runFramesBlocking(30));
        iSettle(w);
        QVERIFY(iPlayCacheFrom(w, 1, 3));
        QVERIFY(w.openFile(kCampfire));
        iSettle(w);
        I_AGREE(w);
        QCOMPARE(w.controller()->cache().range().last, std::uint64_t(0));
        QVERIFY(w.controller()->runFramesBlocking(10));
        iSettle(w);
        w.timeline()->showFrame(2);
        QAction* newAct = actionByText(&w, "&New");
        QVERIFY(newAct);
        newAct->trigger();
        iSettle(w);
        qInfo("after File > New: %zu nodes, scrubbed %d at %llu, cache %llu-%llu", w.document()->graph().nodes().size(),
              w.timeline()->isScrubbed(), qulonglong(w.timeline()->shownFrame()),
              qulonglong(w.controller()->cache().range().first), qulonglong(w.controller()->cache().range().last));
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // View > Debug: Velocity Slice while scrubbed. The controller publishes the current (newest)
    // frame again with its velocity grid; that is not a new frame of the run.
    // DEFECT (if it fails): Timeline::liveFrameArrived takes the republished newest frame for a
    // live edit and drops the scrub: switching a debug view jumps the timeline to the newest frame.
    void i10_velocitySliceWhileScrubbedKeepsTheScrub() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 20));
        w.timeline()->showFrame(5);
        const auto before = w.controller()->latest();
        QAction* slice = actionByText(&w, "Debug: Velocity Slice");
        QVERIFY(slice);
        slice->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->latest() != before, 30000);
        iSettle(w);
        QCOMPARE(w.controller()->frame(), std::uint64_t(20));
        I_AGREE(w);
        QVERIFY2(w.timeline()->isScrubbed() && w.timeline()->shownFrame() == 5,
                 qPrintable(QStringLiteral("after switching to the velocity slice the timeline shows frame %1 (%2)")
                                .arg(w.timeline()->shownFrame()).arg(w.timeline()->isScrubbed() ? "cached" : "live")));
        QVERIFY(w.close());
    }

    // The same during cache playback: it should go on playing the cache.
    // DEFECT (if it fails): as i10; the republished frame stops the cache's playback and jumps live.
    void i11_velocitySliceDuringCachePlaybackKeepsPlaying() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 90));
        QVERIFY(iPlayCacheFrom(w, 2, 4));
        const auto before = w.controller()->latest();
        actionByText(&w, "Debug: Velocity Slice")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->latest() != before, 30000);
        pump(50);
        const bool stillPlaying = w.timeline()->isPlaying() && w.timeline()->isScrubbed();
        const QString state = QStringLiteral("playing %1, scrubbed %2, shown %3").arg(w.timeline()->isPlaying())
                                  .arg(w.timeline()->isScrubbed()).arg(w.timeline()->shownFrame());
        I_AGREE(w);
        w.timeline()->pause();
        QVERIFY2(stillPlaying, qPrintable("after switching to the velocity slice mid-playback: " + state));
        QVERIFY(w.close());
    }

    // Simulation > Cache Budget… lowered (to its 64 MB minimum) below the frame shown while
    // scrubbed: the cache drops the oldest frames at once.
    // DEFECT (if it fails): the budget action never tells the timeline: the slider keeps the old
    // range, the label the old numbers, and the timeline stays on a frame the cache has dropped
    // (MainWindow::buildMenus, cacheBudgetAction; Timeline has no way to be told).
    void i12_lowerTheBudgetBelowTheShownFrameWhileScrubbed() {
        MainWindow w(noAutosave());
        IBudgetRestorer restore{w};
        iBudgetDialog(w, int(app::FrameCache::kDefaultBudgetBytes >> 20));  // whatever an earlier run left
        QVERIFY(w.openFile(kCampfire));
        w.pushSceneNow(true);
        // Enough frames to pass 64 MB (the dialog's minimum) by a good margin.
        const int frames = iRunUntilCached(w, std::size_t(96) << 20);
        QVERIFY(frames >= 0);
        iSettle(w);
        const app::FrameCache::Range full = w.controller()->cache().range();
        qInfo("%d frames, %.1f MB cached, %.2f MB a frame", frames, double(full.bytes) / 1048576.0,
              double(full.bytes) / 1048576.0 / double(full.last - full.first + 1));
        if (full.bytes < (std::size_t(96) << 20)) QSKIP("frames too small to pass the budget's minimum");
        w.timeline()->showFrame(full.first + 2);
        QVERIFY(w.timeline()->isScrubbed());
        const std::uint64_t shown = w.timeline()->shownFrame();
        QVERIFY(iBudgetDialog(w, 64) >= 1);
        pump(100);
        const app::FrameCache::Range r = w.controller()->cache().range();
        QCOMPARE(w.controller()->cache().budget(), std::size_t(64) << 20);
        QVERIFY(r.bytes <= w.controller()->cache().budget());
        QVERIFY(r.first > shown);  // the shown frame was dropped
        I_AGREE(w);
        // Stepping from there walks the remaining cache.
        iAction(w, "stepBackAction")->trigger();
        I_AGREE(w);
        iAction(w, "stepAction")->trigger();
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // The budget down to its minimum (via the dialog) while the cache plays: playback goes on
    // through what is left, then live, and the cache stays within the budget.
    void i13_budgetToItsMinimumDuringCachePlayback() {
        MainWindow w(noAutosave());
        IBudgetRestorer restore{w};
        iBudgetDialog(w, int(app::FrameCache::kDefaultBudgetBytes >> 20));  // whatever an earlier run left
        QVERIFY(w.openFile(kCampfire));
        w.pushSceneNow(true);
        QVERIFY(iRunUntilCached(w, std::size_t(96) << 20) >= 0);
        iSettle(w);
        if (w.controller()->cache().range().bytes < (std::size_t(96) << 20)) QSKIP("frames too small");
        QVERIFY(iPlayCacheFrom(w, w.controller()->cache().range().first + 1, w.controller()->cache().range().first + 3));
        QVERIFY(iBudgetDialog(w, 0) >= 1);  // the dialog's minimum
        QCOMPARE(w.controller()->cache().budget(), std::size_t(64) << 20);
        // Not asserted in time: wait until the playback has run into the live simulation.
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->isPlaying() || !w.timeline()->isPlaying(), 120000);
        const app::FrameCache::Range c = w.controller()->cache().range();
        QVERIFY(c.bytes <= w.controller()->cache().budget() || c.first == c.last);
        I_AGREE(w);
        w.timeline()->pause();
        iSettle(w);
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // A step in flight (Step at the newest frame) while the artist jumps to the first cached
    // frame of a full cache: the stepped frame arrives, the cache drops its oldest frame, which
    // is the one on screen.
    // DEFECT (if it fails): Timeline::liveFrameArrived keeps the scrub on a frame the cache has
    // dropped (cache().at(shown_) is null, so the viewport keeps the live frame its own handler
    // took) while the label says "Frame N (cached)" and the slider cannot show N.
    void i14_aStepInFlightEvictingTheShownFrame() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 12));
        const std::size_t one = app::FrameCache::bytesOf(*w.controller()->latest());
        w.controller()->cache().setBudget(one * 4 + one / 2);
        QVERIFY(w.controller()->runFramesBlocking(4));
        iSettle(w);
        QStringList failures;
        for (int round = 0; round < 6; ++round) {
            iAction(w, "stepAction")->trigger();  // at the newest: simulates one more
            QTest::keyClick(w.timeline()->slider(), Qt::Key_Home);
            iSettle(w);
            const QString why = iDisagreement(w);
            if (!why.isEmpty()) failures << QStringLiteral("round %1: %2").arg(round).arg(why);
            QTest::keyClick(w.timeline()->slider(), Qt::Key_End);
        }
        QVERIFY2(failures.isEmpty(), qPrintable(failures.join("\n")));
        QVERIFY(w.close());
    }

    // Step hammered at the newest frame: every step is simulated and shown, live.
    void i15_stepHammeredAtTheNewestFrame() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 5));
        for (int i = 0; i < 25; ++i) iAction(w, "stepAction")->trigger();
        iSettle(w, 600);
        QCOMPARE(w.controller()->frame(), std::uint64_t(30));
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(30));
        QCOMPARE(w.controller()->cache().range().first, std::uint64_t(0));
        I_AGREE(w);
        // And with Step pressed faster than the GUI takes the frames (the GUI busy meanwhile).
        for (int i = 0; i < 10; ++i) iAction(w, "stepAction")->trigger();
        QThread::msleep(500);
        iSettle(w, 600);
        QCOMPARE(w.controller()->frame(), std::uint64_t(40));
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // Step Back while hammered steps are still queued: Step Back shows a cached frame and
    // pauses; the simulation should not go on stepping behind the scrub.
    // DEFECT (if it fails): Timeline::stepBack (pause) leaves the controller's queued step
    // requests in place: the worker keeps simulating while a cached frame is shown, and when two
    // of those frames reach the GUI together the newer is not "latest + 1" in
    // Timeline::liveFrameArrived, which drops the scrub and jumps to the live frame.
    void i16_stepBackWhileStepsAreStillQueued() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 5));
        for (int i = 0; i < 25; ++i) iAction(w, "stepAction")->trigger();
        iAction(w, "stepBackAction")->trigger();
        const std::uint64_t atStepBack = w.controller()->frame();
        const bool scrubbedAtOnce = w.timeline()->isScrubbed();
        QThread::msleep(400);  // the GUI busy for a moment (a big repaint, a slow edit)
        iSettle(w, 600);
        const std::uint64_t after = w.controller()->frame();
        const QString state = QStringLiteral("Step Back at simulated frame %1 (scrubbed %2); afterwards frame %3 was "
                                             "simulated and the timeline shows %4 (%5)")
                                  .arg(atStepBack).arg(scrubbedAtOnce).arg(after).arg(w.timeline()->shownFrame())
                                  .arg(w.timeline()->isScrubbed() ? "cached" : "live");
        I_AGREE(w);
        QVERIFY2(w.timeline()->isScrubbed(), qPrintable(state));
        QVERIFY2(after <= atStepBack + 1, qPrintable(state));
        QVERIFY(w.close());
    }

    // Step Back at the first cached frame (also with the first frames dropped by the budget)
    // stays there without simulating; Step from there walks forward.
    void i17_stepBackAtTheFirstCachedFrame() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 10));
        w.timeline()->showFrame(0);
        for (int i = 0; i < 10; ++i) iAction(w, "stepBackAction")->trigger();
        QCOMPARE(w.timeline()->shownFrame(), std::uint64_t(0));
        QVERIFY(w.timeline()->isScrubbed());
        I_AGREE(w);
        const std::size_t one = app::FrameCache::bytesOf(*w.controller()->latest());
        w.controller()->cache().setBudget(one * 3 + one / 2);
        w.timeline()->showFrame(0);  // clamped to the first frame left
        QCOMPARE(w.timeline()->shownFrame(), w.controller()->cache().range().first);
        for (int i = 0; i < 5; ++i) iAction(w, "stepBackAction")->trigger();
        QCOMPARE(w.timeline()->shownFrame(), w.controller()->cache().range().first);
        I_AGREE(w);
        const std::uint64_t firstLeft = w.controller()->cache().range().first;
        for (int i = 0; i < 5; ++i) iAction(w, "stepAction")->trigger();
        iSettle(w);
        // Up the cache to frame 10, then the rest simulated.
        QCOMPARE(w.controller()->frame(), std::uint64_t(10 + std::max<int>(0, 5 - int(10 - firstLeft))));
        I_AGREE(w);
        // Step Back with a single cached frame (just after a reset).
        iAction(w, "resetAction")->trigger();
        iSettle(w);
        iAction(w, "stepBackAction")->trigger();
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // Export Flipbook while scrubbed and while the cache plays: the sheet is the frames the
    // export simulated (its cell equals a render of the cached frame of that number), and the
    // timeline is sane afterwards.
    void i18_flipbookWhileScrubbedOrDuringCachePlayback() {
        MainWindow w(noAutosave());
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(iRunTo(w, kCandle, 9));
        pump(200);
        if (!w.viewport()->context() || !w.viewport()->stats().glOk) QSKIP("no OpenGL 3.3 context (needs xvfb-run + xcb)");
        for (int round = 0; round < 2; ++round) {
            const QString target = tmp.filePath(QStringLiteral("i18-%1.png").arg(round));
            // Round 0: scrubbed with the newest cached frame 9 and a warm-up of 10 (so the export's
            // first frames look like the continuation of the scrubbed run); round 1: mid-playback.
            if (round == 0) w.timeline()->showFrame(3);
            else QVERIFY(iPlayCacheFrom(w, 2, 4));
            const int warm = 10;
            Responder r([&](QWidget* m) {
                if (m->objectName() == "flipbookProgress") return true;
                if (m->objectName() != "flipbookDialog") return false;
                m->findChild<QLineEdit*>("flipbookFile")->setText(target);
                m->findChild<QSpinBox*>("flipbookRows")->setValue(1);
                m->findChild<QSpinBox*>("flipbookColumns")->setValue(1);
                m->findChild<QSpinBox*>("flipbookCellSize")->setValue(96);
                m->findChild<QSpinBox*>("flipbookFramesPerCell")->setValue(1);
                m->findChild<QSpinBox*>("flipbookWarmup")->setValue(warm);
                m->findChild<QCheckBox*>("flipbookTransparent")->setChecked(false);
                m->findChild<QDialogButtonBox*>("flipbookButtons")->button(QDialogButtonBox::Ok)->click();
                return true;
            });
            w.findChild<QAction*>("flipbookAction")->trigger();
            QVERIFY2(QFileInfo::exists(target), qPrintable(r.log.join("\n") + " / " + w.statusBar()->currentMessage()));
            iSettle(w);
            qInfo("round %d after the flipbook: scrubbed %d, shown %llu, playing %d, cache %llu-%llu", round,
                  w.timeline()->isScrubbed(), qulonglong(w.timeline()->shownFrame()), w.timeline()->isPlaying(),
                  qulonglong(w.controller()->cache().range().first), qulonglong(w.controller()->cache().range().last));
            I_AGREE(w);
            QVERIFY(!w.timeline()->isPlaying());
            // The cell is frame warm + 1 of the export's run.
            const auto rendered = w.controller()->cache().at(std::uint64_t(warm + 1));
            QVERIFY(rendered);
            const auto onScreen = w.viewport()->snapshot();
            w.viewport()->setSnapshot(rendered);
            const QImage again = w.viewport()->renderImage(QSize(96, 96), false).convertToFormat(QImage::Format_ARGB32);
            w.viewport()->setSnapshot(onScreen);
            const QImage sheet = QImage(target).convertToFormat(QImage::Format_ARGB32);
            QCOMPARE(sheet.size(), QSize(96, 96));
            int differ = 0;
            for (int y = 0; y < 96; ++y)
                for (int x = 0; x < 96; ++x) {
                    const QRgb a = sheet.pixel(x, y), b = again.pixel(x, y);
                    if (std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) + std::abs(qBlue(a) - qBlue(b)) > 24) ++differ;
                }
            QVERIFY2(differ < 96 * 96 / 50, qPrintable(QStringLiteral("round %1: %2 of %3 pixels of the sheet differ from "
                                                                      "frame %4 rendered again").arg(round).arg(differ).arg(96 * 96).arg(warm + 1)));
            pump(100);
            I_AGREE(w);
        }
        // The exports keep their settings in the Output node: the graph is modified, as any edit.
        QVERIFY(w.document()->isDirty());
        w.document()->undoStack()->setClean();
        QVERIFY(w.close());
    }

    // Bake VDB while scrubbed and while the cache plays: the bake runs its own simulation; the
    // scrub stays where it was, the preview is not stepped.
    void i19_bakeWhileScrubbedOrDuringCachePlayback() {
#ifndef PYROGRAPH_HAVE_BAKE
        QSKIP("no bake library");
#else
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCandle, 30));
        for (int round = 0; round < 2; ++round) {
            if (round == 0) w.timeline()->showFrame(7);
            else QVERIFY(iPlayCacheFrom(w, 2, 4));
            const std::uint64_t shown = w.timeline()->shownFrame();
            QString result;
            Responder r([&](QWidget* m) {
                if (m->objectName() == "bakeDialog") {
                    m->findChild<QLineEdit*>("bakeFolder")->setText(tmp.filePath(QStringLiteral("i19-%1").arg(round)));
                    m->findChild<QSpinBox*>("bakeFirstFrame")->setValue(1);
                    m->findChild<QSpinBox*>("bakeLastFrame")->setValue(2);
                    m->findChild<QDialogButtonBox*>("bakeButtons")->button(QDialogButtonBox::Ok)->click();
                    return true;
                }
                if (m->objectName() == "bakeResult") {
                    result = qobject_cast<QMessageBox*>(m)->windowTitle();
                    qobject_cast<QMessageBox*>(m)->accept();
                    return true;
                }
                return false;
            });
            w.findChild<QAction*>("bakeAction")->trigger();
            qInfo("bake %d: %s", round, qPrintable(result));
            pump(200);
            const std::uint64_t afterBake = w.timeline()->shownFrame();
            QVERIFY(!w.timeline()->isPlaying());
            QVERIFY(w.timeline()->isScrubbed());
            QVERIFY(afterBake >= shown);  // playback may have moved on before the dialog came up
            pump(300);
            QCOMPARE(w.timeline()->shownFrame(), afterBake);
            QCOMPARE(w.controller()->frame(), std::uint64_t(30));
            I_AGREE(w);
        }
        QVERIFY(w.close());
#endif
    }

    // Closing the window while the cache plays: the preview stops, and does not come back to life.
    // DEFECT (if it fails): MainWindow::closeEvent pauses the controller but not the timeline's
    // cache playback, whose timer goes on and, at the newest cached frame, starts the live
    // simulation again (Timeline::playbackTick -> controller_->play()) behind a closed window.
    void i20_closingTheWindowDuringCachePlaybackStopsIt() {
        MainWindow w(noAutosave());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(iRunTo(w, kCandle, 40));
        QVERIFY(iPlayCacheFrom(w, 30, 32));
        QVERIFY(w.close());
        QVERIFY(!w.isVisible());
        // Not timed: wait for the cache's playback to end one way or the other.
        const bool ended = QTest::qWaitFor([&] { return w.controller()->isPlaying() || !w.timeline()->isPlaying(); }, 20000);
        qInfo("the cache playback %s", ended ? "ended" : "still runs");
        const bool simulating = w.controller()->isPlaying(), cachePlaying = w.timeline()->isPlaying();
        w.timeline()->pause();
        QVERIFY2(!simulating && !cachePlaying,
                 qPrintable(QStringLiteral("after the window closed: live simulation %1, timeline playing %2")
                                .arg(simulating).arg(cachePlaying)));
    }

    // Destroying the window (the app quitting) in the middle of cache playback, in a child process.
    void i21_destroyingTheWindowDuringCachePlayback() {
        if (!iInChild("i21_destroyingTheWindowDuringCachePlayback")) return;
        for (int i = 0; i < 3; ++i) {
            auto w = std::make_unique<MainWindow>(noAutosave());
            w->show();
            QVERIFY(iRunTo(*w, kCampfire, 30));
            QVERIFY(iPlayCacheFrom(*w, 2 + i, 4 + i));
            if (i == 1) QVERIFY(w->close());
            if (i == 2) {
                iAction(*w, "resetAction")->trigger();  // a reset queued behind the playback
            }
            w.reset();
            pump(50);
        }
    }

    // Memory: with a small budget, while the fire plays, the cache never holds more than its
    // budget except for a single newest frame, and dropped frames are freed (nobody keeps them).
    void i22_aSmallBudgetHoldsWhileTheFirePlays() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 3));
        std::weak_ptr<const app::FrameSnapshot> first = w.controller()->cache().at(0);
        const std::size_t one = app::FrameCache::bytesOf(*w.controller()->latest());
        const std::size_t budget = one * 3 + one / 2;
        w.controller()->cache().setBudget(budget);
        std::atomic<int> over{0}, checks{0};
        std::atomic<std::size_t> worst{0};
        // On the worker, right after each publish.
        auto conn = QObject::connect(w.controller(), &app::SimulationController::frameReady, w.controller(), [&] {
            const app::FrameCache::Range r = w.controller()->cache().range();
            ++checks;
            if (r.bytes > budget && r.first != r.last) ++over;
            if (r.bytes > worst) worst = r.bytes;
        }, Qt::DirectConnection);
        iAction(w, "playAction")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->frame() >= 30, 120000);
        // The velocity slice makes every frame heavier.
        actionByText(&w, "Debug: Velocity Slice")->trigger();
        const std::uint64_t at = w.controller()->frame();
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->frame() >= at + 10, 120000);
        iAction(w, "playAction")->trigger();
        iSettle(w);
        QObject::disconnect(conn);
        qInfo("%d checks, worst %.2f MB for a budget of %.2f MB", int(checks), double(worst) / 1048576.0, double(budget) / 1048576.0);
        QCOMPARE(int(over), 0);
        const app::FrameCache::Range r = w.controller()->cache().range();
        QVERIFY(r.bytes <= budget || r.first == r.last);
        QVERIFY2(first.expired(), "frame 0, long dropped from the cache, is still held");
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // Play's checked state and text through every transition: live, scrubbed, cache playback,
    // its hand-over to the live simulation, Step, Step Back, Pause.
    void i23_thePlayActionFollowsEveryTransition() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCandle, 20));
        QAction* play = iAction(w, "playAction");
        auto check = [&](const char* where, bool wantPlaying) {
            const bool ok = play->isChecked() == wantPlaying && w.timeline()->isPlaying() == wantPlaying &&
                            play->text() == (wantPlaying ? QStringLiteral("Pause") : QStringLiteral("Play"));
            if (!ok) qWarning("%s: Play checked %d, text '%s', timeline playing %d, want %d", where, play->isChecked(),
                              qPrintable(play->text()), w.timeline()->isPlaying(), wantPlaying);
            return ok;
        };
        play->trigger();
        QVERIFY(check("live", true));
        pump(100);
        QTest::keyClick(w.timeline()->slider(), Qt::Key_Left);
        QVERIFY(check("scrubbed", false));
        iSettle(w);
        QVERIFY(check("scrubbed, settled", false));
        play->trigger();
        QVERIFY(check("cache playback", true));
        QTRY_VERIFY_WITH_TIMEOUT(w.controller()->isPlaying(), 30000);  // handed over to the live simulation
        QVERIFY(check("live after the cache", true));
        QVERIFY(!w.timeline()->isScrubbed());
        iAction(w, "stepBackAction")->trigger();
        QVERIFY(check("step back from live", false));
        iSettle(w);
        play->trigger();
        QVERIFY(check("cache playback again", true));
        iAction(w, "stepAction")->trigger();
        QVERIFY(check("step during cache playback", false));
        play->trigger();
        QVERIFY(check("cache playback once more", true));
        play->trigger();
        QVERIFY(check("paused", false));
        iSettle(w);
        I_AGREE(w);
        // Space (the artist's key) from the slider.
        w.timeline()->showFrame(3);
        play->trigger();
        QTest::keyClick(w.timeline()->slider(), Qt::Key_Right);
        QVERIFY(check("arrow during cache playback", false));
        I_AGREE(w);
        QVERIFY(w.close());
    }

    // A random artist: slider keys, Play, Step, Step Back, Reset, live edits and the budget
    // mixed without waiting; afterwards everything must agree and the simulation still step.
    void i24_anImpatientArtistMixesEverything() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCandle, 30));
        QSlider* s = w.timeline()->slider();
        const QString emitter = iEmitter(w);
        std::uint32_t seed = 12345;
        auto rnd = [&](int n) {
            seed = seed * 1664525u + 1013904223u;
            return int((seed >> 8) % std::uint32_t(n));
        };
        for (int i = 0; i < 400; ++i) {
            switch (rnd(12)) {
            case 0: iAction(w, "playAction")->trigger(); break;
            case 1: iAction(w, "stepAction")->trigger(); break;
            case 2: iAction(w, "stepBackAction")->trigger(); break;
            case 3: if (rnd(8) == 0) iAction(w, "resetAction")->trigger(); break;
            case 4: QTest::keyClick(s, Qt::Key_Home); break;
            case 5: QTest::keyClick(s, Qt::Key_Left); break;
            case 6: QTest::keyClick(s, Qt::Key_Right); break;
            case 7: QTest::keyClick(s, Qt::Key_End); break;
            case 8: w.document()->setParam(emitter, "temperature", nodes::ParamValue(900.0 + rnd(500))); break;
            case 9: pump(5); break;  // (the budget is probed by i12-i14)
            case 10: w.timeline()->showFrame(std::uint64_t(rnd(60))); break;
            case 11: pump(rnd(40)); break;
            }
            if (i % 7 == 0) QApplication::processEvents();
        }
        w.timeline()->pause();
        iSettle(w, 600);
        const QString why = iDisagreement(w);
        qInfo("end: scrubbed %d shown %llu cache %llu-%llu", w.timeline()->isScrubbed(), qulonglong(w.timeline()->shownFrame()),
              qulonglong(w.controller()->cache().range().first), qulonglong(w.controller()->cache().range().last));
        QVERIFY(w.controller()->runFramesBlocking(3, 60000));
        iSettle(w);
        I_AGREE(w);
        QVERIFY2(why.isEmpty(), qPrintable("before the last steps: " + why));
        w.document()->undoStack()->setClean();
        QVERIFY(w.close());
    }

    // A reset followed by frames the GUI only sees together (what the flipbook export does:
    // setScene with a reset, then a warm-up with runFramesBlocking), while scrubbed. The first
    // frame the timeline sees is then numbered "newest + 1" by chance (here: newest cached 9,
    // a warm-up of 10).
    // DEFECT (if it fails): Timeline::liveFrameArrived tells a continuation from a new run by
    // the frame number alone, so it keeps the scrub across the reset: the label still says
    // "Frame 3 (cached)" while the viewport's snapshot has silently become frame 3 of another run
    // (i18's first round shows the same after an Export Flipbook with 10 warm-up frames).
    void i25_aResetSeenOnlyWithItsLaterFramesEndsTheScrub() {
        MainWindow w(noAutosave());
        QVERIFY(iRunTo(w, kCampfire, 4));
        // Live tuning makes this run differ from a fresh one.
        QVERIFY(w.document()->setParam(iEmitter(w), "temperature", nodes::ParamValue(1500.0)));
        iSettle(w);
        QVERIFY(w.controller()->runFramesBlocking(5));
        iSettle(w);
        QCOMPARE(w.controller()->cache().range().last, std::uint64_t(9));
        w.timeline()->showFrame(3);
        const auto before = w.viewport()->snapshot();
        iAction(w, "resetAction")->trigger();
        QVERIFY(w.controller()->runFramesBlocking(10));  // the GUI waits, as in the flipbook's warm-up
        iSettle(w);
        const QString state = QStringLiteral("after the reset and 10 frames: %1 at %2, the snapshot on screen is %3 the one "
                                             "scrubbed to, cache %4-%5")
                                  .arg(w.timeline()->isScrubbed() ? "scrubbed" : "live").arg(w.timeline()->shownFrame())
                                  .arg(w.viewport()->snapshot() == before ? "still" : "no longer")
                                  .arg(w.controller()->cache().range().first).arg(w.controller()->cache().range().last);
        qInfo("%s", qPrintable(state));
        I_AGREE(w);
        QVERIFY2(!w.timeline()->isScrubbed() && w.timeline()->shownFrame() == 10, qPrintable(state));
        w.document()->undoStack()->setClean();
        QVERIFY(w.close());
    }
#undef I_AGREE

    // ============================ J. Presets browser / user presets ==========================
    // (thirty-first pass: saving, opening and thumbnails of the user's own presets.)

    static QString jUserDir() {
        return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/presets";
    }
    static void jCleanUserDir() {
        QDir(jUserDir()).removeRecursively();
        QFile::remove(jUserDir());
        QDir().mkpath(jUserDir());
    }
    // Types `name` into the save dialog's file name box and presses Save (later, outside the
    // Responder's tick, so that a question the dialog asks is answered too); a dialog still up
    // a little later (it refused the name) is cancelled. `accepted` says the dialog accepted it.
    static bool jTypeName(QWidget* m, const QString& name, QStringList* notes = nullptr) {
        auto* fd = qobject_cast<QFileDialog*>(m);
        if (!fd) return false;
        QTimer::singleShot(0, fd, [fd, name] {
            if (auto* e = fd->findChild<QLineEdit*>("fileNameEdit")) e->setText(name);
            else fd->selectFile(name);
            static_cast<QDialog*>(fd)->accept();
        });
        QTimer::singleShot(600, fd, [fd, name, notes] {
            if (fd->isVisible()) {
                if (notes) *notes << "dialog stayed open for '" + name.left(40) + "' (refused silently), cancelled";
                fd->reject();
            }
        });
        return true;
    }
    static QListWidgetItem* jItemFor(PresetsBrowser* b, const QString& path) {
        for (int i = 0; i < b->list()->count(); ++i)
            if (QFileInfo(b->list()->item(i)->data(Qt::UserRole + 1).toString()) == QFileInfo(path)) return b->list()->item(i);
        return nullptr;
    }
    static QAction* jSaveUserAct(MainWindow& w) { return actionByText(&w, QObject::tr("Save as &User Preset…")); }

    // Save as User Preset with the names an impatient artist types. Each either saves into the
    // user presets folder (the document then clean and named after it, the browser showing it)
    // or is refused with a message, keeping the work modified and its path.
    // DEFECT (if it fails): a legal 245-character name (250 bytes with ".json", under NAME_MAX)
    // cannot be saved: writeFileAtomically's temporary ".<name>.tmp-<pid>-<n>" is longer than
    // 255 bytes (nodes/src/preset.cpp temporaryPathFor).
    void j01_saveAsUserPresetWithAwkwardNames() {
        jCleanUserDir();
        MainWindow w(noAutosave());
        Document* doc = w.document();
        auto* browser = w.findChild<PresetsBrowser*>();
        QVERIFY(browser);
        QAction* act = jSaveUserAct(w);
        QVERIFY(act);
        struct Case { QString typed, expectFile; bool mustSave; };
        const QString u = jUserDir();
        const QList<Case> cases = {
            {"", "", false},
            {"a/b", u + "/a/b.json", false},
            {"..", "", false},
            {"x/../plain", "", false},  // through a folder that does not exist: the OS refuses
            {QString(300, 'x'), "", false},
            {QString::fromUtf8("feu de camp \xF0\x9F\x94\xA5 \xE7\x81\xAB"), u + QString::fromUtf8("/feu de camp \xF0\x9F\x94\xA5 \xE7\x81\xAB.json"), true},
            {QString(245, 'y'), u + "/" + QString(245, 'y') + ".json", true},
            {QString(100, QChar(0x706B)), "", false},  // 300 bytes in UTF-8: over NAME_MAX
            {"   ", "", false},
        };
        QStringList report;
        for (const Case& c : cases) {
            buildScene(*doc);
            doc->renameGraph("work");
            const std::string work = exact(doc);
            const QString pathBefore = doc->filePath();
            QStringList notes;
            Responder r([&](QWidget* m) {
                if (jTypeName(m, c.typed, &notes)) return true;
                return clickBoxButton(m, QMessageBox::Ok);
            });
            act->trigger();
            pump(50);
            const bool saved = !doc->isDirty();
            const QString line = QStringLiteral("'%1' (%2 chars): %3, path now %4, boxes [%5] %6")
                                     .arg(c.typed.left(30)).arg(c.typed.size()).arg(saved ? "SAVED" : "not saved")
                                     .arg(doc->filePath().right(60)).arg(r.log.join(" ; ")).arg(notes.join(" "));
            qInfo("%s", qPrintable(line));
            report << line;
            QCOMPARE(exact(doc), work);  // never loses the graph
            if (saved) {
                QVERIFY2(QFileInfo(doc->filePath()).isFile(), qPrintable(line));
                Document back;
                QString err;
                QVERIFY2(back.load(doc->filePath(), &err), qPrintable(err));
                if (QFileInfo(doc->filePath()).absolutePath() == QFileInfo(u).absoluteFilePath())
                    QVERIFY2(jItemFor(browser, doc->filePath()), qPrintable("saved but not in the browser: " + line));
            } else {
                QCOMPARE(doc->filePath(), pathBefore);
                // Accepted by the dialog but not saved: must have said why.
                if (notes.isEmpty()) QVERIFY2(r.saw("saveErrorBox"), qPrintable("refused without a message: " + line));
            }
            if (c.mustSave) QVERIFY2(saved && QFileInfo(doc->filePath()) == QFileInfo(c.expectFile), qPrintable(line));
            doc->newGraph();
        }
        doc->undoStack()->setClean();
    }

    // Saving over an existing user preset asks first; No keeps the old file, Yes replaces it.
    // Saving under a factory preset's name into the user folder makes a user copy and leaves
    // the factory file alone.
    void j02_saveOverAnExistingUserPresetAsksAndFactoryNamesMakeACopy() {
        jCleanUserDir();
        MainWindow w(noAutosave());
        Document* doc = w.document();
        auto* browser = w.findChild<PresetsBrowser*>();
        QAction* act = jSaveUserAct(w);
        buildScene(*doc);
        doc->renameGraph("first");
        {
            Responder r([&](QWidget* m) { return jTypeName(m, "mine"); });
            act->trigger();
        }
        const QString mine = jUserDir() + "/mine.json";
        QVERIFY(QFileInfo::exists(mine));
        const QByteArray first = readAll(mine);
        doc->renameGraph("second");
        for (const QString& typed : {QStringLiteral("mine.json"), QStringLiteral("mine")}) {
            Responder r([&](QWidget* m) {
                if (jTypeName(m, typed)) return true;
                return clickBoxButton(m, QMessageBox::No);
            });
            act->trigger();
            pump(50);
            qInfo("overwrite typing '%s', answering No: %s; file %s", qPrintable(typed), qPrintable(r.log.join(" ; ")),
                  readAll(mine) == first ? "kept" : "REPLACED");
            // DEFECT (if it fails): typed without ".json" (as the dialog suggests names), the
            // existing user preset is replaced without a question: MainWindow::saveAs appends
            // ".json" after QFileDialog::getSaveFileName checked the name without it (no
            // setDefaultSuffix), so the dialog's overwrite confirmation never sees the file.
            QVERIFY2(r.count() >= 2, qPrintable("no question before replacing an existing user preset, typed '" + typed + "'"));
            QCOMPARE(readAll(mine), first);
        }
        QVERIFY(doc->isDirty());
        {
            Responder r([&](QWidget* m) {
                if (jTypeName(m, "mine")) return true;
                return clickBoxButton(m, QMessageBox::Yes);
            });
            act->trigger();
            pump(50);
        }
        QVERIFY(readAll(mine) != first);
        QVERIFY(!doc->isDirty());
        // A factory name.
        const QByteArray factory = readAll(kCandle);
        QVERIFY(w.openFile(kCandle));
        doc->renameGraph("my candle");
        {
            Responder r([&](QWidget* m) { return jTypeName(m, "candle"); });
            act->trigger();
            pump(50);
        }
        QCOMPARE(readAll(kCandle), factory);
        QCOMPARE(QFileInfo(doc->filePath()), QFileInfo(jUserDir() + "/candle.json"));
        QVERIFY(!w.windowTitle().contains("read-only"));
        QVERIFY(jItemFor(browser, kCandle) && jItemFor(browser, jUserDir() + "/candle.json"));
        QVERIFY(jItemFor(browser, kCandle) != jItemFor(browser, jUserDir() + "/candle.json"));
        doc->undoStack()->setClean();
    }

    // A user preset deleted or corrupted on disk while the browser shows it, then double-
    // clicked: a clear error, the current graph (modified or not) kept with its path.
    void j03_aUserPresetDeletedOrCorruptedUnderTheBrowser() {
        jCleanUserDir();
        const QString gone = jUserDir() + "/gone.json", bad = jUserDir() + "/bad.json", empty = jUserDir() + "/empty.json";
        QVERIFY(QFile::copy(kCandle, gone));
        QVERIFY(QFile::copy(kCandle, bad));
        QVERIFY(QFile::copy(kCandle, empty));
        MainWindow w(noAutosave());
        auto* browser = w.findChild<PresetsBrowser*>();
        QVERIFY(w.openFile(kCampfire));
        Document* doc = w.document();
        QListWidgetItem* gi = jItemFor(browser, gone);
        QListWidgetItem* bi = jItemFor(browser, bad);
        QListWidgetItem* ei = jItemFor(browser, empty);
        QVERIFY(gi && bi && ei);
        QVERIFY(QFile::remove(gone));
        QVERIFY(writeAll(bad, QByteArray("{\"format\": \"pyrograph-preset\", \"version\": 5, \"nodes\": [{\"id\":")));
        QVERIFY(writeAll(empty, QByteArray()));
        for (bool dirty : {false, true}) {
            for (QListWidgetItem* it : {gi, bi, ei}) {
                if (dirty) doc->renameGraph("unsaved work");
                const std::string work = exact(doc);
                Responder r([](QWidget* m) {
                    if (clickBoxButton(m, QMessageBox::Discard)) return true;
                    return clickBoxButton(m, QMessageBox::Ok);
                });
                Q_EMIT browser->list()->itemActivated(it);
                qInfo("%s: %s", qPrintable(it->text()), qPrintable(r.log.join(" ; ")));
                QVERIFY2(r.saw("openErrorBox"), qPrintable(r.log.join(" ; ")));
                QCOMPARE(exact(doc), work);
                QCOMPARE(doc->filePath(), kCampfire);
                QCOMPARE(doc->isDirty(), dirty);
            }
        }
        // Not a failure if stale, but note whether the browser still lists the deleted file.
        qInfo("after the failed open the deleted preset is %s", jItemFor(browser, gone) ? "still listed" : "gone from the list");
        doc->undoStack()->setClean();
    }

    // A damaged thumbnail (garbage bytes, or a directory in its place): the browser shows a
    // usable icon (the placeholder), Refresh and Update thumbnail neither crash nor stay silent.
    // DEFECT (if it fails): addSection uses QIcon(thumb) whenever the path exists, so a
    // damaged PNG (or a directory) shows as a blank icon instead of "no preview yet";
    // setThumbnail ignores QImage::save's failure, so Update thumbnail does nothing, silently.
    void j04_aDamagedThumbnailIsReplacedByThePlaceholderAndUpdateSaysIfItFails() {
        jCleanUserDir();
        const QString p = jUserDir() + "/thumbed.json";
        QVERIFY(QFile::copy(kCandle, p));
        const QString thumb = PresetsBrowser::thumbnailPath(p);
        QFile::remove(thumb);
        QVERIFY(writeAll(thumb, QByteArray("\x89PNG\r\n\x1a\n garbage garbage", 25)));
        MainWindow w(noAutosave());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto* browser = w.findChild<PresetsBrowser*>();
        QListWidgetItem* it = jItemFor(browser, p);
        QVERIFY(it);
        const bool blankCorrupt = it->icon().pixmap(96, 96).isNull();
        QFile::remove(thumb);
        QDir().mkpath(thumb);
        browser->refresh();
        it = jItemFor(browser, p);
        QVERIFY(it);
        const bool blankDir = it->icon().pixmap(96, 96).isNull();
        // Open it and press Update thumbnail: the directory stays in the way.
        QVERIFY(w.openFile(p));
        pump(300);
        QPushButton* update = nullptr;
        for (auto* b : browser->findChildren<QPushButton*>())
            if (b->text().contains("thumbnail", Qt::CaseInsensitive)) update = b;
        QVERIFY(update);
        w.statusBar()->clearMessage();
        Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Ok); });
        update->click();
        pump(200);
        const QString status = w.statusBar()->currentMessage();
        qInfo("corrupt PNG icon blank: %d, directory icon blank: %d, after Update thumbnail: status '%s', boxes [%s]",
              blankCorrupt, blankDir, qPrintable(status), qPrintable(r.log.join(" ; ")));
        // Update thumbnail either replaced what was in the way with a picture, or said why not.
        const bool replaced = QFileInfo(thumb).isFile() && !QImage(thumb).isNull();
        if (QFileInfo(thumb).isDir()) QDir(thumb).removeRecursively();
        QVERIFY2(!blankCorrupt, "a corrupt thumbnail PNG shows as a blank icon");
        QVERIFY2(!blankDir, "a directory in place of the thumbnail shows as a blank icon");
        QVERIFY2(replaced || !status.isEmpty() || r.count() > 0, "Update thumbnail failed without any message");
        w.document()->undoStack()->setClean();
    }

    // The user presets folder is a file (or unwritable): the editor starts, the browser lists
    // the factory presets, and Save as User Preset fails with a message keeping the work.
    void j05_theUserPresetsFolderIsAFileOrUnwritable() {
        QDir(jUserDir()).removeRecursively();
        QVERIFY(writeAll(jUserDir(), "not a folder"));
        {
            MainWindow w(noAutosave());
            auto* browser = w.findChild<PresetsBrowser*>();
            QVERIFY(jItemFor(browser, kCandle));
            Document* doc = w.document();
            buildScene(*doc);
            const std::string work = exact(doc);
            Responder r([&](QWidget* m) {
                if (jTypeName(m, jUserDir() + "/x.json")) return true;
                return clickBoxButton(m, QMessageBox::Ok);
            });
            jSaveUserAct(w)->trigger();
            pump(50);
            qInfo("folder is a file: %s", qPrintable(r.log.join(" ; ")));
            QCOMPARE(exact(doc), work);
            QVERIFY(doc->isDirty());
            QVERIFY2(r.saw("saveErrorBox") || r.count() >= 2, qPrintable(r.log.join(" ; ")));
            doc->undoStack()->setClean();
        }
        QCOMPARE(readAll(jUserDir()), QByteArray("not a folder"));
        jCleanUserDir();
        if (::geteuid() == 0) {
            qInfo("running as root: the unwritable-folder case cannot be tested");
        } else {
            QFile(jUserDir()).setPermissions(QFileDevice::ReadOwner | QFileDevice::ExeOwner);
            MainWindow w(noAutosave());
            Document* doc = w.document();
            buildScene(*doc);
            Responder r([&](QWidget* m) {
                if (jTypeName(m, "ro")) return true;
                return clickBoxButton(m, QMessageBox::Ok);
            });
            jSaveUserAct(w)->trigger();
            pump(50);
            QFile(jUserDir()).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
            QVERIFY(doc->isDirty());
            QVERIFY2(r.saw("saveErrorBox"), qPrintable(r.log.join(" ; ")));
            doc->undoStack()->setClean();
        }
    }

    // 2,000 user presets and one huge file: the browser lists them all, Refresh stays usable
    // (durations printed only), opening the huge one is refused cleanly.
    void j06_twoThousandUserPresetsAndAHugeOne() {
        jCleanUserDir();
        const QByteArray candle = readAll(kCandle);
        for (int i = 0; i < 2000; ++i)
            QVERIFY(writeAll(jUserDir() + QStringLiteral("/p%1.json").arg(i, 4, 10, QChar('0')), candle));
        const QString huge = jUserDir() + "/zz-huge.json";
        {
            QFile f(huge);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("{\"format\": \"pyrograph-preset\", \"version\": 5, \"nodes\": [");
            QByteArray chunk(1024 * 1024, ' ');
            for (int i = 0; i < 64; ++i) f.write(chunk);
            f.write("]}");
        }
        QElapsedTimer t;
        t.start();
        MainWindow w(noAutosave());
        qInfo("window with 2001 user presets built in %lld ms", qlonglong(t.elapsed()));
        auto* browser = w.findChild<PresetsBrowser*>();
        t.restart();
        browser->refresh();
        qInfo("refresh: %lld ms", qlonglong(t.elapsed()));
        QVERIFY(browser->list()->count() >= 2001);
        QVERIFY(jItemFor(browser, jUserDir() + "/p1999.json"));
        QVERIFY(w.openFile(kCandle));
        const std::string before = exact(w.document());
        {
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Ok); });
            t.restart();
            Q_EMIT browser->list()->itemActivated(jItemFor(browser, huge));
            qInfo("open huge: %lld ms, %s", qlonglong(t.elapsed()), qPrintable(r.log.join(" ; ")));
            QVERIFY(r.saw("openErrorBox"));
        }
        QCOMPARE(exact(w.document()), before);
        {
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Discard); });
            Q_EMIT browser->list()->itemActivated(jItemFor(browser, jUserDir() + "/p1234.json"));
        }
        QCOMPARE(QFileInfo(w.document()->filePath()), QFileInfo(jUserDir() + "/p1234.json"));
        w.document()->undoStack()->setClean();
        jCleanUserDir();
    }

    // Opening a user preset while the graph has unsaved changes asks; Cancel keeps the work;
    // Save on a factory preset whose Save As is cancelled keeps it too; Discard opens.
    void j07_openingAUserPresetOverUnsavedWorkAsks() {
        jCleanUserDir();
        const QString mine = jUserDir() + "/mine.json";
        QVERIFY(QFile::copy(kCampfire, mine));
        MainWindow w(noAutosave());
        auto* browser = w.findChild<PresetsBrowser*>();
        QVERIFY(w.openFile(kCandle));
        Document* doc = w.document();
        doc->renameGraph("unsaved");
        const std::string work = exact(doc);
        {
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Cancel); });
            Q_EMIT browser->list()->itemActivated(jItemFor(browser, mine));
            QVERIFY(r.saw("Unsaved"));
        }
        QCOMPARE(exact(doc), work);
        QCOMPARE(doc->filePath(), kCandle);
        QVERIFY(doc->isDirty());
        {
            Responder r([](QWidget* m) {
                if (clickBoxButton(m, QMessageBox::Save)) return true;
                return answerFileDialog(m, QString());
            });
            Q_EMIT browser->list()->itemActivated(jItemFor(browser, mine));
            QVERIFY(r.count() >= 2);
        }
        QCOMPARE(exact(doc), work);
        QCOMPARE(doc->filePath(), kCandle);
        {
            Responder r([](QWidget* m) { return clickBoxButton(m, QMessageBox::Discard); });
            Q_EMIT browser->list()->itemActivated(jItemFor(browser, mine));
        }
        QCOMPARE(QFileInfo(doc->filePath()), QFileInfo(mine));
        QVERIFY(!doc->isDirty());
    }

    // While the fire plays: Refresh hammered, Save as User Preset, Update thumbnail and the
    // automatic thumbnail (after 120 frames), and double-clicks. No crash, the work kept.
    void j08_theBrowserRefreshingWhileTheSimulationRuns() {
        jCleanUserDir();
        MainWindow w(noAutosave());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto* browser = w.findChild<PresetsBrowser*>();
        QVERIFY(w.openFile(kCandle));
        Document* doc = w.document();
        doc->renameGraph("live");
        {
            Responder r([&](QWidget* m) { return jTypeName(m, "live"); });
            jSaveUserAct(w)->trigger();
            pump(50);
        }
        const QString live = jUserDir() + "/live.json";
        QCOMPARE(QFileInfo(doc->filePath()), QFileInfo(live));
        w.controller()->play();
        QPushButton *refresh = nullptr, *update = nullptr;
        for (auto* b : browser->findChildren<QPushButton*>()) {
            if (b->text() == QObject::tr("Refresh")) refresh = b;
            if (b->text().contains("thumbnail", Qt::CaseInsensitive)) update = b;
        }
        QVERIFY(refresh && update);
        for (int i = 0; i < 40; ++i) {
            refresh->click();
            if (i % 5 == 0) update->click();
            if (i % 10 == 0) {
                QListWidgetItem* it = jItemFor(browser, live);
                QVERIFY(it);
                browser->list()->setCurrentItem(it);
                Q_EMIT browser->list()->itemActivated(it);  // same file, clean: reopens
            }
            pump(40);
        }
        pump(1500);  // let the automatic thumbnail come
        const quint64 frames = w.controller()->cache().range().last;
        w.controller()->pause();
        qInfo("frames %llu, thumbnail for live: %d", (unsigned long long)frames, browser->hasThumbnail(live));
        QVERIFY(jItemFor(browser, live));
        QCOMPARE(QFileInfo(doc->filePath()), QFileInfo(live));
        doc->undoStack()->setClean();
        QVERIFY(w.close());
    }

    // Update thumbnail with nothing to capture: an untitled graph, a hidden window. No crash,
    // no stray thumbnail, and the button says why nothing happened.
    // DEFECT (if it fails): MainWindow::captureThumbnail returns silently when the graph has
    // no file or the viewport is hidden (or renderImage gives a null image without GL).
    // DEFECT (if it fails, child CRASHED): without GL (QT_XCB_GL_INTEGRATION=none) the editor
    // segfaults in Qt's backing-store flush the first time the window is shown: nothing
    // (app/editor/main.cpp, MainWindow) checks that an OpenGL context can be created and
    // explains, before showing the QOpenGLWidget viewport.
    void j09_updateThumbnailWithNothingToCaptureSaysSo() {
        jCleanUserDir();
        MainWindow w(noAutosave());
        auto* browser = w.findChild<PresetsBrowser*>();
        QStringList silent;
        // Untitled, shown.
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        buildScene(*w.document());
        w.statusBar()->clearMessage();
        Q_EMIT browser->refreshThumbnailRequested();
        pump(100);
        if (w.statusBar()->currentMessage().isEmpty()) silent << "untitled graph";
        // A user preset, window hidden.
        const QString p = jUserDir() + "/hidden.json";
        QVERIFY(QFile::copy(kCandle, p));
        w.document()->undoStack()->setClean();
        QVERIFY(w.openFile(p));
        w.hide();
        pump(50);
        w.statusBar()->clearMessage();
        Q_EMIT browser->refreshThumbnailRequested();
        pump(100);
        QVERIFY(!browser->hasThumbnail(p));
        if (w.statusBar()->currentMessage().isEmpty()) silent << "hidden window";
        qInfo("silent so far: [%s]", qPrintable(silent.join(", ")));
        // Without any OpenGL: j10.
        QVERIFY2(silent.isEmpty(), qPrintable("Update thumbnail did nothing, without a word, for: " + silent.join(", ")));
    }

    // A long but legal name (236 characters): the preset saves, so its thumbnail must too.
    // DEFECT (if it fails): PresetsBrowser::thumbnailPath names the cache file
    // "<base>-<16 hex>.png", 21 bytes longer than the base, so over NAME_MAX for bases of 235+
    // bytes; setThumbnail ignores the failed save and the preset never gets a preview.
    void j11_aLongPresetNameStillGetsAThumbnail() {
        jCleanUserDir();
        MainWindow w(noAutosave());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto* browser = w.findChild<PresetsBrowser*>();
        QVERIFY(w.openFile(kCandle));
        w.document()->renameGraph("long");
        const QString name = QString(236, 'l');
        {
            Responder r([&](QWidget* m) {
                if (jTypeName(m, name)) return true;
                return clickBoxButton(m, QMessageBox::Ok);
            });
            jSaveUserAct(w)->trigger();
            pump(300);
            qInfo("%s", qPrintable(r.log.join(" ; ").left(300)));
        }
        const QString p = jUserDir() + "/" + name + ".json";
        if (!QFileInfo::exists(p)) QSKIP("the preset itself did not save (see j01)");
        Q_EMIT browser->refreshThumbnailRequested();
        pump(300);
        qInfo("thumbnail path is %lld bytes long in its name", qlonglong(QFileInfo(PresetsBrowser::thumbnailPath(p)).fileName().toUtf8().size()));
        QVERIFY2(browser->hasThumbnail(p), "no thumbnail (and no message) for a preset with a long name");
        w.document()->undoStack()->setClean();
    }

    // Without any OpenGL (QT_XCB_GL_INTEGRATION=none, run in a child so that a crash fails the
    // probe instead of the suite) the editor opens, puts a notice where the viewport would be,
    // says why Update thumbnail and Export flipbook cannot work, and still saves.
    // DEFECT (finding 27, fixed): Qt 6.4 crashed in QPlatformBackingStore::rhiFlush painting a
    // window that held a QOpenGLWidget without a context; the editor did not look beforehand.
    void j10_withoutOpenGlTheEditorOpensAndSaysWhy() {
        if (!qEnvironmentVariableIsSet("PYRO_J_CHILD")) {
            if (QGuiApplication::platformName() != QLatin1String("xcb"))
                QSKIP("needs the xcb platform, whose OpenGL can be switched off");
            QProcess p;
            QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
            env.insert("PYRO_J_CHILD", "1");
            env.insert("QT_XCB_GL_INTEGRATION", "none");
            p.setProcessEnvironment(env);
            p.setProcessChannelMode(QProcess::MergedChannels);
            p.start(QCoreApplication::applicationFilePath(), {QStringLiteral("j10_withoutOpenGlTheEditorOpensAndSaysWhy")});
            const bool finished = p.waitForStarted() && p.waitForFinished(120000);
            if (!finished) p.kill();
            p.waitForFinished(5000);
            const QString out = QString::fromLocal8Bit(p.readAll()).right(2500);
            QVERIFY2(finished, qPrintable("the child hung:\n" + out));
            QVERIFY2(p.exitStatus() == QProcess::NormalExit, qPrintable("the child crashed:\n" + out));
            QVERIFY2(p.exitCode() == 0, qPrintable("the child failed:\n" + out));
            QVERIFY2(out.contains("no 3D preview"), qPrintable("the child never said the preview is off:\n" + out));
            return;
        }
        MainWindow w(noAutosave());
        QVERIFY2(!w.viewportProblem().isEmpty(), "OpenGL is off, yet the window thinks it has a viewport");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto* notice = w.findChild<QLabel*>("viewportUnavailable");
        QVERIFY(notice && notice->isVisible());
        QVERIFY(notice->text().contains(w.viewportProblem().toHtmlEscaped()));
        QVERIFY(!w.viewport()->isVisible());
        auto* browser = w.findChild<PresetsBrowser*>();
        const QString p = jUserDir() + "/nogl.json";
        QFile::remove(p);
        QVERIFY(QFile::copy(kCandle, p));
        QVERIFY(w.openFile(p));
        w.controller()->play();
        QVERIFY2(QTest::qWaitFor([&] { return w.timeline()->shownFrame() >= 3; }, 30000), "the simulation does not run without a viewport");
        w.statusBar()->clearMessage();
        Q_EMIT browser->refreshThumbnailRequested();
        pump(200);
        w.controller()->pause();
        QVERIFY(!browser->hasThumbnail(p));
        QVERIFY2(w.statusBar()->currentMessage().contains("no 3D preview"), qPrintable("status: " + w.statusBar()->currentMessage()));
        {
            QString told;
            Responder r([&](QWidget* m) {
                auto* box = qobject_cast<QMessageBox*>(m);
                if (!box) return false;
                told = box->text();
                return clickBoxButton(m, QMessageBox::Ok);
            });
            QAction* flipbook = w.findChild<QAction*>("flipbookAction");  // not View > Flipbook Frame
            QVERIFY(flipbook);
            flipbook->trigger();
            pump(50);
            QVERIFY2(told.contains("no 3D preview"), qPrintable("Export flipbook said: " + told));
        }
        // Save as User Preset still works without GL.
        w.document()->renameGraph("nogl");
        Responder r([&](QWidget* m) { return jTypeName(m, "nogl2"); });
        jSaveUserAct(w)->trigger();
        pump(50);
        QVERIFY(QFileInfo::exists(jUserDir() + "/nogl2.json"));
        w.document()->undoStack()->setClean();
        std::fprintf(stderr, "pyrograph probe: no 3D preview, and the editor worked\n");
    }
};

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QStandardPaths::setTestModeEnabled(true);
    if (qEnvironmentVariableIsSet("PYRO_PROBE_CHILD"))
        return runChildMain(qEnvironmentVariable("PYRO_PROBE_CHILD"), app.arguments().mid(1));
    EditorProbes t;
    return QTest::qExec(&t, argc, argv);
}

#include "editor_probe_test.moc"
