#include "main_window.h"

#include <charconv>

#include <QActionGroup>
#include <QApplication>
#include <QPushButton>
#include <QThread>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGraphicsScene>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QProgressDialog>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QSaveFile>
#include <QSettings>
#include <QStandardPaths>
#include <QSpinBox>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <initializer_list>

#include "add_node_popup.h"
#include "app_paths.h"
#include "autosave.h"
#include "document.h"
#include "file_actions.h"
#include "flipbook.h"
#include "guides.h"
#include "help.h"
#include "inspector.h"
#include "node_canvas.h"
#include "presets_browser.h"
#include "motion_vectors.h"
#include "six_way.h"
#include "timeline.h"
#include "pyrograph/nodes/preset.h"
#include "pyrograph/nodes/runtime.h"
#include "simulation_controller.h"
#include "viewport_widget.h"
#ifdef PYROGRAPH_HAVE_BAKE
#include "bake_dialog.h"
#endif

namespace pyro::editor {

namespace {
constexpr int kMaxRecent = 10;
QString q(const std::string& s) { return QString::fromStdString(s); }

// A submenu of `parent` offering exclusive choices (key, label), a viewer preference kept in the
// settings under `name`: the menu is named name + "Menu" and each choice's action name + "_" + key,
// with the key as its data. Choosing one applies it and stores it; the caller applies the stored
// choice once it holds the returned group.
struct ChoiceMenu {
    QMenu* menu;
    QActionGroup* group;
};
ChoiceMenu addChoiceMenu(QMenu* parent, const QString& title, const QString& name, const QString& toolTip,
                         std::initializer_list<std::pair<QString, QString>> choices,
                         std::function<void(const QString&)> apply) {
    QMenu* menu = parent->addMenu(title);
    menu->setObjectName(name + QStringLiteral("Menu"));
    menu->setToolTip(toolTip);
    menu->setToolTipsVisible(true);
    auto* group = new QActionGroup(menu);
    for (const auto& [key, label] : choices) {
        QAction* a = menu->addAction(label);
        a->setObjectName(name + QStringLiteral("_") + key);
        a->setData(key);
        a->setCheckable(true);
        group->addAction(a);
        QObject::connect(a, &QAction::triggered, menu, [apply, name, key] {
            apply(key);
            QSettings().setValue(name, key);
        });
    }
    return {menu, group};
}
}  // namespace

MainWindow::MainWindow(const Options& options, QWidget* parent)
    : QMainWindow(parent), options_(options), doc_(new Document(this)) {
    setObjectName("mainWindow");
    controller_ = new app::SimulationController(this);
    // Without OpenGL 3.3 the window must not hold a QOpenGLWidget at all (Qt 6.4 crashes painting
    // it); the viewport then lives outside the window, never shown, and a notice takes its place.
    viewportProblem_ = app::ViewportWidget::openGlProblem();
    viewport_ = new app::ViewportWidget;
    viewport_->setObjectName("viewport");
    viewport_->setController(controller_);
    viewport_->setShowOverlay(true);
    viewport_->setMinimumSize(320, 240);
    timeline_ = new Timeline(controller_, viewport_);
    controller_->cache().setBudget(
        std::size_t(std::max(64, QSettings().value("cacheMegabytes", int(app::FrameCache::kDefaultBudgetBytes >> 20)).toInt()))
        << 20);
    canvas_ = new NodeCanvasView(doc_);
    auto* viewArea = new QWidget;
    viewArea->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);  // as the canvas: the stretch factors share
    auto* viewColumn = new QVBoxLayout(viewArea);
    viewColumn->setContentsMargins(0, 0, 0, 0);
    viewColumn->setSpacing(0);
    if (viewportProblem_.isEmpty()) {
        viewColumn->addWidget(viewport_, 1);
    } else {
        auto* notice = new QLabel(
            tr("<h3>No 3D preview</h3><p>The viewport needs OpenGL 3.3, and %1.</p>"
               "<p>Everything else works: edit the graph and its parameters, save, export for the runtime, "
               "and bake to OpenVDB (File ▸ Bake VDB). The simulation runs and the timeline below "
               "shows its frames.</p><p>To see the fire, open Pyrograph on a display with OpenGL 3.3 "
               "(Mesa's software renderer, llvmpipe, is enough), or bake and open the frames in your "
               "DCC tool.</p>")
                .arg(viewportProblem_.toHtmlEscaped()));
        notice->setObjectName("viewportUnavailable");
        notice->setWordWrap(true);
        notice->setAlignment(Qt::AlignCenter);
        notice->setMargin(24);
        notice->setMinimumSize(320, 240);
        notice->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
        viewColumn->addWidget(notice, 1);
        qWarning("pyrograph: no 3D preview: %s", qPrintable(viewportProblem_));
    }
    viewColumn->addWidget(timeline_);
    splitter_ = new QSplitter(Qt::Vertical);
    splitter_->addWidget(viewArea);
    splitter_->addWidget(canvas_);
    splitter_->setStretchFactor(0, 3);
    splitter_->setStretchFactor(1, 2);
    splitter_->setSizes({600, 400});  // the viewport three fifths at first, whatever the size hints say
    setCentralWidget(splitter_);

    inspector_ = new Inspector(doc_);
    auto* inspDock = new QDockWidget(tr("Inspector"), this);
    inspDock->setObjectName("inspectorDock");
    inspDock->setWidget(inspector_);
    addDockWidget(Qt::RightDockWidgetArea, inspDock);
    presets_ = new PresetsBrowser;
    auto* presetDock = new QDockWidget(tr("Presets"), this);
    presetDock->setObjectName("presetsDock");
    presetDock->setWidget(presets_);
    addDockWidget(Qt::RightDockWidgetArea, presetDock);
    tabifyDockWidget(presetDock, inspDock);
    inspDock->raise();
    resizeDocks({inspDock}, {520}, Qt::Horizontal);

    frameLabel_ = new QLabel(tr("Frame 0"));
    frameLabel_->setObjectName("frameLabel");
    frameLabel_->setMinimumWidth(90);
    issuesLabel_ = new QLabel;
    statusBar()->addPermanentWidget(issuesLabel_);

    buildActions();
    buildMenus();

