// pyrograph [FILE] [--screenshot OUT.png --frames N [--size WxH] [--saved-camera]] [--flipbook OUT.png]
#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QImage>
#include <QSurfaceFormat>
#include <QThread>
#include <QTimer>
#include <algorithm>
#include <cstdio>

#include "app_paths.h"
#include "document.h"
#include "main_window.h"
#include "node_canvas.h"
#include "pyrograph/nodes/compile.h"
#include "simulation_controller.h"
#include "viewport_widget.h"

namespace {

// Shows the window with `file` open and waits until the viewport has its OpenGL context (or is
// known to have none). Returns false, having said why, when the file does not open.
bool openAndShow(pyro::editor::MainWindow& w, const QString& file, int width, int height) {
    if (!file.isEmpty()) {
        QString error;
        if (!w.document()->load(file, &error)) {
            std::fprintf(stderr, "pyrograph: %s\n", qPrintable(error));
            return false;
        }
    }
    w.resize(width, height);
    w.show();
    for (int i = 0; i < 200 && w.viewportProblem().isEmpty() && !(w.isVisible() && w.viewport()->context()); ++i) {
        QApplication::processEvents();
        QThread::msleep(10);
    }
    for (int i = 0; i < 10; ++i) QApplication::processEvents();  // the file's camera, the layouts
    return true;
}

// pyrograph FILE --flipbook OUT.png: the Export Flipbook of the file's own settings, headless but
// for the window (run it under xvfb-run on a machine without a display).
int renderFlipbook(pyro::editor::MainWindow& w, const QString& file, const QString& out) {
    if (file.isEmpty()) {
        std::fprintf(stderr, "pyrograph: error: --flipbook needs a preset, and none was given or found\n");
        return 2;
    }
    if (!openAndShow(w, file, 1280, 800)) return 1;
    if (!w.viewportProblem().isEmpty()) {
        std::fprintf(stderr, "pyrograph: %s: error: the flipbook is rendered by the 3D preview, and there is none here: %s\n",
                     qPrintable(file), qPrintable(w.viewportProblem()));
        return 1;
    }
    const pyro::nodes::CompileResult compiled = pyro::nodes::compile(w.document()->graph());
    if (!compiled.scene) {
        for (const auto& issue : compiled.issues)
            if (issue.severity == pyro::nodes::Severity::Error)
                std::fprintf(stderr, "pyrograph: %s: error: %s\n", qPrintable(file), issue.toString().c_str());
        return 1;
    }
    const pyro::editor::FlipbookJob job = pyro::editor::FlipbookJob::fromOutput(compiled.scene->output, out);
    if (const QString problem = job.problem(); !problem.isEmpty()) {
        std::fprintf(stderr, "pyrograph: %s: error: its flipbook settings cannot make %s: %s\n", qPrintable(file),
                     qPrintable(out), qPrintable(problem));
        return 2;
    }
    int lastTenth = -1;
    const int total = std::max(1, job.progressTotal());
    const auto result = w.renderFlipbook(*compiled.scene, job, [&](int done, const QString&) {
        const int tenth = 10 * done / total;
        if (tenth != lastTenth) std::fprintf(stderr, "pyrograph: flipbook %d%%\n", 10 * tenth);
        lastTenth = tenth;
        QApplication::processEvents();
        return true;
    });
    if (!result.written) {
        std::fprintf(stderr, "pyrograph: %s: error: %s\n", qPrintable(out), qPrintable(result.problem));
        return 1;
    }
    std::printf("pyrograph: %s\n", qPrintable(result.summary));
    w.hide();
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    QSurfaceFormat::setDefaultFormat(pyro::app::ViewportWidget::surfaceFormat());
    QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
    QApplication app(argc, argv);
    QApplication::setOrganizationName("Pyrograph");
    QApplication::setApplicationName("pyrograph");
    QApplication::setApplicationVersion("0.1.0");

    QCommandLineParser cli;
    cli.setApplicationDescription("Pyrograph: author fire and smoke as a node graph.");
    cli.addHelpOption();
    cli.addVersionOption();
    cli.addPositionalArgument("file", "Preset to open (default: presets/campfire.json).", "[FILE]");
    QCommandLineOption shotOpt("screenshot", "Render the whole window to OUT.png after N frames and exit.", "OUT.png");
    QCommandLineOption framesOpt("frames", "Frames to simulate before the screenshot (default 60).", "N", "60");
    QCommandLineOption sizeOpt("size", "Window size for the screenshot (default 1600x1000).", "WxH", "1600x1000");
    QCommandLineOption selectOpt("select", "Select this node (its parameters show in the inspector).", "NODE");
    QCommandLineOption noRecoveryOpt("no-recovery", "Do not offer to recover a crashed session.");
    QCommandLineOption savedCameraOpt("saved-camera",
                                      "With --screenshot: look through the file's saved camera instead of framing the particles.");
    QCommandLineOption flipbookOpt("flipbook",
                                   "Render the file's flipbook to OUT.png (its Output node's Flipbook settings, through its "
                                   "saved camera) and exit.",
                                   "OUT.png");
    cli.addOptions({shotOpt, framesOpt, sizeOpt, selectOpt, noRecoveryOpt, savedCameraOpt, flipbookOpt});
    cli.process(app);

    const QStringList args = cli.positionalArguments();
    QString file = args.isEmpty() ? pyro::editor::defaultPresetFile() : args.front();
    const bool screenshot = cli.isSet(shotOpt), flipbook = cli.isSet(flipbookOpt);

    pyro::editor::MainWindow::Options opt;
    opt.autosave = !screenshot && !flipbook;
    pyro::editor::MainWindow w(opt);

    if (flipbook && screenshot) {
        std::fprintf(stderr, "pyrograph: error: --flipbook and --screenshot: choose one\n");
        return 2;
    }
    if (flipbook) return renderFlipbook(w, file, cli.value(flipbookOpt));

    if (screenshot) {
        bool okFrames = false;
        const int frames = cli.value(framesOpt).toInt(&okFrames);
        const QStringList wh = cli.value(sizeOpt).split('x');
        int width = 0, height = 0;
        if (wh.size() == 2) {
            width = wh[0].toInt();
            height = wh[1].toInt();
        }
        if (!okFrames || frames < 0 || width < 320 || height < 240) {
            std::fprintf(stderr, "pyrograph: bad --frames or --size (want N >= 0 and WxH of at least 320x240)\n");
            return 2;
        }
        // Screenshots show the preview at full resolution, whatever the user's setting.
        w.setPreviewResolution(QStringLiteral("1"));
        if (!openAndShow(w, file, width, height)) return 1;
        if (cli.isSet(selectOpt)) w.canvas()->nodeScene()->selectNodes({cli.value(selectOpt)});
        w.canvas()->frameAll();
        const bool savedCamera = cli.isSet(savedCameraOpt);
        if (!savedCamera) w.viewport()->frameScene();
        const QImage img = w.renderScreenshot(frames, !savedCamera);
        const QString out = cli.value(shotOpt);
        if (img.isNull() || !img.save(out)) {
            std::fprintf(stderr, "pyrograph: could not write %s\n", qPrintable(out));
            return 1;
        }
        std::printf("pyrograph: wrote %s (%dx%d) after %d frames\n", qPrintable(out), img.width(), img.height(), frames);
        w.hide();
        return 0;
    }

    w.show();
    w.startSession(file, !cli.isSet(noRecoveryOpt));
    if (cli.isSet(selectOpt)) w.canvas()->nodeScene()->selectNodes({cli.value(selectOpt)});
    w.controller()->play();
    return app.exec();
}
