// SimulationController: one std::thread owns the pyro::Simulation. The GUI thread only posts
// commands under a small mutex and reads the last published snapshot (a shared_ptr swapped under
// a second mutex that is held for a pointer copy only). Stepping, error handling and the
// snapshot copy all happen on the worker.
#include "simulation_controller.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>

#include "pyrograph/core/parallel.h"

namespace pyro::app {

namespace {
using Clock = std::chrono::steady_clock;
}

struct SimulationController::Worker {
    SimulationController* owner = nullptr;

    // ---- commands, guarded by `m` ----
    mutable std::mutex m;
    std::condition_variable wake;      // the worker waits for commands here
    std::condition_variable progress;  // runFramesBlocking waits for steps here
    std::optional<pyro::nodes::CompiledScene> pendingScene;
    bool pendingReset = false;
    bool quit = false;
    bool playing = false;
    int stepRequests = 0;
    int threads = 0;
    bool threadsChanged = false;
    std::uint64_t stepsDone = 0;   // steps completed since the controller was made
    std::uint64_t failures = 0;    // scene or step errors since the controller was made
    std::uint64_t cancels = 0;     // cancelQueuedSteps calls (runFramesBlocking gives up)
    std::uint64_t sceneRevision = 0;  // raised for each scene taken and each reset (worker)
    bool simulationExists = false;
    bool sceneInFlight = false;   // the worker has taken a pending scene and is building it
    bool velocityWanted = false;  // copy the velocity grid into snapshots (velocity-slice view)
    bool tracerVelocityWanted = false;  // copy the tracers' velocities (flipbook motion vectors)
    bool republish = false;       // publish the current frame again (it now needs the velocity)
    std::thread::id workerId;

    // ---- published, read by any thread ----
    mutable std::mutex snapshotMutex;
    std::shared_ptr<const FrameSnapshot> latest;
    std::atomic<std::uint64_t> frame{0};
    FrameCache cache;  // every published frame, for the timeline (thread-safe itself)

    // ---- worker-thread only ----
    std::unique_ptr<pyro::Simulation> sim;
    std::vector<pyro::nodes::RenderLayer> layers;
    pyro::nodes::Lighting lighting;
    double framePeriodS = 1.0 / 60.0;
    double lastSimMs = 0.0;
    bool copyTracerVelocity = false;  // tracerVelocityWanted, as read at the top of the loop
    std::unique_ptr<pyro::ThreadLimit> threadLimit;

    std::thread thread;

