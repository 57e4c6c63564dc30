// pyrograph-viewport-bench: frames per second of the viewport drawing N tracers in the seed's
// three layers (a synthetic campfire snapshot, so the figure does not depend on the solver).
//
//   xvfb-run -a -s "-screen 0 1600x1000x24" pyrograph-viewport-bench [--tracers 262144]
//        [--size 1280x720] [--frames 60] [--scale 0.5 | --auto] [--triangles] [--png out.png]
//        [--grab frame.png]
//
// --triangles draws every sprite as a triangle, as the widget does when a sprite outgrows the
// largest point (ViewportWidget::setPointSprites(false)): the design before point sprites.
// --scale draws at that preview resolution (ViewportWidget::setRenderScale), scaled up to the
// window; --auto lets the widget choose it (setAutoRenderScale), and the scale it settled on is
// printed after the draw measurement. --png writes renderImage() (always full resolution);
// --grab writes the widget's own frame, as drawn at the preview resolution.
//
// Three measurements, each over --frames frames:
//   draw     the same prepared frame redrawn (GL fill/vertex cost only);
//   stream   a new snapshot every frame: worker sort + GUI upload + draw, measured serially;
//   orbit    the camera turns every frame, forcing a re-sort of the same snapshot.
// and one of prepareFrame alone (no GL), with the layers' self-shadowing and without it (the
// ambient share at 1: the design before self-shadowing), alternately, the best of three each.
#include <QApplication>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QTest>

#include <chrono>
#include <ctime>
#include <thread>
#include <cstdio>
#include <vector>

#include "frame_prep.h"
#include "synthetic_fire.h"
#include "viewport_widget.h"

using namespace pyro::app;
using Clock = std::chrono::steady_clock;

