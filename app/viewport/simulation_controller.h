// Runs a core::Simulation on a worker thread. The GUI never waits on it: it posts commands
// and reads the latest published FrameSnapshot (an immutable shared_ptr swapped atomically).
#pragma once

#include <QObject>
#include <QString>
#include <memory>
#include <thread>
#include <vector>

#include "frame_cache.h"
#include "pyrograph/core/simulation.h"
#include "pyrograph/nodes/scene.h"

namespace pyro::app {

// What the viewport draws, copied out of the simulation after each frame.
struct FrameSnapshot {
    std::uint64_t frame = 0;
    // Counts the scenes the controller has been given and its resets: two snapshots with the
    // same revision are frames of one run under one scene (a live edit or a reset raises it;
    // publishing a frame again with its velocity grid does not).
    std::uint64_t sceneRevision = 0;
    pyro::Diagnostics diagnostics;
    // Tracers, structure of arrays (positions m, fractions, temperature K).
    std::vector<pyro::Vec3> tracerPosition;
    std::vector<float> tracerFuel, tracerFlame, tracerSmoke, tracerTemperature;
    // m/s, by tracer; empty unless setTracerVelocityWanted (a flipbook's motion vectors).
    std::vector<pyro::Vec3> tracerVelocity;
    std::vector<pyro::Vec3> vortonPosition, vortonVorticity;
    std::vector<pyro::BodyState> bodies;
    pyro::UniformGrid<pyro::Vec3> velocity;  // for the velocity-slice debug view (empty unless asked for)
    std::vector<pyro::nodes::RenderLayer> layers;
    pyro::nodes::Lighting lighting;
    double simMs = 0.0;  // wall time of the last step
};

class SimulationController : public QObject {
    Q_OBJECT
public:
    explicit SimulationController(QObject* parent = nullptr);
    ~SimulationController() override;

    // Replace the scene. resetSimulation=false keeps particles (live tuning).
    void setScene(const pyro::nodes::CompiledScene& scene, bool resetSimulation);
    void play();
    void pause();
    void stepOnce();
    // Drops the steps requested and not yet started (stepOnce, runFramesBlocking, which then
    // returns false); the one running finishes and is published.
    void cancelQueuedSteps();
    void reset();
    bool isPlaying() const;
    void setThreads(int threads);

    std::shared_ptr<const FrameSnapshot> latest() const;
    // Blocks until `frames` frames are stepped and published (for --screenshot, the flipbook and
    // tests): when it returns true, latest() holds the last of them.
    bool runFramesBlocking(int frames, int timeoutMs = 600000);

    // Added by the viewport owner -------------------------------------------------------
    // Frames stepped since the last construction/reset of the simulation (GUI-safe read).
    std::uint64_t frame() const;
    // Every frame published since the last reset, within the cache's budget: the timeline's
    // frames (FrameCache). Each publish adds its snapshot before frameReady is emitted.
    FrameCache& cache();
    const FrameCache& cache() const;
    // The id of the worker thread that steps the simulation (tests: it is not the GUI's).
    std::thread::id workerThreadId() const;
    // True once a scene has been accepted and a Simulation built from it.
    bool hasSimulation() const;

    // Whether snapshots carry the velocity grid (the velocity-slice view; off by default, as
    // the whole grid costs a second solve of the points no particle reads). Turning it on
    // publishes the current frame again with the grid.
    void setVelocityWanted(bool wanted);
    // Whether snapshots carry the tracers' velocities (off by default: 12 bytes a tracer in every
    // cached frame). The flipbook export turns it on for its motion vectors. Frames published
    // from then on carry them.
    void setTracerVelocityWanted(bool wanted);

    // Seconds between two preview frames of `scene`: its Output node's preview rate, else its
    // time step, else 1/60 s. The worker paces live play by it; the timeline plays the cache by it.
    static double previewFramePeriodSeconds(const pyro::nodes::CompiledScene& scene);

    // Builds a snapshot of `sim` (worker-side copy; also used by tools that step on their own).
    static std::shared_ptr<const FrameSnapshot> makeSnapshot(const pyro::Simulation& sim,
                                                             const std::vector<pyro::nodes::RenderLayer>& layers,
                                                             const pyro::nodes::Lighting& lighting, double simMs, bool withVelocity = true,
                                                             std::uint64_t sceneRevision = 0, bool withTracerVelocity = false);

Q_SIGNALS:
    void frameReady(quint64 frame);
    void simulationError(const QString& message);
    void playingChanged(bool playing);

private:
    struct Worker;
    std::unique_ptr<Worker> w_;
};

}  // namespace pyro::app
