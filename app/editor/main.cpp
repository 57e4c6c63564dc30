// pyrograph [FILE] [--screenshot OUT.png --frames N [--size WxH] [--saved-camera]]
#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QImage>
#include <QSurfaceFormat>
#include <QThread>
#include <QTimer>
#include <cstdio>

#include "app_paths.h"
#include "document.h"
#include "main_window.h"
#include "node_canvas.h"
#include "simulation_controller.h"
#include "viewport_widget.h"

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
    cli.addOptions({shotOpt, framesOpt, sizeOpt, selectOpt, noRecoveryOpt, savedCameraOpt});
    cli.process(app);

    const QStringList args = cli.positionalArguments();
    QString file = args.isEmpty() ? pyro::editor::defaultPresetFile() : args.front();
    const bool screenshot = cli.isSet(shotOpt);

    pyro::editor::MainWindow::Options opt;
    opt.autosave = !screenshot;
    pyro::editor::MainWindow w(opt);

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
        if (!file.isEmpty()) {
            QString error;
            if (!w.document()->load(file, &error)) {
                std::fprintf(stderr, "pyrograph: %s\n", qPrintable(error));
                return 1;
            }
        }
        // Screenshots show the preview at full resolution, whatever the user's setting.
        w.setPreviewResolution(QStringLiteral("1"));
        w.resize(width, height);
        w.show();
        // Wait until the window is laid out and the GL viewport has a context.
        for (int i = 0; i < 200 && w.viewportProblem().isEmpty() && !(w.isVisible() && w.viewport()->context()); ++i) {
            QApplication::processEvents();
            QThread::msleep(10);
        }
        for (int i = 0; i < 10; ++i) QApplication::processEvents();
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