    connect(canvas_->nodeScene(), &QGraphicsScene::selectionChanged, this, [this] {
        const QStringList ids = canvas_->nodeScene()->selectedNodeIds();
        inspector_->setNode(ids.size() == 1 ? ids.front() : QString());
        updateGuides();
    });
    connect(doc_, &Document::graphChanged, this, [this] { updateGuides(); });
    connectKeyLightDrag();
    connect(doc_, &Document::graphReset, this, [this] {
        previewIsThisGraphs_ = false;
        updateGuides();
    });
    connect(canvas_->nodeScene(), &NodeScene::nodeDoubleClicked, this, [this](const QString& id) {
        bool ok = false;
        const QString n = QInputDialog::getText(this, tr("Rename node"), tr("Name"), QLineEdit::Normal, id, &ok);
        QString reason;
        if (ok && !doc_->renameNode(id, n, &reason))
            QMessageBox::warning(this, tr("Rename node"), tr("Not renamed: %1").arg(reason));
    });
    connect(canvas_, &NodeCanvasView::statusMessage, this, [this](const QString& m) { statusBar()->showMessage(m, 6000); });
    connect(doc_, &Document::graphChanged, this, [this](bool reset) { schedulePush(reset); });
    connect(doc_, &Document::graphReset, this, [this] {
        thumbnailTaken_ = false;
        QTimer::singleShot(0, this, [this] {
            canvas_->frameAll();
            // The camera the file was saved with (editor.camera).
            const nodes::ViewportCamera& c = doc_->graph().camera;
            viewport_->setCamera(QVector3D(c.target.x, c.target.y, c.target.z), float(c.distance), float(c.yaw),
                                 float(c.pitch));
        });
    });
    // And the camera as it is now goes into the file with the next save.
    connect(viewport_, &app::ViewportWidget::cameraChanged, this, [this] {
        // The viewport's floats as the shortest decimals that give them back (a distance of 0.7
        // stays 0.7 in the file, not 0.699999988079071).
        auto shortest = [](float v) {
            char buf[32];
            const auto r = std::to_chars(buf, buf + sizeof buf, v);
            double d = double(v);
            std::from_chars(buf, r.ptr, d);  // locale-free, unlike strtod
            return d;
        };
        nodes::ViewportCamera c;
        const QVector3D t = viewport_->cameraTarget();
        c.target = {t.x(), t.y(), t.z()};
        c.distance = shortest(viewport_->cameraDistance());
        c.yaw = shortest(viewport_->cameraYaw());
        c.pitch = shortest(viewport_->cameraPitch());
        doc_->setCamera(c);
    });
    connect(doc_, &Document::dirtyChanged, this, &MainWindow::updateTitle);
    connect(doc_, &Document::filePathChanged, this, &MainWindow::updateTitle);
    connect(doc_, &Document::issuesChanged, this, [this] {
        int errors = 0, warnings = 0;
        QStringList lines;
        for (const auto& i : doc_->issues()) {
            (i.severity == nodes::Severity::Error ? errors : warnings)++;
            lines << q(i.toString());
        }
        issuesLabel_->setText(errors + warnings == 0 ? tr("Graph OK")
                                                     : tr("%1 error(s), %2 warning(s)").arg(errors).arg(warnings));
        issuesLabel_->setStyleSheet(errors ? "color: #ff7070;" : (warnings ? "color: #e8b020;" : "color: #70d070;"));
        issuesLabel_->setToolTip(lines.join('\n'));
    });
    connect(timeline_, &Timeline::frameShown, this, [this](quint64 frame, bool cached) {
        frameLabel_->setText(cached ? tr("Frame %1 (cached)").arg(frame) : tr("Frame %1").arg(frame));
    });
    connect(controller_, &app::SimulationController::frameReady, this, [this](quint64 frame) {
        // The first time a preset has run a while, its picture becomes its browser thumbnail.
        if (!thumbnailTaken_ && frame >= 120 && !doc_->filePath().isEmpty() && isVisible() &&
            !presets_->hasThumbnail(doc_->filePath())) {
            thumbnailTaken_ = true;
            QTimer::singleShot(0, this, [this] { captureThumbnail(false); });
        }
    });
    connect(controller_, &app::SimulationController::simulationError, this,
            [this](const QString& m) { statusBar()->showMessage(tr("Simulation: %1").arg(m), 10000); });
    connect(timeline_, &Timeline::playingChanged, this, [this](bool playing) {
        QSignalBlocker b(playAct_);
        playAct_->setChecked(playing);
        playAct_->setText(playing ? tr("Pause") : tr("Play"));
    });
    connect(presets_, &PresetsBrowser::openRequested, this, [this](const QString& p) {
        if (maybeSave()) openFile(p);
    });
    connect(presets_, &PresetsBrowser::saveAsUserPresetRequested, this, &MainWindow::saveAsUserPreset);
    connect(presets_, &PresetsBrowser::refreshThumbnailRequested, this, [this] { captureThumbnail(true); });

    if (options_.autosave) {
        autosave_ = new Autosave(doc_, options_.recoveryRoot.isEmpty() ? recoveryRoot() : options_.recoveryRoot, this);
        autosave_->setIntervalSeconds(QSettings().value("autosaveSeconds", options_.autosaveSeconds).toInt());
        connect(autosave_, &Autosave::autosaved, this,
                [this](const QString&) { statusBar()->showMessage(tr("Autosaved a recovery copy"), 3000); });
        connect(autosave_, &Autosave::autosaveFailed, this,
                [this](const QString& m) { statusBar()->showMessage(tr("Autosave failed: %1").arg(m), 10000); });
        autosave_->start();
    }

    resize(1600, 1000);
    const QByteArray geo = QSettings().value("windowGeometry").toByteArray();
    if (!geo.isEmpty() && options_.autosave) restoreGeometry(geo);
    updateTitle();
    updateRecentMenu();
    Q_EMIT doc_->issuesChanged();
}

MainWindow::~MainWindow() {
    // The viewport outlives this object's members: its last signals (a drag ended by the focus
    // leaving as the window goes) must not reach them.
    if (viewport_) disconnect(viewport_, nullptr, this, nullptr);
    // Children die in creation order; keep the half-destroyed views from talking to each other.
    canvas_->nodeScene()->blockSignals(true);
    doc_->blockSignals(true);
    timeline_->pause();
    timeline_->blockSignals(true);
    controller_->pause();
    if (!viewportProblem_.isEmpty()) delete viewport_;  // it was never put in the window
}