    void run();
    void fail(const QString& message, bool stopPlaying);
    void publish(bool withVelocity);
};

void SimulationController::Worker::fail(const QString& message, bool stopPlaying) {
    bool wasPlaying = false;
    {
        std::lock_guard lk(m);
        ++failures;
        if (stopPlaying) {
            wasPlaying = playing;
            playing = false;
            stepRequests = 0;
        }
    }
    progress.notify_all();
    Q_EMIT owner->simulationError(message);
    if (wasPlaying) Q_EMIT owner->playingChanged(false);
}

// Copies, caches and publishes the current frame; a failure (e.g. std::bad_alloc copying a huge
// frame) stops playing and is reported like any other.
void SimulationController::Worker::publish(bool withVelocity) {
    std::shared_ptr<const FrameSnapshot> snap;
    try {
        snap = SimulationController::makeSnapshot(*sim, layers, lighting, lastSimMs, withVelocity, sceneRevision,
                                                  copyTracerVelocity);
        cache.add(snap);
    } catch (const std::exception& e) {
        fail(QStringLiteral("Could not copy the frame: %1").arg(QString::fromUtf8(e.what())), true);
        return;
    }
    frame.store(snap->frame);
    {
        std::lock_guard lk(snapshotMutex);
        latest = snap;
    }
    Q_EMIT owner->frameReady(quint64(snap->frame));
}

void SimulationController::Worker::run() {
    Clock::time_point nextFrame = Clock::now();
    for (;;) {
        std::optional<pyro::nodes::CompiledScene> scene;
        bool doReset = false, doStep = false, requestedStep = false, doRepublish = false, withVelocity = false;
        int newThreads = -1;
        {
            std::unique_lock lk(m);
            auto commandWaiting = [&] {
                return quit || pendingScene || pendingReset || threadsChanged || republish || stepRequests > 0;
            };
            if (playing && sim) {
                wake.wait_until(lk, nextFrame, commandWaiting);
            } else {
                wake.wait(lk, [&] { return commandWaiting() || (playing && (sim || pendingScene)); });
            }
            if (quit) return;
            if (pendingScene) {
                scene = std::move(pendingScene);
                pendingScene.reset();
                sceneInFlight = true;
            }
            doReset = pendingReset;
            pendingReset = false;
            doRepublish = republish;
            republish = false;
            withVelocity = velocityWanted;
            copyTracerVelocity = tracerVelocityWanted;
            if (threadsChanged) {
                newThreads = threads;
                threadsChanged = false;
            }
            if (stepRequests > 0) {
                --stepRequests;
                doStep = requestedStep = true;
            } else if (playing && Clock::now() >= nextFrame) {
                doStep = true;
            }
        }

        if (newThreads >= 0) {
            threadLimit.reset();
            if (newThreads > 0) threadLimit = std::make_unique<pyro::ThreadLimit>(newThreads);
        }

        bool changed = false;
        bool stepped = false;  // counted in stepsDone only once its frame is published
        if (scene) {
            layers = scene->layers;
            lighting = scene->output.lighting;
            framePeriodS = SimulationController::previewFramePeriodSeconds(*scene);
            try {
                if (!sim || doReset) {
                    sim = std::make_unique<pyro::Simulation>(scene->simulation);
                    doReset = false;  // a fresh simulation is already at its start
                } else {
                    sim->updateDescription(scene->simulation);
                }
                changed = true;
                ++sceneRevision;
            } catch (const std::exception& e) {
                fail(QStringLiteral("The scene was not accepted: %1").arg(QString::fromUtf8(e.what())), !sim);
            }
            std::lock_guard lk(m);
            simulationExists = bool(sim);
            sceneInFlight = false;
        }
        if (doReset && sim) {
            try {
                sim->reset();
                changed = true;
                ++sceneRevision;
            } catch (const std::exception& e) {
                fail(QStringLiteral("Reset failed: %1").arg(QString::fromUtf8(e.what())), true);
            }
        }
        if (doStep && changed && sim) {
            // A new scene or a reset is published before the step that follows it, so that its
            // first frame (the initial shapes) is seen and cached like every other.
            publish(withVelocity);
        }
        if (doStep) {
            if (!sim) {
                std::lock_guard lk(m);
                stepRequests = 0;
                ++failures;  // nothing to step: wake runFramesBlocking with a failure
            } else {
                const auto t0 = Clock::now();
                try {
                    sim->step();
                    lastSimMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
                    changed = stepped = true;
                } catch (const std::exception& e) {
                    fail(QStringLiteral("Simulation step failed: %1").arg(QString::fromUtf8(e.what())), true);
                }
                if (!requestedStep) {
                    // Pace to the scene's frame rate; if a step takes longer than a frame, run flat out
                    // instead of accumulating a backlog.
                    const auto period = std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(framePeriodS));
                    nextFrame += period;
                    const auto now = Clock::now();
                    if (nextFrame < now - period) nextFrame = now;
                }
            }
        }
        {
            std::lock_guard lk(m);
            if (!playing) nextFrame = Clock::now();
        }
        if ((changed || doRepublish) && sim) publish(withVelocity);
        if (stepped) {
            // After publish(): when runFramesBlocking returns, latest() holds the last frame it
            // asked for (the flipbook and --screenshot render it straight away).
            std::lock_guard lk(m);
            ++stepsDone;
        }
        progress.notify_all();
    }
}

SimulationController::SimulationController(QObject* parent) : QObject(parent), w_(std::make_unique<Worker>()) {
    w_->owner = this;
    w_->thread = std::thread([this] { w_->run(); });
    std::lock_guard lk(w_->m);
    w_->workerId = w_->thread.get_id();
}

SimulationController::~SimulationController() {
    {
        std::lock_guard lk(w_->m);
        w_->quit = true;
    }
    w_->wake.notify_all();
    w_->progress.notify_all();
    if (w_->thread.joinable()) w_->thread.join();
}

void SimulationController::setScene(const pyro::nodes::CompiledScene& scene, bool resetSimulation) {
    {
        std::lock_guard lk(w_->m);
        w_->pendingScene = scene;
        if (resetSimulation) w_->pendingReset = true;
    }
    w_->wake.notify_all();
}

void SimulationController::play() {
    bool changed;
    {
        std::lock_guard lk(w_->m);
        changed = !w_->playing;
        w_->playing = true;
    }
    w_->wake.notify_all();
    if (changed) Q_EMIT playingChanged(true);
}

void SimulationController::pause() {
    bool changed;
    {
        std::lock_guard lk(w_->m);
        changed = w_->playing;
        w_->playing = false;
    }
    w_->wake.notify_all();
    if (changed) Q_EMIT playingChanged(false);
}

void SimulationController::stepOnce() {
    pause();
    {
        std::lock_guard lk(w_->m);
        ++w_->stepRequests;
    }
    w_->wake.notify_all();
}

