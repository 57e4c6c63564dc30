// pyrograph-viewport-bench: frames per second of the viewport drawing N tracers in the seed's
// three layers (a synthetic campfire snapshot, so the figure does not depend on the solver).
//
//   xvfb-run -a -s "-screen 0 1600x1000x24" pyrograph-viewport-bench [--tracers 262144]
//        [--size 1280x720] [--frames 60] [--png out.png]
//
// Three measurements, each over --frames frames:
//   draw     the same prepared frame redrawn (GL fill/vertex cost only);
//   stream   a new snapshot every frame: worker sort + GUI upload + draw, measured serially;
//   orbit    the camera turns every frame, forcing a re-sort of the same snapshot.
#include <QApplication>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QTest>

#include <chrono>
#include <cstdio>
#include <vector>

#include "frame_prep.h"
#include "synthetic_fire.h"
#include "viewport_widget.h"

using namespace pyro::app;
using Clock = std::chrono::steady_clock;

namespace {
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

void finish(ViewportWidget& w) {
    w.makeCurrent();
    w.context()->functions()->glFinish();
    w.doneCurrent();
}

bool waitPrepared(ViewportWidget& w) {
    for (int i = 0; i < 20000 && !w.preparationIdle(); ++i) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 1);
        if (w.preparationIdle()) break;
        w.repaint();
    }
    return w.preparationIdle();
}
}  // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    std::size_t tracers = 262144;
    QSize size(1280, 720);
    int frames = 60;
    QString png;
    const QStringList args = app.arguments();
    for (int i = 1; i + 1 < args.size(); ++i) {
        if (args[i] == "--tracers") tracers = args[++i].toULongLong();
        else if (args[i] == "--frames") frames = std::max(1, args[++i].toInt());
        else if (args[i] == "--png") png = args[++i];
        else if (args[i] == "--size") {
            const QStringList wh = args[++i].split('x');
            if (wh.size() == 2) size = QSize(wh[0].toInt(), wh[1].toInt());
        }
    }

    ViewportWidget w;
    w.setShowOverlay(false);
    w.resize(size);
    w.show();
    if (!QTest::qWaitForWindowExposed(&w) || !w.stats().glOk) {
        std::fprintf(stderr, "no OpenGL 3.3 core context (run under xvfb-run)\n");
        return 1;
    }
    std::vector<std::shared_ptr<const FrameSnapshot>> snaps;
    for (int k = 0; k < 4; ++k) snaps.push_back(makeSyntheticFire(tracers, 1, 0.1 * k));
    w.setSnapshot(snaps[0]);
    w.frameScene();
    waitPrepared(w);
    w.repaint();
    finish(w);

    std::printf("renderer: %s\n", qPrintable(w.stats().glRenderer));
    std::printf("tracers: %zu, layers: %d, drawn tracers: %zu, window %dx%d\n", tracers, w.stats().layers,
                w.stats().drawnTracers, size.width(), size.height());

    // draw: redraw the uploaded frame.
    double gpuSum = 0.0;
    int gpuN = 0;
    auto t0 = Clock::now();
    for (int f = 0; f < frames; ++f) {
        w.repaint();
        finish(w);
        if (w.stats().gpuMs > 0) { gpuSum += w.stats().gpuMs; ++gpuN; }
    }
    auto t1 = Clock::now();
    const double drawMs = ms(t0, t1) / frames;
    std::printf("draw   : %7.2f ms/frame  %6.2f fps   (GL timer %.2f ms)\n", drawMs, 1000.0 / drawMs,
                gpuN ? gpuSum / gpuN : -1.0);

    // stream: a new snapshot each frame, the sort waited for (serial upper bound on cost).
    double prepSum = 0.0, uploadSum = 0.0;
    t0 = Clock::now();
    for (int f = 0; f < frames; ++f) {
        w.setSnapshot(snaps[std::size_t(f + 1) % snaps.size()]);
        waitPrepared(w);
        w.repaint();
        finish(w);
        prepSum += w.stats().prepMs;
        uploadSum += w.stats().uploadMs;
    }
    t1 = Clock::now();
    const double streamMs = ms(t0, t1) / frames;
    std::printf("stream : %7.2f ms/frame  %6.2f fps   (worker sort+cull %.2f ms, GUI upload %.2f ms)\n", streamMs,
                1000.0 / streamMs, prepSum / frames, uploadSum / frames);

    // orbit: the camera turns 2 degrees a frame; the GUI never waits for the re-sort.
    t0 = Clock::now();
    const QVector3D target = w.cameraTarget();
    const float dist = w.cameraDistance();
    for (int f = 0; f < frames; ++f) {
        w.setCamera(target, dist, 25.0f + 2.0f * float(f), 12.0f);
        QCoreApplication::processEvents();
        w.repaint();
        finish(w);
    }
    t1 = Clock::now();
    const double orbitMs = ms(t0, t1) / frames;
    std::printf("orbit  : %7.2f ms/frame  %6.2f fps   (sort on the worker, overlapped)\n", orbitMs, 1000.0 / orbitMs);

    if (!png.isEmpty()) {
        w.setCamera(target, dist, 25.0f, 12.0f);
        const QImage img = w.renderImage(size, false);
        img.save(png);
        std::printf("wrote %s\n", qPrintable(png));
    }
    return 0;
}
