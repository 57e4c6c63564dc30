// CPU side of the viewport: turns an immutable FrameSnapshot into what the GL code uploads
// as is (visible tracers sorted back to front for one view, the fire light, debug geometry).
// No GL here, so it runs on the FramePreparer's own thread, never on the GUI or simulation thread.
#pragma once

#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "pyrograph/nodes/render.h"
#include "simulation_controller.h"

namespace pyro::app {

// Layers drawn per tracer (one instanced draw covers them all; see viewport_widget.cpp).
inline constexpr int kMaxRenderLayers = 8;

// One tracer as the instance attribute buffer holds it: 32 bytes.
struct TracerInstance {
    float x, y, z;            // m
    float fuel, flame, smoke; // mass fractions
    float temperature;        // K
    float seed;               // [0,1), per-tracer variation of sprite shape and size
};
static_assert(sizeof(TracerInstance) == 32);

// One billboard as the instance attribute buffer holds it: a tracer in one of the layers it is
// visible in. A tracer's invisible layers get no sprite, so the GL pipeline never sees them.
struct SpriteInstance {
    TracerInstance tracer;
    std::uint32_t layer;  // index into PreparedFrame::layers
    float keyLight;       // the key light's share at the tracer, (0, 1] (nodes::tracerKeyLight)
};
static_assert(sizeof(SpriteInstance) == 40);

// How visible a tracer is in a layer, and when a layer draws it at all: the rules a game's renderer
// shares (pyrograph/nodes/render.h); the vertex stage reckons the same (shaders.cpp, its
// uVisibleStrength).
using pyro::nodes::kVisibleStrength;
using pyro::nodes::layerStrength;

// Where the camera is when the tracers are sorted.
struct ViewKey {
    pyro::Vec3 eye;               // m
    pyro::Vec3 forward{0, 0, -1}; // unit view direction
};

struct PrepOptions {
    bool vortons = false;        // build the vorton debug points
    bool velocitySlice = false;  // build the velocity-slice arrows
};

struct PreparedFrame {
    std::shared_ptr<const FrameSnapshot> snapshot;
    ViewKey view;                          // the view the tracers were sorted for
    std::vector<pyro::nodes::RenderLayer> layers;  // at most kMaxRenderLayers, in draw order
    std::vector<TracerInstance> tracers;   // visible in some layer, farthest first
    std::vector<SpriteInstance> sprites;   // the tracers' visible layers, in that order, each
                                           // tracer's layers in draw order (what is drawn)
    bool selfShadowed = false;             // the sprites' keyLight was computed (some blended layer shades)
    std::size_t culled = 0;                // tracers dropped: invisible in every layer or not finite
    float nearestDistance = INFINITY;      // m, from view.eye to the nearest drawn tracer

    // The fire light: flame-weighted centroid of the additive layers' emission.
    pyro::Vec3 lightPosition;
    float lightStrength = 0.0f;  // 0 (no flame) .. 1 (a large fire)
    float flameSpread = 0.0f;    // m, emission-weighted RMS distance from the centroid

    // Debug views.
    std::vector<float> vortonPoints;  // x, y, z, |omega| (1/s) per vorton
    float maxVorticity = 0.0f;        // 1/s
    std::vector<float> sliceLines;    // x, y, z, r, g, b per line vertex (pairs)
    float maxSliceSpeed = 0.0f;       // m/s

    pyro::Box bounds;      // particles and bodies, m
    double prepMs = 0.0;   // wall time of prepareFrame
};

// Pure function of its inputs; deterministic (ties in depth are broken by tracer index).
std::shared_ptr<PreparedFrame> prepareFrame(std::shared_ptr<const FrameSnapshot> snapshot, const ViewKey& view,
                                            const PrepOptions& options);

// A worker thread that runs prepareFrame for the newest request only and reports through
// onReady (called on the worker thread: post to the GUI, do not touch widgets there).
class FramePreparer {
public:
    explicit FramePreparer(std::function<void()> onReady);
    ~FramePreparer();
    FramePreparer(const FramePreparer&) = delete;
    FramePreparer& operator=(const FramePreparer&) = delete;

    void request(std::shared_ptr<const FrameSnapshot> snapshot, const ViewKey& view, const PrepOptions& options);
    // The newest finished frame not yet taken, or null.
    std::shared_ptr<const PreparedFrame> take();
    bool busy() const;

private:
    void run();

    std::function<void()> onReady_;
    mutable std::mutex m_;
    std::condition_variable wake_;
    bool quit_ = false;
    bool hasRequest_ = false;
    bool working_ = false;
    std::shared_ptr<const FrameSnapshot> reqSnapshot_;
    ViewKey reqView_;
    PrepOptions reqOptions_;
    std::shared_ptr<const PreparedFrame> done_;
    std::thread thread_;
};

}  // namespace pyro::app
