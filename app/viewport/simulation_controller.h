// Runs a core::Simulation on a worker thread. The GUI never waits on it: it posts commands
// and reads the latest published FrameSnapshot (an immutable shared_ptr swapped atomically).
#pragma once

#include <QObject>
#include <QString>
#include <memory>
#include <vector>

#include "pyrograph/core/simulation.h"
#include "pyrograph/nodes/scene.h"

namespace pyro::app {

// What the viewport draws, copied out of the simulation after each frame.
struct FrameSnapshot {
    std::uint64_t frame = 0;
    pyro::Diagnostics diagnostics;
    // Tracers, structure of arrays (positions m, fractions, temperature K).
    std::vector<pyro::Vec3> tracerPosition;
    std::vector<float> tracerFuel, tracerFlame, tracerSmoke, tracerTemperature;
    std::vector<pyro::Vec3> vortonPosition, vortonVorticity;
    std::vector<pyro::BodyState> bodies;
    pyro::UniformGrid<pyro::Vec3> velocity;  // for the velocity-slice debug view
    std::vector<pyro::nodes::RenderLayer> layers;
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
    void reset();
    bool isPlaying() const;
    void setThreads(int threads);

    std::shared_ptr<const FrameSnapshot> latest() const;
    // Blocks until `frames` frames are stepped (for --screenshot and tests only).
    bool runFramesBlocking(int frames, int timeoutMs = 600000);

Q_SIGNALS:
    void frameReady(quint64 frame);
    void simulationError(const QString& message);
    void playingChanged(bool playing);
};

}  // namespace pyro::app