void SimulationController::cancelQueuedSteps() {
    {
        std::lock_guard lk(w_->m);
        w_->stepRequests = 0;
        ++w_->cancels;
    }
    w_->progress.notify_all();
}

void SimulationController::reset() {
    {
        std::lock_guard lk(w_->m);
        w_->pendingReset = true;
    }
    w_->wake.notify_all();
}

bool SimulationController::isPlaying() const {
    std::lock_guard lk(w_->m);
    return w_->playing;
}

void SimulationController::setThreads(int threads) {
    {
        std::lock_guard lk(w_->m);
        w_->threads = std::max(0, threads);
        w_->threadsChanged = true;
    }
    w_->wake.notify_all();
}

std::shared_ptr<const FrameSnapshot> SimulationController::latest() const {
    std::lock_guard lk(w_->snapshotMutex);
    return w_->latest;
}

bool SimulationController::runFramesBlocking(int frames, int timeoutMs) {
    if (frames <= 0) return true;
    std::unique_lock lk(w_->m);
    // A scene that is pending, or that the worker is building, will step once it exists.
    if (!w_->simulationExists && !w_->pendingScene && !w_->sceneInFlight) return false;
    const std::uint64_t target = w_->stepsDone + std::uint64_t(frames);
    const std::uint64_t failuresBefore = w_->failures, cancelsBefore = w_->cancels;
    w_->stepRequests += frames;
    w_->wake.notify_all();
    const bool ok = w_->progress.wait_for(lk, std::chrono::milliseconds(std::max(0, timeoutMs)), [&] {
        return w_->stepsDone >= target || w_->failures != failuresBefore || w_->cancels != cancelsBefore || w_->quit;
    });
    const bool reached = ok && w_->stepsDone >= target;
    if (!reached) w_->stepRequests = 0;  // do not keep stepping after a timeout or failure
    return reached;
}

std::uint64_t SimulationController::frame() const { return w_->frame.load(); }

FrameCache& SimulationController::cache() { return w_->cache; }
const FrameCache& SimulationController::cache() const { return w_->cache; }

std::thread::id SimulationController::workerThreadId() const {
    std::lock_guard lk(w_->m);
    return w_->workerId;
}

bool SimulationController::hasSimulation() const {
    std::lock_guard lk(w_->m);
    return w_->simulationExists;
}

void SimulationController::setVelocityWanted(bool wanted) {
    {
        std::lock_guard lk(w_->m);
        if (w_->velocityWanted == wanted) return;
        w_->velocityWanted = wanted;
        if (wanted) w_->republish = true;  // the frame on screen was copied without it
    }
    w_->wake.notify_all();
}

void SimulationController::setTracerVelocityWanted(bool wanted) {
    std::lock_guard lk(w_->m);
    w_->tracerVelocityWanted = wanted;
}

double SimulationController::previewFramePeriodSeconds(const pyro::nodes::CompiledScene& scene) {
    const int fps = scene.output.previewFps;
    const float dt = scene.simulation.solver.timeStep;
    return fps > 0 ? 1.0 / double(fps) : (dt > 0.0f ? double(dt) : 1.0 / 60.0);
}

std::shared_ptr<const FrameSnapshot> SimulationController::makeSnapshot(
    const pyro::Simulation& sim, const std::vector<pyro::nodes::RenderLayer>& layers,
    const pyro::nodes::Lighting& lighting, double simMs,
    bool withVelocity, std::uint64_t sceneRevision, bool withTracerVelocity) {
    auto s = std::make_shared<FrameSnapshot>();
    s->sceneRevision = sceneRevision;
    const pyro::Diagnostics& d = sim.diagnostics();
    s->diagnostics = d;
    s->frame = d.frame;
    const pyro::Tracers& t = sim.tracers();
    s->tracerPosition = t.position;
    s->tracerFuel = t.fuel;
    s->tracerFlame = t.flame;
    s->tracerSmoke = t.smoke;
    s->tracerTemperature = t.temperature;
    if (withTracerVelocity) s->tracerVelocity = t.velocity;
    const pyro::Vortons& v = sim.vortons();
    s->vortonPosition = v.position;
    s->vortonVorticity = v.vorticity;
    s->bodies = sim.bodies();
    // Only the velocity-slice view reads the grid: copying it asks the simulation to compute the
    // points it left out (Simulation::velocityGrid), so frames without that view skip it.
    if (withVelocity) s->velocity = sim.velocityGrid();
    s->layers = layers;
    s->lighting = lighting;
    s->simMs = d.stepMs > 0.0 ? d.stepMs : simMs;
    return s;
}

}  // namespace pyro::app