void MainWindow::buildActions() {
    auto make = [this](const QString& text, const QKeySequence& key, auto slot) {
        auto* a = new QAction(text, this);
        if (!key.isEmpty()) a->setShortcut(key);
        connect(a, &QAction::triggered, this, slot);
        return a;
    };
    newAct_ = make(tr("&New"), QKeySequence::New, [this] { newFile(); });
    openAct_ = make(tr("&Open…"), QKeySequence::Open, [this] { openDialog(); });
    saveAct_ = make(tr("&Save"), QKeySequence::Save, [this] { save(); });
    saveAsAct_ = make(tr("Save &As…"), QKeySequence::SaveAs, [this] { saveAs(); });
    exportAct_ = make(tr("Export for &Runtime…"), QKeySequence(tr("Ctrl+E")), [this] { exportRuntime(); });
    bakeAct_ = make(tr("&Bake VDB…"), QKeySequence(tr("Ctrl+B")), [this] { bakeVdb(); });
    flipbookAct_ = make(tr("Export &Flipbook…"), QKeySequence(), [this] { exportFlipbook(); });
    exportAct_->setObjectName("exportRuntimeAction");
    newAct_->setObjectName("newAction");
    bakeAct_->setObjectName("bakeAction");
    flipbookAct_->setObjectName("flipbookAction");
    quitAct_ = make(tr("&Quit"), QKeySequence::Quit, [this] { close(); });
#ifndef PYROGRAPH_HAVE_BAKE
    bakeAct_->setEnabled(false);
    bakeAct_->setToolTip(tr("This build has no OpenVDB bake library"));
#endif
    undoAct_ = doc_->undoStack()->createUndoAction(this, tr("&Undo"));
    undoAct_->setShortcut(QKeySequence::Undo);
    redoAct_ = doc_->undoStack()->createRedoAction(this, tr("&Redo"));
    redoAct_->setShortcuts({QKeySequence::Redo, QKeySequence(tr("Ctrl+Shift+Z"))});
    // Canvas edits only fire while the canvas has focus, so text fields keep their own keys.
    auto canvasAct = [this](const QString& text, const QKeySequence& key, auto slot) {
        auto* a = new QAction(text, this);
        a->setShortcut(key);
        a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        canvas_->addAction(a);
        connect(a, &QAction::triggered, canvas_, slot);
        return a;
    };
    cutAct_ = canvasAct(tr("Cu&t"), QKeySequence::Cut, [this] { canvas_->cutSelection(); });
    copyAct_ = canvasAct(tr("&Copy"), QKeySequence::Copy, [this] { canvas_->copySelection(); });
    pasteAct_ = canvasAct(tr("&Paste"), QKeySequence::Paste, [this] { canvas_->pasteClipboard(); });
    dupAct_ = canvasAct(tr("&Duplicate"), QKeySequence(tr("Ctrl+D")), [this] { canvas_->duplicateSelection(); });
    delAct_ = canvasAct(tr("De&lete"), QKeySequence::Delete, [this] { canvas_->deleteSelection(); });
    muteAct_ = canvasAct(tr("&Mute / Unmute"), QKeySequence(tr("M")), [this] { canvas_->toggleMuteSelection(); });
    addAct_ = canvasAct(tr("&Add Node…"), QKeySequence(tr("Shift+A")), [this] { canvas_->openAddMenu(); });
    frameAllAct_ = canvasAct(tr("Frame &All"), QKeySequence(tr("Home")), [this] { canvas_->frameAll(); });
    frameSelAct_ = canvasAct(tr("Frame &Selected"), QKeySequence(tr("F")), [this] { canvas_->frameSelected(); });
    // Transport through the timeline: on a cached frame it plays and steps the cache.
    playAct_ = make(tr("Play"), QKeySequence(tr("Space")), [this] { timeline_->togglePlay(); });
    playAct_->setCheckable(true);
    playAct_->setObjectName("playAction");
    stepAct_ = make(tr("Step"), QKeySequence(tr("Ctrl+Right")), [this] { timeline_->step(); });
    stepBackAct_ = make(tr("Step Back"), QKeySequence(tr("Ctrl+Left")), [this] { timeline_->stepBack(); });
    stepBackAct_->setToolTip(tr("Show the previous cached frame"));
    stepAct_->setObjectName("stepAction");
    stepBackAct_->setObjectName("stepBackAction");
    resetAct_ = make(tr("Reset"), QKeySequence(tr("Ctrl+R")), [this] {
        if (timeline_->isScrubbed()) timeline_->pause();  // stop the cache's playback; the reset's frame 0 shows live
        controller_->reset();  // its frame 0 reaches the timeline, which shows it and says so
    });
    resetAct_->setObjectName("resetAction");
}

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(newAct_);
    file->addAction(openAct_);
    recentMenu_ = file->addMenu(tr("Open &Recent"));
    file->addSeparator();
    file->addAction(saveAct_);
    file->addAction(saveAsAct_);
    file->addAction(tr("Save as &User Preset…"), this, &MainWindow::saveAsUserPreset);
    file->addSeparator();
    file->addAction(exportAct_);
    file->addAction(bakeAct_);
    file->addAction(flipbookAct_);
    file->addSeparator();
    file->addAction(quitAct_);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    edit->addAction(undoAct_);
    edit->addAction(redoAct_);
    edit->addSeparator();
    edit->addAction(addAct_);
    edit->addAction(cutAct_);
    edit->addAction(copyAct_);
    edit->addAction(pasteAct_);
    edit->addAction(dupAct_);
    edit->addAction(delAct_);
    edit->addAction(muteAct_);
    edit->addSeparator();
    edit->addAction(tr("Rename Graph…"), this, [this] {
        bool ok = false;
        const QString n = QInputDialog::getText(this, tr("Rename graph"), tr("Name"), QLineEdit::Normal,
                                                q(doc_->graph().name), &ok);
        if (ok) doc_->renameGraph(n);
    });
    edit->addAction(tr("Autosave Interval…"), this, [this] {
        if (!autosave_) return;
        bool ok = false;
        const int s = QInputDialog::getInt(this, tr("Autosave"), tr("Seconds between recovery copies"),
                                           autosave_->intervalSeconds(), 5, 3600, 5, &ok);
        if (ok) {
            autosave_->setIntervalSeconds(s);
            QSettings().setValue("autosaveSeconds", s);
        }
    });

    QMenu* view = menuBar()->addMenu(tr("&View"));
    view->addAction(frameAllAct_);
    view->addAction(frameSelAct_);
    view->addAction(tr("Zoom In"), QKeySequence::ZoomIn, this, [this] { canvas_->zoomBy(1.2); });
    view->addAction(tr("Zoom Out"), QKeySequence::ZoomOut, this, [this] { canvas_->zoomBy(1 / 1.2); });
    view->addSeparator();
    QAction* frameParticles = view->addAction(tr("Frame Particles in Viewport"), this, [this] { viewport_->frameScene(); });
    auto* debugGroup = new QActionGroup(this);
    const std::pair<QString, app::DebugView> views[] = {{tr("Shaded"), app::DebugView::None},
                                                        {tr("Debug: Vortons"), app::DebugView::Vortons},
                                                        {tr("Debug: Velocity Slice"), app::DebugView::VelocitySlice}};
    for (const auto& [name, v] : views) {
        QAction* a = view->addAction(name);
        a->setCheckable(true);
        a->setChecked(v == app::DebugView::None);
        debugGroup->addAction(a);
        const app::DebugView dv = v;
        connect(a, &QAction::triggered, this, [this, dv] { viewport_->setDebugView(dv); });
    }
    // Preview resolution and guides: viewer preferences, kept in the settings (not in the preset).
    const ChoiceMenu resolution = addChoiceMenu(
        view, tr("Preview Resolution"), QStringLiteral("previewResolution"),
        tr("Draw the viewport at a fraction of its pixels and scale it up. Automatic lowers the resolution while a "
           "frame takes longer than %1 ms to draw.").arg(app::ViewportWidget::kFrameBudgetMs),
        {{QStringLiteral("auto"), tr("Automatic")},
         {QStringLiteral("1"), tr("Full")},
         {QStringLiteral("0.5"), tr("Half")},
         {QStringLiteral("0.25"), tr("Quarter")}},
        [this](const QString& k) { setPreviewResolution(k); });
    previewResolutionGroup_ = resolution.group;
    setPreviewResolution(QSettings().value("previewResolution", QStringLiteral("auto")).toString());
    // The outlines of emitters and forces over the fire.
    const ChoiceMenu guides = addChoiceMenu(
        view, tr("Guides"), QStringLiteral("guides"),
        tr("Outlines of where emitters emit and where forces act, drawn over the fire in the viewport (not in "
           "flipbooks or thumbnails)."),
        {{QStringLiteral("selected"), tr("Selected Nodes")},
         {QStringLiteral("all"), tr("All Nodes")},
         {QStringLiteral("none"), tr("None")}},
        [this](const QString& k) { setGuides(k); });
    guidesGroup_ = guides.group;
    setGuides(QSettings().value("guides", QStringLiteral("selected")).toString());

    QAction* cellFrame = view->addAction(tr("Flipbook Frame"));
    cellFrame->setObjectName("flipbookFrameAction");
    cellFrame->setCheckable(true);
    cellFrame->setToolTip(tr("Darkens what lies outside a flipbook cell's square, so the effect can be framed "
                             "for Export Flipbook"));
    connect(cellFrame, &QAction::toggled, this, [this](bool on) {
        viewport_->setShowFlipbookFrame(on);
        QSettings().setValue("flipbookFrame", on);
    });
    cellFrame->setChecked(QSettings().value("flipbookFrame", false).toBool());
    QAction* overlay = view->addAction(tr("Statistics Overlay"));
    overlay->setCheckable(true);
    overlay->setChecked(true);
    connect(overlay, &QAction::toggled, this, [this](bool on) { viewport_->setShowOverlay(on); });
    if (!viewportProblem_.isEmpty()) {  // what only the 3D preview does
        for (QAction* a : debugGroup->actions()) a->setEnabled(false);
        for (QAction* a : {frameParticles, overlay, cellFrame, resolution.menu->menuAction(), guides.menu->menuAction()})
            a->setEnabled(false);
    }

    QMenu* sim = menuBar()->addMenu(tr("&Simulation"));
    sim->addAction(playAct_);
    sim->addAction(stepAct_);
    sim->addAction(stepBackAct_);
    sim->addAction(resetAct_);
    sim->addSeparator();
    QAction* loop = sim->addAction(tr("Loop Cache Playback"));
    loop->setObjectName("loopAction");
    loop->setCheckable(true);
    loop->setToolTip(tr("Play from a cached frame starts again at the first cached frame after the newest, "
                        "instead of going on simulating"));
    loop->setChecked(QSettings().value("loopCachePlayback", false).toBool());
    timeline_->setLoop(loop->isChecked());
    connect(loop, &QAction::toggled, this, [this](bool on) {
        timeline_->setLoop(on);
        QSettings().setValue("loopCachePlayback", on);
    });
    QAction* budget = sim->addAction(tr("Cache Budget…"));
    budget->setObjectName("cacheBudgetAction");
    connect(budget, &QAction::triggered, this, [this] {
        bool ok = false;
        const int mb = QInputDialog::getInt(this, tr("Cache budget"),
                                            tr("Memory for the frames the timeline keeps (MB):"),
                                            int(controller_->cache().budget() >> 20), 64, 1 << 20, 256, &ok);
        if (!ok) return;
        controller_->cache().setBudget(std::size_t(mb) << 20);
        timeline_->cacheChanged();
        QSettings().setValue("cacheMegabytes", mb);
    });

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    QAction* guide = help->addAction(tr("&User Guide"), this, [this] { showUserGuide(this); });
    guide->setObjectName("userGuideAction");
    guide->setShortcut(QKeySequence::HelpContents);
    QAction* keys = help->addAction(tr("&Keyboard Shortcuts"), this, [this] {
        QList<QAction*> all;  // in menu order
        for (QAction* m : menuBar()->actions())
            if (m->menu())
                for (QAction* a : m->menu()->actions()) {
                    if (a->menu()) all += a->menu()->actions();
                    else all << a;
                }
        showShortcuts(this, all);
    });
    keys->setObjectName("shortcutsAction");
    QAction* about = help->addAction(tr("&About Pyrograph"), this, [this] { showAbout(this); });
    about->setObjectName("aboutAction");

    QToolBar* tb = addToolBar(tr("Transport"));
    tb->setObjectName("transport");
    tb->addAction(stepBackAct_);
    tb->addAction(playAct_);
    tb->addAction(stepAct_);
    tb->addAction(resetAct_);
    tb->addWidget(frameLabel_);
    tb->addSeparator();
    tb->addAction(addAct_);
    tb->addAction(frameAllAct_);
    tb->addSeparator();
    tb->addAction(saveAct_);
    tb->addAction(exportAct_);
    tb->addAction(bakeAct_);
    tb->addAction(flipbookAct_);
}