namespace {
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// CPU time of the whole process (GUI, preparer and llvmpipe's raster threads), ms. On a shared,
// loaded machine this is the honest cost; wall time there mostly measures other people's work.
double processCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

void finish(ViewportWidget& w) {
    w.makeCurrent();
    w.context()->functions()->glFinish();
    w.doneCurrent();
}

// Waits for the worker's sort, then paints once so the result is uploaded. With `events` false
// (the stream row) no events are processed meanwhile, so the update that setSnapshot posted
// does not paint the previous frame as well: each frame is then painted once, as in the other
// rows.
bool waitPrepared(ViewportWidget& w, bool events = true) {
    for (int i = 0; i < 100000 && w.preparing(); ++i) {
        if (events) QCoreApplication::processEvents();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));  // do not spin: CPU time is measured
    }
    if (events) QCoreApplication::processEvents();
    (void)w.grabFramebuffer();  // forces paintGL (repaint() may be coalesced away)
    return w.preparationIdle();
}
}  // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    std::size_t tracers = 262144;
    QSize size(1280, 720);
    int frames = 60;
    double scale = 1.0;
    QString png, grab;
    const QStringList args = app.arguments();
    const bool automatic = args.contains(QStringLiteral("--auto"));
    const bool triangles = args.contains(QStringLiteral("--triangles"));  // sprites never as points
    for (int i = 1; i + 1 < args.size(); ++i) {
        if (args[i] == "--tracers") tracers = args[++i].toULongLong();
        else if (args[i] == "--frames") frames = std::max(1, args[++i].toInt());
        else if (args[i] == "--png") png = args[++i];
        else if (args[i] == "--grab") grab = args[++i];
        else if (args[i] == "--scale") scale = args[++i].toDouble();
        else if (args[i] == "--size") {
            const QStringList wh = args[++i].split('x');
            if (wh.size() == 2) size = QSize(wh[0].toInt(), wh[1].toInt());
        }
    }

    ViewportWidget w;
    w.setShowOverlay(false);
    w.setRenderScale(scale);
    w.setAutoRenderScale(automatic);
    w.setPointSprites(!triangles);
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
    (void)w.grabFramebuffer();  // forces paintGL (repaint() may be coalesced away)
    finish(w);

    std::printf("renderer: %s\n", qPrintable(w.stats().glRenderer));
    std::printf("tracers: %zu, layers: %d, drawn tracers: %zu in %zu sprites (%s), window %dx%d, drawn at %dx%d (scale %.2f)\n",
                tracers, w.stats().layers, w.stats().drawnTracers, w.stats().drawnSprites,
                w.stats().pointSprites ? "points" : "triangles", size.width(), size.height(),
                w.stats().renderSize.width(), w.stats().renderSize.height(), w.renderScale());

    // draw: redraw the uploaded frame.
    double gpuSum = 0.0;
    int gpuN = 0;
    auto t0 = Clock::now();
    double repaintMs = 0.0, paintGlMs = 0.0;
    double c0 = processCpuMs();
    for (int f = 0; f < frames; ++f) {
        const auto a = Clock::now();
        (void)w.grabFramebuffer();  // forces paintGL (repaint() may be coalesced away)
        repaintMs += ms(a, Clock::now());
        paintGlMs += w.stats().cpuMs;
        finish(w);
        if (w.stats().gpuMs > 0) { gpuSum += w.stats().gpuMs; ++gpuN; }
    }
    std::printf("         paint+readback %.2f ms of which paintGL %.2f ms\n", repaintMs / frames, paintGlMs / frames);
    auto t1 = Clock::now();
    const double drawMs = ms(t0, t1) / frames;
    double cpu = (processCpuMs() - c0) / frames;
    std::printf("draw   : %7.2f ms/frame wall  %6.2f fps wall | %7.2f ms CPU/frame (all threads)\n", drawMs,
                1000.0 / drawMs, cpu);
    if (automatic)
        std::printf("         automatic preview resolution: scale %.2f, drawn at %dx%d\n", w.renderScale(),
                    w.stats().renderSize.width(), w.stats().renderSize.height());

    // stream: a new snapshot each frame, the sort waited for (serial upper bound on cost).
    double prepSum = 0.0, uploadSum = 0.0;
    t0 = Clock::now();
    c0 = processCpuMs();
    for (int f = 0; f < frames; ++f) {
        w.setSnapshot(snaps[std::size_t(f + 1) % snaps.size()]);
        if (!waitPrepared(w, /*events=*/false)) {  // sorts on the worker, then paints (upload + draw)
            std::fprintf(stderr, "stream: frame %d was not prepared\n", f);
            return 1;
        }
        finish(w);
        prepSum += w.stats().prepMs;
        uploadSum += w.stats().uploadMs;
    }
    t1 = Clock::now();
    const double streamMs = ms(t0, t1) / frames;
    cpu = (processCpuMs() - c0) / frames;
    std::printf("stream : %7.2f ms/frame wall  %6.2f fps wall | %7.2f ms CPU/frame (worker sort+cull %.2f ms wall, GUI upload %.2f ms)\n",
                streamMs, 1000.0 / streamMs, cpu, prepSum / frames, uploadSum / frames);

    // prep: prepareFrame alone, with and without the self-shadowing.
    {
        std::vector<std::shared_ptr<const FrameSnapshot>> unshadowed;
        for (const auto& snap : snaps) {
            auto copy = std::make_shared<FrameSnapshot>(*snap);
            copy->lighting.ambient = 1.0f;  // full light in the shadows: prepareFrame skips them
            unshadowed.push_back(copy);
        }
        const ViewKey view{{0.0f, 1.0f, 4.0f}, pyro::normalized(pyro::Vec3{0.0f, -0.2f, -1.0f})};
        auto mean = [&](const std::vector<std::shared_ptr<const FrameSnapshot>>& set) {
            const auto a = Clock::now();
            for (const auto& snap : set) (void)prepareFrame(snap, view, {});
            return ms(a, Clock::now()) / double(set.size());
        };
        double with = 1e300, without = 1e300;
        for (int round = 0; round < 3; ++round) {
            with = std::min(with, mean(snaps));
            without = std::min(without, mean(unshadowed));
        }
        std::printf("prep   : %7.2f ms/frame with self-shadowing, %7.2f without (%.2fx)\n", with, without,
                    with / without);
    }

    // orbit: the camera turns 2 degrees a frame; the GUI never waits for the re-sort.
    t0 = Clock::now();
    c0 = processCpuMs();
    const QVector3D target = w.cameraTarget();
    const float dist = w.cameraDistance();
    for (int f = 0; f < frames; ++f) {
        w.setCamera(target, dist, 25.0f + 2.0f * float(f), 12.0f);
        // One paint a frame: events are not processed here, so the update that setCamera posted
        // does not paint as well (the paint takes whatever sort the worker has finished).
        (void)w.grabFramebuffer();  // forces paintGL (repaint() may be coalesced away)
        finish(w);
    }
    t1 = Clock::now();
    const double orbitMs = ms(t0, t1) / frames;
    cpu = (processCpuMs() - c0) / frames;
    std::printf("orbit  : %7.2f ms/frame wall  %6.2f fps wall | %7.2f ms CPU/frame (re-sort on the worker)\n", orbitMs,
                1000.0 / orbitMs, cpu);

    if (!grab.isEmpty()) {
        w.setCamera(target, dist, 25.0f, 12.0f);
        QCoreApplication::processEvents();
        w.grabFramebuffer().save(grab);
        std::printf("wrote %s\n", qPrintable(grab));
    }
    if (!png.isEmpty()) {
        w.setCamera(target, dist, 25.0f, 12.0f);
        const QImage img = w.renderImage(size, false);
        img.save(png);
        std::printf("wrote %s\n", qPrintable(png));
    }
    return 0;
}
