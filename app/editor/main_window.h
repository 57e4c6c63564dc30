// The editor's main window: viewport and node canvas in a splitter, inspector and presets in
// docks, transport controls, the File menu (new/open/save/recent/export/bake/flipbook),
// autosave with crash recovery, and the --screenshot renderer.
#pragma once

#include <QMainWindow>
#include <QPointer>
#include <functional>
#include <optional>

#include "flipbook.h"
#include "pyrograph/nodes/compile.h"

class QLabel;
class QAction;
class QMenu;
class QActionGroup;
class QSplitter;

namespace pyro::app {
class ViewportWidget;
class SimulationController;
}  // namespace pyro::app

namespace pyro::editor {

class Document;
class NodeCanvasView;
class Inspector;
class PresetsBrowser;
class Autosave;
class Timeline;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    struct Options {
        bool autosave = true;          // off for --screenshot
        int autosaveSeconds = 60;
        QString recoveryRoot;          // empty: app_paths recoveryRoot()
    };
    explicit MainWindow(const Options& options, QWidget* parent = nullptr);
    ~MainWindow() override;

    Document* document() const { return doc_; }
    NodeCanvasView* canvas() const { return canvas_; }
    Inspector* inspector() const { return inspector_; }
    app::ViewportWidget* viewport() const { return viewport_; }
    // Why the 3D preview is off (no OpenGL 3.3 on this display), or empty when it is on. When it
    // is off, viewport() still exists but is never shown, and a notice stands in its place.
    QString viewportProblem() const { return viewportProblem_; }
    app::SimulationController* controller() const { return controller_; }
    Timeline* timeline() const { return timeline_; }

    bool openFile(const QString& path);  // shows a dialog and keeps the graph on failure
    // After a crash: offers the stale autosave (if any). Returns true if one was recovered.
    bool offerRecovery();
    // What main() does once the window is up: offer recovery (unless told not to) and, if
    // nothing was recovered, open `file` (if not empty). Returns true if work was recovered.
    bool startSession(const QString& file, bool offerRecoveryFirst);
    Autosave* autosave() const { return autosave_; }
    // Steps `frames` frames, then renders the whole window (GL viewport composited in).
    // frameParticles: fit the camera to the particles first (else the camera stays as it is: the
    // file's, --saved-camera).
    QImage renderScreenshot(int frames, bool frameParticles = true);
    // Renders a flipbook of the compiled `scene` through the viewport (which must be shown, with
    // its OpenGL context) and writes its sheets atomically: Export Flipbook without the dialog,
    // and `pyrograph --flipbook`. The preview restarts for it and goes on from there.
    // progress(framesDone, what) is called as it goes (`what` empty when only the count moved),
    // out of job.progressTotal(); returning false cancels. Nothing in the graph changes.
    struct FlipbookResult {
        bool written = false, cancelled = false;
        bool writeFailed = false; // rendered, but a file could not be written (a full disk, a bad folder)
        QString problem;          // why nothing (or not every sheet) was written
        QString summary;          // "Wrote …", when written
        float motionScale = 0.0f; // cells, with motion vectors
    };
    FlipbookResult renderFlipbook(const nodes::CompiledScene& scene, const FlipbookJob& job,
                                  const std::function<bool(int, const QString&)>& progress);
    // Compiles the graph now and sends it to the simulation.
    void pushSceneNow(bool reset);
    // The viewport's preview resolution: "auto" (ViewportWidget::setAutoRenderScale) or a scale
    // ("1", "0.5", "0.25"); checks the matching View > Preview Resolution item. The menu's items
    // also remember the choice in the settings.
    void setPreviewResolution(const QString& choice);

protected:
    void closeEvent(QCloseEvent* e) override;

private:
    void buildActions();
    void buildMenus();
    void updateTitle();
    void updateRecentMenu();
    void addRecent(const QString& path);
    bool maybeSave();
    bool save();
    bool saveAs(const QString& suggestedDir = {});
    void newFile();
    void openDialog();
    void exportRuntime();
    void bakeVdb();
    void exportFlipbook();
    void saveAsUserPreset();
    // The viewport's picture becomes the open preset's browser thumbnail; with `report`, the
    // status bar says why when there is none.
    void captureThumbnail(bool report);
    void schedulePush(bool reset);
    std::optional<nodes::CompiledScene> compileOrExplain(const QString& what);

    Options options_;
    Document* doc_;
    NodeCanvasView* canvas_;
    Inspector* inspector_;
    PresetsBrowser* presets_;
    app::SimulationController* controller_;
    app::ViewportWidget* viewport_;
    QString viewportProblem_;
    Timeline* timeline_;
    Autosave* autosave_ = nullptr;
    QSplitter* splitter_;
    QLabel* frameLabel_;
    QLabel* issuesLabel_;
    QMenu* recentMenu_ = nullptr;
    QActionGroup* previewResolutionGroup_ = nullptr;
    QActionGroup* guidesGroup_ = nullptr;
    // The viewport's guide lines for the emitters and forces the View ▸ Guides choice shows.
    void updateGuides();
    // Ctrl+drag in the viewport turns the key light: the viewport's drag signals become one undo
    // step of the active Output node's Key light direction.
    void connectKeyLightDrag();
    const nodes::Node* activeOutput() const;  // the Output node the scene's lighting comes from
    void setGuides(const QString& choice);  // "selected", "all" or "none"
    QString guides_ = QStringLiteral("selected");
    QString keyLightNode_;  // the Output node a key-light drag is turning ("" when none)
    int keyLightMerge_ = 0;
    bool settingKeyLight_ = false;  // the drag's own setParam is on the stack
    // False from a new graph (File ▸ New, Open, a recovery) until it first compiles: the preview
    // then shows nothing rather than the previous document's fire.
    bool previewIsThisGraphs_ = false;
    bool pushPending_ = false, pushReset_ = false;
    bool thumbnailTaken_ = false;

    QAction *newAct_, *openAct_, *saveAct_, *saveAsAct_, *exportAct_, *bakeAct_, *flipbookAct_, *quitAct_;
    QAction *undoAct_, *redoAct_, *cutAct_, *copyAct_, *pasteAct_, *dupAct_, *delAct_, *muteAct_, *addAct_;
    QAction *frameAllAct_, *frameSelAct_, *playAct_, *stepAct_, *stepBackAct_, *resetAct_;
};

}  // namespace pyro::editor