void MainWindow::updateTitle() {
    const QString path = doc_->filePath();
    QString name = path.isEmpty() ? tr("untitled") : QFileInfo(path).fileName();
    if (isFactoryPreset(path)) name += tr(" (factory preset, read-only)");
    // Qt shows "*" at the placeholder while the window is modified (and the platform's own
    // mark where it has one).
    setWindowTitle(QStringLiteral("%1[*] — Pyrograph").arg(name));
    setWindowModified(doc_->isDirty());
}

void MainWindow::addRecent(const QString& path) {
    QSettings s;
    QStringList r = s.value("recentFiles").toStringList();
    const QString abs = QFileInfo(path).absoluteFilePath();
    r.removeAll(abs);
    r.prepend(abs);
    while (r.size() > kMaxRecent) r.removeLast();
    s.setValue("recentFiles", r);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
    if (!recentMenu_) return;
    recentMenu_->clear();
    const QStringList r = QSettings().value("recentFiles").toStringList();
    for (const QString& p : r) {
        recentMenu_->addAction(QFileInfo(p).fileName() + "  —  " + QFileInfo(p).absolutePath(), this, [this, p] {
            if (maybeSave()) openFile(p);
        });
    }
    recentMenu_->setEnabled(!r.isEmpty());
    if (!r.isEmpty()) {
        recentMenu_->addSeparator();
        recentMenu_->addAction(tr("Clear List"), this, [this] {
            QSettings().remove("recentFiles");
            updateRecentMenu();
        });
    }
}

bool MainWindow::openFile(const QString& path) {
    if (!openFileReportingErrors(*doc_, path, this)) return false;
    addRecent(path);
    statusBar()->showMessage(tr("Opened %1").arg(path), 4000);
    return true;
}

bool MainWindow::maybeSave() {
    if (!doc_->isDirty()) return true;
    const auto b = QMessageBox::question(this, tr("Unsaved changes"), tr("Save the changes to the graph first?"),
                                         QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (b == QMessageBox::Cancel) return false;
    if (b == QMessageBox::Save) return save();
    return true;
}

bool MainWindow::save() {
    const QString path = doc_->filePath();
    if (path.isEmpty() || isFactoryPreset(path)) return saveAs(userPresetsDir());
    if (!saveFileReportingErrors(*doc_, path, this)) return false;
    addRecent(path);
    statusBar()->showMessage(tr("Saved %1").arg(path), 4000);
    return true;
}

bool MainWindow::saveAs(const QString& suggestedDir) {
    QString dir = suggestedDir;
    if (dir.isEmpty()) dir = doc_->filePath().isEmpty() || isFactoryPreset(doc_->filePath())
                                 ? userPresetsDir() : QFileInfo(doc_->filePath()).absolutePath();
    QString base = q(doc_->graph().name);
    if (base.isEmpty()) base = doc_->filePath().isEmpty() ? tr("untitled") : QFileInfo(doc_->filePath()).completeBaseName();
    QString path = QFileDialog::getSaveFileName(this, tr("Save preset"), QDir(dir).filePath(base + ".json"),
                                                tr("Pyrograph presets (*.json)"));
    if (path.isEmpty()) return false;
    if (!path.endsWith(".json", Qt::CaseInsensitive)) {
        // The dialog asked about replacing the name as typed; the file is the one with ".json".
        path += ".json";
        if (QFileInfo::exists(path) &&
            QMessageBox::question(this, tr("Save preset"),
                                  tr("%1 already exists.\nDo you want to replace it?").arg(QFileInfo(path).fileName()),
                                  QMessageBox::Yes | QMessageBox::No, QMessageBox::No) != QMessageBox::Yes)
            return false;
    }
    if (QFileInfo(QFileInfo(path).absolutePath()).canonicalFilePath() == QFileInfo(factoryPresetsDir()).canonicalFilePath()) {
        QMessageBox::warning(this, tr("Read-only"), tr("Factory presets are read-only. Save your copy elsewhere, "
                                                       "for example in your user presets folder."));
        return false;
    }
    if (!saveFileReportingErrors(*doc_, path, this)) return false;
    addRecent(path);
    presets_->refresh();
    statusBar()->showMessage(tr("Saved %1").arg(path), 4000);
    return true;
}

void MainWindow::saveAsUserPreset() {
    if (saveAs(userPresetsDir())) captureThumbnail(true);
}

void MainWindow::captureThumbnail(bool report) {
    auto say = [&](const QString& why) {
        if (report) statusBar()->showMessage(tr("No thumbnail: %1").arg(why), 8000);
    };
    const QString path = doc_->filePath();
    if (path.isEmpty()) return say(tr("save the graph as a preset first"));
    if (!viewportProblem_.isEmpty()) return say(tr("there is no 3D preview (%1)").arg(viewportProblem_));
    if (!viewport_->isVisible()) return say(tr("the viewport is hidden"));
    const QImage img = viewport_->renderImage(QSize(192, 192), false);
    if (img.isNull()) return say(tr("the viewport could not render (no OpenGL?)"));
    const QString error = presets_->setThumbnail(path, img);
    if (!error.isEmpty()) say(error);
}

void MainWindow::newFile() {
    if (!maybeSave()) return;
    doc_->newGraph();
}

void MainWindow::openDialog() {
    if (!maybeSave()) return;
    const QString start = doc_->filePath().isEmpty() ? factoryPresetsDir() : QFileInfo(doc_->filePath()).absolutePath();
    const QString path = QFileDialog::getOpenFileName(this, tr("Open preset"), start, tr("Pyrograph presets (*.json);;All files (*)"));
    if (!path.isEmpty()) openFile(path);
}

std::optional<nodes::CompiledScene> MainWindow::compileOrExplain(const QString& what) {
    const nodes::CompileResult r = nodes::compile(doc_->graph());
    if (r.scene) return r.scene;
    QStringList lines;
    for (const auto& i : r.issues)
        if (i.severity == nodes::Severity::Error) lines << q(i.toString());
    QMessageBox::warning(this, what, tr("The graph has errors:\n\n%1").arg(lines.join('\n')));
    return std::nullopt;
}

void MainWindow::exportRuntime() {
    const auto scene = compileOrExplain(tr("Export for runtime"));
    if (!scene) return;
    const QString base = doc_->filePath().isEmpty() ? tr("untitled") : QFileInfo(doc_->filePath()).completeBaseName();
    QString path = QFileDialog::getSaveFileName(this, tr("Export for runtime"),
                                                QDir(userPresetsDir()).filePath(base + ".runtime.json"),
                                                tr("Pyrograph runtime (*.runtime.json *.json)"));
    if (path.isEmpty()) return;
    try {
        nodes::writeFileAtomically(std::filesystem::path(path.toStdString()), nodes::exportRuntime(*scene));
        statusBar()->showMessage(tr("Exported %1").arg(path), 5000);
    } catch (const std::exception& e) {
        QMessageBox::critical(this, tr("Export failed"), QString::fromStdString(e.what()));
    }
}

void MainWindow::bakeVdb() {
#ifdef PYROGRAPH_HAVE_BAKE
    const auto scene = compileOrExplain(tr("Bake VDB"));
    if (!scene) return;
    const bool wasPlaying = controller_->isPlaying();
    timeline_->pause();  // the bake runs its own simulation; free the cores for it
    runBakeDialog(*scene, q(doc_->graph().name), this);
    if (wasPlaying) controller_->play();
#else
    QMessageBox::information(this, tr("Bake VDB"), tr("This build has no OpenVDB bake library."));
#endif
}

void MainWindow::exportFlipbook() {
    const auto scene = compileOrExplain(tr("Export flipbook"));
    if (!scene) return;
    if (!viewportProblem_.isEmpty()) {
        QMessageBox::warning(this, tr("Export flipbook"),
                             tr("The flipbook is rendered by the viewport, and there is no 3D preview here: %1. "
                                "Bake to OpenVDB instead, or export on a display with OpenGL 3.3.")
                                 .arg(viewportProblem_));
        return;
    }
    if (!viewport_->isVisible() || !viewport_->context()) {
        QMessageBox::warning(this, tr("Export flipbook"),
                             tr("The flipbook is rendered by the viewport, which has no OpenGL context yet. "
                                "Show the viewport and try again."));
        return;
    }
    // The dialog edits the Output node's flipbook parameters: their declared ranges, the node's values.
    const nodes::NodeDecl* outputDecl = nodes::findNodeType("output");
    auto declaredRange = [outputDecl](QSpinBox* box, const char* id) {
        const nodes::ParamDecl* d = outputDecl ? outputDecl->param(id) : nullptr;
        if (d) box->setRange(int(d->min), int(d->max));
    };
    QDialog dlg(this);
    dlg.setObjectName("flipbookDialog");
    dlg.setWindowTitle(tr("Export flipbook"));
    auto* form = new QFormLayout(&dlg);
    const QString base = doc_->filePath().isEmpty() ? tr("untitled") : QFileInfo(doc_->filePath()).completeBaseName();
    QString folder = QStandardPaths::writableLocation(QStandardPaths::PicturesLocation);
    if (folder.isEmpty()) folder = QDir::homePath();
    auto* fileEdit = new QLineEdit(QDir(folder).filePath(base + "-flipbook.png"));
    fileEdit->setObjectName("flipbookFile");
    auto* browse = new QPushButton(tr("Browse…"));
    auto* fileRow = new QHBoxLayout;
    fileRow->addWidget(fileEdit, 1);
    fileRow->addWidget(browse);
    connect(browse, &QPushButton::clicked, &dlg, [&] {
        const QString p = QFileDialog::getSaveFileName(&dlg, tr("Save sprite sheet"), fileEdit->text(), tr("PNG (*.png)"));
        if (!p.isEmpty()) fileEdit->setText(p);
    });
    auto* rows = new QSpinBox;
    rows->setObjectName("flipbookRows");
    declaredRange(rows, "flipbook_rows");
    rows->setValue(scene->output.flipbookRows);
    auto* cols = new QSpinBox;
    cols->setObjectName("flipbookColumns");
    declaredRange(cols, "flipbook_columns");
    cols->setValue(scene->output.flipbookColumns);
    auto* cell = new QSpinBox;
    cell->setObjectName("flipbookCellSize");
    declaredRange(cell, "flipbook_cell_size");
    cell->setSuffix(" px");
    cell->setValue(scene->output.flipbookCellSize);
    auto* step = new QSpinBox;
    step->setObjectName("flipbookFramesPerCell");
    declaredRange(step, "flipbook_frames_per_cell");
    step->setValue(scene->output.flipbookFramesPerCell);
    step->setToolTip(tr("Simulation frames between two cells of the sheet"));
    auto* warmup = new QSpinBox;
    warmup->setObjectName("flipbookWarmup");
    declaredRange(warmup, "flipbook_warmup");
    warmup->setValue(scene->output.flipbookWarmup);
    warmup->setToolTip(tr("Frames simulated after a reset before the first cell"));
    auto* loop = new QSpinBox;
    loop->setObjectName("flipbookLoop");
    declaredRange(loop, "flipbook_loop");
    loop->setValue(scene->output.flipbookLoop);
    loop->setSpecialValueText(tr("Off"));
    loop->setSuffix(tr(" cells"));
    loop->setToolTip(tr("A looping sheet: the frames that follow the last cell are rendered too and crossfaded into "
                        "the first cells, so the sheet plays round and round without a jump. Off: the sheet ends "
                        "where it ends."));
    auto* transparent = new QCheckBox(tr("Transparent background (alpha)"));
    transparent->setObjectName("flipbookTransparent");
    transparent->setChecked(scene->output.flipbookTransparent);
    // A combo of a declared choice's options, the node's value current.
    auto declaredChoice = [outputDecl](QComboBox* box, const char* id, const QString& current) {
        const nodes::ParamDecl* d = outputDecl ? outputDecl->param(id) : nullptr;
        if (d)
            for (const nodes::EnumOption& o : d->options) box->addItem(q(o.label), q(o.id));
        box->setCurrentIndex(std::max(0, box->findData(current)));
    };
    auto* lighting = new QComboBox;
    lighting->setObjectName("flipbookLighting");
    declaredChoice(lighting, "flipbook_lighting", scene->output.flipbookSixWay ? QStringLiteral("six_way") : QStringLiteral("previewed"));
    transparent->setEnabled(!scene->output.flipbookSixWay);
    lighting->setToolTip(tr("Six-way lightmaps: the smoke lit from the right, top and behind in one sheet (with its "
                            "opacity), from the left, bottom and front in the other (with the flame's emission), so "
                            "a game can light it from any side. They are always transparent."));
    connect(lighting, &QComboBox::currentIndexChanged, transparent,
            [lighting, transparent] { transparent->setEnabled(lighting->currentData().toString() != "six_way"); });
    form->addRow(tr("File"), fileRow);
    form->addRow(tr("Rows"), rows);
    form->addRow(tr("Columns"), cols);
    form->addRow(tr("Cell size"), cell);
    form->addRow(tr("Frames per cell"), step);
    form->addRow(tr("Warm-up frames"), warmup);
    form->addRow(tr("Loop crossfade"), loop);
    auto* motion = new QCheckBox(tr("Motion vectors (one more sheet)"));
    motion->setObjectName("flipbookMotion");
    motion->setToolTip(tr("Also writes NAME-motion.png: how far the effect moves on screen from each cell to the "
                          "next, measured from the simulation, so a game can blend the cells smoothly instead of "
                          "cross-fading them. Red is the motion to the right, green the motion up or down (below), "
                          "0.5 none, alpha the coverage; the status bar and the PNG's MotionScale text give the "
                          "scale of the full range, in cells."));
    motion->setChecked(scene->output.flipbookMotion);
    auto* green = new QComboBox;
    green->setObjectName("flipbookMotionGreen");
    declaredChoice(green, "flipbook_motion_green", scene->output.flipbookMotionGreenUp ? QStringLiteral("up") : QStringLiteral("down"));
    green->setToolTip(tr("Which way of the texture's vertical a motion vector's green channel counts: the engine's "
                         "texture space"));
    green->setEnabled(motion->isChecked());
    connect(motion, &QCheckBox::toggled, green, &QWidget::setEnabled);
    form->addRow(tr("Lighting"), lighting);
    form->addRow(QString(), transparent);
    form->addRow(QString(), motion);
    form->addRow(tr("Motion vectors"), green);
    auto* remembered = new QLabel(tr("These settings are the Output node's: the export keeps them in the preset."));
    remembered->setStyleSheet("color: #a0a0a8;");
    form->addRow(remembered);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    buttons->setObjectName("flipbookButtons");
    buttons->button(QDialogButtonBox::Ok)->setText(tr("Export"));
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &dlg, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    if (dlg.exec() != QDialog::Accepted) return;
    QString path = fileEdit->text().trimmed();
    if (path.isEmpty()) {
        QMessageBox::warning(this, tr("Export flipbook"), tr("Choose a file for the sprite sheet."));
        return;
    }
    if (!path.endsWith(".png", Qt::CaseInsensitive)) path += ".png";

    FlipbookJob job;
    job.path = path;
    job.layout = FlipbookLayout{rows->value(), cols->value(), QSize(cell->value(), cell->value())};
    job.framesPerCell = step->value();
    job.warmup = warmup->value();
    job.loop = loop->value();
    job.sixWay = lighting->currentData().toString() == "six_way";
    job.transparent = transparent->isChecked();
    job.motion = motion->isChecked();
    job.greenUp = green->currentData().toString() != "down";
    if (const QString problem = job.problem(); !problem.isEmpty()) {
        QMessageBox::warning(this, tr("Export flipbook"), problem);
        return;
    }

    QProgressDialog pd(tr("Rendering flipbook…"), tr("Cancel"), 0, job.progressTotal(), this);
    pd.setObjectName("flipbookProgress");
    pd.setWindowModality(Qt::WindowModal);
    pd.setMinimumDuration(0);
    pd.setAutoClose(false);
    pd.setAutoReset(false);
    // Up at once, modal, with its Cancel: QProgressDialog would only start its show timer at
    // setValue(minimum), and the loop's first value is past it.
    pd.setValue(0);
    pd.show();
    const FlipbookResult result = renderFlipbook(*scene, job, [&pd](int done, const QString& what) {
        if (!what.isEmpty()) pd.setLabelText(what);
        pd.setValue(done);
        QApplication::processEvents();
        return !pd.wasCanceled();
    });
    pd.close();
    if (result.cancelled) {
        statusBar()->showMessage(tr("Flipbook cancelled; nothing written"), 5000);
        return;
    }
    if (!result.written) {
        if (result.writeFailed) QMessageBox::critical(this, tr("Export flipbook"), result.problem);
        else QMessageBox::warning(this, tr("Export flipbook"), result.problem);
        return;
    }
    // The sheets are written: the choices become the Output node's flipbook parameters, as one
    // undo step (a cancelled or failed export changes nothing).
    if (const nodes::Node* output = activeOutput()) doc_->setParams(q(output->id), job.outputParams(), tr("Flipbook settings"));
    statusBar()->showMessage(result.summary, 12000);
}

MainWindow::FlipbookResult MainWindow::renderFlipbook(const nodes::CompiledScene& scene, const FlipbookJob& job,
                                                      const std::function<bool(int, const QString&)>& progress) {
    FlipbookResult result;
    auto fail = [&result](const QString& why) {
        result.problem = why + "\n" + tr("No sprite sheet was written.");
        return result;
    };
    if (!viewportProblem_.isEmpty())
        return fail(tr("The flipbook is rendered by the viewport, and there is no 3D preview here: %1.").arg(viewportProblem_));
    if (!viewport_->isVisible() || !viewport_->context())
        return fail(tr("The flipbook is rendered by the viewport, which has no OpenGL context yet."));
    if (const QString problem = job.problem(); !problem.isEmpty()) return fail(problem);
    const FlipbookLayout& layout = job.layout;
    const int framesPerCell = job.framesPerCell, warm = job.warmup, crossfade = job.loop;
    const bool sixWay = job.sixWay, alpha = job.sixWay || job.transparent, withMotion = job.motion;
    const GreenAxis greenAxis = job.greenUp ? GreenAxis::Up : GreenAxis::Down;
    const QStringList paths = job.paths();
    // From one cell to the next: framesPerCell frames of the solver's time step.
    const float cellInterval = float(framesPerCell) * scene.simulation.solver.timeStep;
    const bool wasPlaying = controller_->isPlaying();
    timeline_->pause();  // and the cache's playback, which would swap the frame on screen
    controller_->setTracerVelocityWanted(withMotion);
    controller_->setScene(scene, true);
    const int rendered = layout.frames() + crossfade;  // the loop's crossfade renders the frames after the sheet
    std::vector<QImage> frames, negativeFrames;  // the second only for six-way lightmaps
    std::vector<MotionField> motionFields;       // only with motion vectors
    QString failure;
    bool cancelled = !progress(0, tr("Warming up…"));
    int done = 0;
    // Warm-up in slices so that the progress stays live and a cancel is heard.
    while (failure.isEmpty() && !cancelled && done < warm) {
        const int n = std::min(10, warm - done);
        if (!controller_->runFramesBlocking(n)) failure = tr("The simulation failed during the warm-up.");
        done += n;
        cancelled = !progress(done, QString());
    }
    for (int i = 0; failure.isEmpty() && !cancelled && i < rendered; ++i) {
        cancelled = !progress(done, i < layout.frames() ? tr("Rendering cell %1 of %2…").arg(i + 1).arg(layout.frames())
                                                        : tr("Rendering loop frame %1 of %2…").arg(i + 1 - layout.frames()).arg(crossfade));
        if (cancelled) break;
        if (!controller_->runFramesBlocking(framesPerCell)) {
            failure = tr("The simulation failed at cell %1.").arg(i + 1);
            break;
        }
        // Render the frame just stepped, not whatever the viewport last received.
        const std::shared_ptr<const app::FrameSnapshot> snapshot = controller_->latest();
        if (!snapshot) {
            failure = tr("The simulation gave no frame for cell %1.").arg(i + 1);
            break;
        }
        if (withMotion) {
            const QVector3D right = viewport_->cameraAxes().right;
            try {
                motionFields.push_back(motionField(
                    *snapshot, [this, &layout](const pyro::Vec3& x) { return viewport_->project(x, layout.cell); },
                    {right.x(), right.y(), right.z()}, layout.cell, cellInterval));
            } catch (const std::bad_alloc&) {
                failure = tr("Not enough memory for the motion vectors of cell %1: choose fewer or smaller cells.").arg(i + 1);
                break;
            }
        }
        if (sixWay) {
            const app::ViewportWidget::CameraAxes axes = viewport_->cameraAxes();
            auto vec = [](const QVector3D& v) { return pyro::Vec3{v.x(), v.y(), v.z()}; };
            const auto directions = sixWayLightDirections(vec(axes.right), vec(axes.up), vec(axes.forward));
            std::array<QImage, 6> lit;
            for (std::size_t k = 0; k < directions.size(); ++k) {
                viewport_->setSnapshot(lightChannelSnapshot(*snapshot, directions[k]));
                lit[k] = viewport_->renderImage(layout.cell, true);
            }
            viewport_->setSnapshot(emissionSnapshot(*snapshot));
            const QImage emission = viewport_->renderImage(layout.cell, true);
            viewport_->setSnapshot(snapshot);  // the viewport goes on showing the fire as it is
            if (emission.isNull() || std::any_of(lit.begin(), lit.end(), [](const QImage& m) { return m.isNull(); })) {
                failure = tr("The viewport could not render cell %1.").arg(i + 1);
                break;
            }
            SixWayCell packed = packSixWay(lit, emission);
            frames.push_back(std::move(packed.positive));
            negativeFrames.push_back(std::move(packed.negative));
        } else {
            viewport_->setSnapshot(snapshot);
            QImage img = viewport_->renderImage(layout.cell, alpha);
            if (img.isNull()) {
                failure = tr("The viewport could not render cell %1.").arg(i + 1);
                break;
            }
            frames.push_back(std::move(img));
        }
        done += framesPerCell;
        cancelled = !progress(done, QString());
    }
    controller_->setTracerVelocityWanted(false);
    if (wasPlaying) controller_->play();
    if (!failure.isEmpty()) return fail(failure);
    if (cancelled || int(frames.size()) < rendered) {
        result.cancelled = true;
        return result;
    }
    std::vector<QImage> sheets;
    try {
        if (crossfade > 0) {
            frames = loopFrames(frames, layout.frames(), crossfade);
            if (sixWay) negativeFrames = loopFrames(negativeFrames, layout.frames(), crossfade);
            if (withMotion) {
                std::vector<MotionField> looped(motionFields.begin(), motionFields.begin() + layout.frames());
                for (int i = 0; i < crossfade; ++i)
                    looped[std::size_t(i)] = blendMotion(motionFields[std::size_t(layout.frames() + i)], motionFields[std::size_t(i)],
                                                         float(i) / float(crossfade));
                motionFields = std::move(looped);
            }
        }
        sheets.push_back(composeSpriteSheet(frames, layout));
        if (sixWay) sheets.push_back(composeSpriteSheet(negativeFrames, layout));
        if (withMotion) {
            result.motionScale = motionScale(motionFields);
            std::vector<QImage> cells;
            for (const MotionField& f : motionFields)
                cells.push_back(encodeMotion(f, result.motionScale > 0.0f ? result.motionScale : 1.0f, greenAxis));
            QImage sheet = composeSpriteSheet(cells, layout);
            sheet.setText(QStringLiteral("MotionScale"), QString::number(double(result.motionScale), 'g', 6));
            sheet.setText(QStringLiteral("MotionGreen"), job.greenUp ? QStringLiteral("up") : QStringLiteral("down"));
            sheets.push_back(std::move(sheet));
        }
    } catch (const std::bad_alloc&) {
        return fail(tr("Not enough memory to put the sheets together: choose fewer or smaller cells."));
    }
    if (std::any_of(sheets.begin(), sheets.end(), [](const QImage& m) { return m.isNull(); }))
        return fail(tr("Not enough memory for a sheet this large: choose fewer or smaller cells."));
    // QSaveFile writes a temporary beside each target and renames it over the old file on commit.
    for (int k = 0; k < int(sheets.size()); ++k) {
        QSaveFile out(paths[k]);
        if (!out.open(QIODevice::WriteOnly) || !sheets[k].save(&out, "PNG") || !out.commit()) {
            out.cancelWriting();
            result.writeFailed = true;
            result.problem = tr("Could not write %1: %2").arg(paths[k], out.errorString());
            if (k == 1) result.problem += tr("\n%1 was written; the sheets after it were not.").arg(paths[0]);
            if (k > 1) result.problem += tr("\n%1 were written; the sheets after them were not.").arg(paths.mid(0, k).join(tr(" and ")));
            return result;
        }
    }
    result.written = true;
    const QString motionNote =
        withMotion ? tr("; motion vectors scaled by %1 cells").arg(double(result.motionScale), 0, 'g', 4) : QString();
    const QString loopNote = crossfade > 0 ? tr("; loops with a %1-cell crossfade").arg(crossfade) : QString();
    result.summary = tr("Wrote %1 (%2 × %3 cells of %4 px)%5%6")
                         .arg(paths.join(tr(" and ")))
                         .arg(layout.columns)
                         .arg(layout.rows)
                         .arg(layout.cell.width())
                         .arg(motionNote, loopNote);
    return result;
}

void MainWindow::schedulePush(bool reset) {
    pushReset_ = pushReset_ || reset;
    if (pushPending_) return;
    pushPending_ = true;
    // Coalesce the bursts of one edit (a paste, a slider drag) into one compile.
    // A pushSceneNow() in between (the screenshot path, tests) has sent the graph already.
    QTimer::singleShot(0, this, [this] {
        if (pushPending_) pushSceneNow(pushReset_);
    });
}

void MainWindow::pushSceneNow(bool reset) {
    pushPending_ = false;
    pushReset_ = false;
    const nodes::CompileResult r = nodes::compile(doc_->graph());
    if (!r.scene) {
        // Keep this graph's last good scene running; the badges and status bar say what is wrong.
        // A new graph that has never compiled shows nothing: an empty scene, a new run.
        QString first;
        for (const auto& i : r.issues)
            if (i.severity == nodes::Severity::Error) {
                first = q(i.toString());
                break;
            }
        if (!previewIsThisGraphs_) {
            controller_->setScene(nodes::CompiledScene{}, true);
            statusBar()->showMessage(tr("Nothing to preview until the graph compiles: %1").arg(first), 8000);
        } else {
            statusBar()->showMessage(tr("Preview not updated: %1").arg(first), 8000);
        }
        return;
    }
    previewIsThisGraphs_ = true;
    controller_->setScene(*r.scene, reset);
    timeline_->setFramePeriodMs(int(std::lround(1000.0 * app::SimulationController::previewFramePeriodSeconds(*r.scene))));
}

bool MainWindow::startSession(const QString& file, bool offerRecoveryFirst) {
    const bool recovered = offerRecoveryFirst && offerRecovery();
    if (!recovered && !file.isEmpty()) openFile(file);
    return recovered;
}

bool MainWindow::offerRecovery() {
    const QString root = options_.recoveryRoot.isEmpty() ? recoveryRoot() : options_.recoveryRoot;
    auto stale = Autosave::findStale(root);
    for (const auto& s : stale) {
        QMessageBox box(QMessageBox::Question, tr("Recover unsaved work?"),
                        tr("Pyrograph did not close normally. A recovery copy from %1 was found.")
                            .arg(QLocale().toString(s.savedAt.toLocalTime(), QLocale::ShortFormat)),
                        QMessageBox::NoButton, this);
        box.setObjectName("recoveryBox");
        box.setInformativeText(s.originalPath.isEmpty() ? tr("It was an unsaved graph.")
                                                        : tr("It was editing %1. That file was not changed.").arg(s.originalPath));
        QPushButton* recover = box.addButton(tr("Recover"), QMessageBox::AcceptRole);
        recover->setObjectName("recoverButton");
        box.addButton(tr("Discard"), QMessageBox::DestructiveRole)->setObjectName("discardButton");
        QPushButton* later = box.addButton(tr("Later"), QMessageBox::RejectRole);
        later->setObjectName("laterButton");
        box.setDefaultButton(recover);
        box.exec();
        if (box.clickedButton() == later || !box.clickedButton()) continue;
        if (box.clickedButton() == recover) {
            try {
                const nodes::Graph g = nodes::loadPresetFile(std::filesystem::path(s.graphFile.toStdString()));
                doc_->setGraph(g, s.originalPath);
                doc_->setForcedDirty(true);  // the recovered work is not on disk yet
                // Until the user saves, the recovered work lives only in the old session's copy:
                // write it into this session's recovery file before dropping the old one, so a
                // second crash right now does not lose it.
                if (!autosave_ || autosave_->saveNow()) Autosave::discard(s);
                statusBar()->showMessage(tr("Recovered. Save to keep it."), 8000);
                return true;
            } catch (const std::exception& e) {
                QMessageBox::warning(this, tr("Recovery failed"), QString::fromStdString(e.what()));
                continue;
            }
        }
        Autosave::discard(s);
    }
    return false;
}

QImage MainWindow::renderScreenshot(int frames, bool frameParticles) {
    pushSceneNow(true);
    if (frames > 0 && controller_->runFramesBlocking(frames)) viewport_->setSnapshot(controller_->latest());
    // Let the viewport take the latest frame, fit the camera to it, and the layouts settle.
    for (int i = 0; i < 5; ++i) {
        QApplication::processEvents();
        QThread::msleep(10);
    }
    if (frameParticles) viewport_->frameScene();
    viewport_->update();
    for (int i = 0; i < 5; ++i) {
        QApplication::processEvents();
        QThread::msleep(20);
    }
    QImage shot = grab().toImage().convertToFormat(QImage::Format_ARGB32);
    if (viewport_->isVisible()) {
        const QImage gl = viewport_->grabFramebuffer();
        if (!gl.isNull()) {
            QPainter p(&shot);
            const QPoint at = viewport_->mapTo(this, QPoint(0, 0));
            p.drawImage(QRect(at, viewport_->size()), gl);
        }
    }
    return shot;
}

void MainWindow::setGuides(const QString& choice) {
    guides_ = choice == QLatin1String("all") || choice == QLatin1String("none") ? choice : QStringLiteral("selected");
    for (QAction* a : guidesGroup_->actions()) a->setChecked(a->data().toString() == guides_);
    updateGuides();
}

void MainWindow::updateGuides() {
    std::vector<float> lines;
    bool keyLight = false;
    if (guides_ != QLatin1String("none")) {
        const QStringList selected = canvas_->nodeScene()->selectedNodeIds();
        const nodes::Graph& g = doc_->graph();
        for (const nodes::Node& n : g.nodes()) {
            const bool isSelected = selected.contains(q(n.id));
            if (n.muted || (guides_ == QLatin1String("selected") && !isSelected)) continue;
            const std::string& type = n.decl().type;
            if (type == "output") keyLight = true;
            if (type != "emitter" && type != "initial_shape" && type != "vortex" && type != "turbulence") continue;
            // What the node itself compiles to: its declaration is the one source of its shape.
            nodes::CompileContext ctx{g, {}, {}, {}};
            n.decl().compile(n, ctx);
            const pyro::SimulationDesc& d = ctx.scene.simulation;
            for (const auto& e : d.emitters) app::addEmitterGuide(lines, e, app::emitterGuideColor(isSelected));
            for (const auto& sh : d.initialShapes) app::addInitialShapeGuide(lines, sh, app::emitterGuideColor(isSelected));
            for (const auto& v : d.vortexForces) app::addVortexGuide(lines, v, app::forceGuideColor(isSelected));
            for (const auto& t : d.turbulences) app::addTurbulenceGuide(lines, t, app::forceGuideColor(isSelected));
        }
    }
    viewport_->setGuideLines(std::move(lines));
    viewport_->setShowKeyLightGuide(keyLight);
    const nodes::Node* output = activeOutput();
    viewport_->setEditedKeyLight(output ? output->getVec3("key_light_direction") : pyro::Vec3{});
}

const nodes::Node* MainWindow::activeOutput() const {
    // The one the compiler reads (nodes/src/compile.cpp): the first that is not muted.
    for (const nodes::Node& n : doc_->graph().nodes())
        if (n.type == "output" && !n.muted) return &n;
    return nullptr;
}

void MainWindow::connectKeyLightDrag() {
    connect(viewport_, &app::ViewportWidget::keyLightDragStarted, this, [this] {
        const nodes::Node* output = activeOutput();
        keyLightNode_ = output ? q(output->id) : QString();
        keyLightMerge_ = Document::nextMergeId();
        if (keyLightNode_.isEmpty())
            statusBar()->showMessage(tr("The key light is the Output node's: add one to turn it"), 6000);
    });
    connect(viewport_, &app::ViewportWidget::keyLightDragged, this, [this](QVector3D d) {
        if (keyLightNode_.isEmpty()) return;
        QString reason;
        settingKeyLight_ = true;
        // Every step of one drag merges into one undo step.
        const bool ok = doc_->setParam(keyLightNode_, QStringLiteral("key_light_direction"),
                                       nodes::ParamValue(pyro::Vec3{d.x(), d.y(), d.z()}), keyLightMerge_, &reason);
        settingKeyLight_ = false;
        if (!ok) statusBar()->showMessage(tr("Key light not turned: %1").arg(reason), 6000);
    });
    connect(viewport_, &app::ViewportWidget::keyLightDragFinished, this, [this] {
        keyLightMerge_ = 0;
        keyLightNode_.clear();
    });
    // An undo, a redo or another edit in the middle of a drag ends it: its next move would
    // otherwise write over what the undo gave back, and merge into the wrong step.
    connect(doc_->undoStack(), &QUndoStack::indexChanged, this, [this] {
        if (!settingKeyLight_) viewport_->endKeyLightDrag();
    });
    connect(doc_, &Document::graphReset, this, [this] { viewport_->endKeyLightDrag(); });
}

void MainWindow::setPreviewResolution(const QString& choice) {
    // A scale of the menu's, or else automatic ("auto", or a setting edited by hand).
    const bool automatic = choice != QLatin1String("1") && choice != QLatin1String("0.5") &&
                           choice != QLatin1String("0.25");
    const double scale = automatic ? 1.0 : choice.toDouble();
    if (automatic) {
        viewport_->setRenderScale(1.0);
        viewport_->setAutoRenderScale(true);
    } else {
        viewport_->setRenderScale(scale);
    }
    const QString key = automatic ? QStringLiteral("auto") : choice;
    for (QAction* a : previewResolutionGroup_->actions()) a->setChecked(a->data().toString() == key);
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (!maybeSave()) {
        e->ignore();
        return;
    }
    timeline_->pause();  // the cache's playback too, which would start the simulation at its end
    if (options_.autosave) QSettings().setValue("windowGeometry", saveGeometry());
    if (autosave_) autosave_->finishCleanly();
    e->accept();
}

}  // namespace pyro::editor
