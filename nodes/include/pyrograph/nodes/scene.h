// What a graph compiles into: the core simulation description plus the look (render layers)
// and output settings. Plain data, no Qt: this is what the runtime export holds.
#pragma once

#include <string>
#include <vector>

#include "pyrograph/core/description.h"
#include "pyrograph/nodes/declaration.h"

namespace pyro::nodes {

enum class Species { Fuel, Flame, Smoke };
enum class BlendMode { Alpha, Additive };
enum class ColorMode { Constant, TemperatureRamp };

struct RenderLayer {
    std::string name;
    Species species = Species::Smoke;
    BlendMode blend = BlendMode::Alpha;
    ColorMode colorMode = ColorMode::Constant;
    Color color{0.5f, 0.5f, 0.5f};
    float gain = 1.0f;          // opacity gain (alpha) or brightness gain (additive)
    float particleSize = 0.08f; // billboard size, m
    float rampLow = 600.0f;     // K, ramp start (near activation: blue core)
    float rampHigh = 1800.0f;   // K, ramp end (white hot)
    bool blueCore = true;       // ramp shows blue near rampLow
    float shadow = 0.15f;       // share of a blended sprite's opacity it takes from the key light (0 none)
};

// The light the blended layers and the bodies are drawn in (the Output node's).
struct Lighting {
    pyro::Vec3 keyDirection{0.4f, 0.8f, 0.3f};  // towards the key light (normalised where used)
    float ambient = 0.3f;   // share of the key light that reaches fully shadowed smoke, 0..1
    Color keyColor{1.0f, 1.0f, 1.0f};  // linear RGB of the key light (the sun)
    Color skyColor{1.0f, 1.0f, 1.0f};  // linear RGB of the ambient light (the sky) in the shadows
};

struct OutputSettings {
    float voxelSize = 0.05f;     // m, bake voxel size
    bool halfPrecision = false;  // bake FloatGrids as half
    bool compress = true;        // Blosc/zip compression of the .vdb
    int bakeStart = 1, bakeEnd = 100;  // frames
    int previewFps = 60;
    int flipbookRows = 4, flipbookColumns = 4;
    int flipbookCellSize = 256;  // px
    int flipbookFramesPerCell = 2;   // simulation frames from one cell to the next
    int flipbookWarmup = 30;         // frames simulated before the first cell
    int flipbookLoop = 0;            // cells of loop crossfade (0: no loop)
    bool flipbookSixWay = false;     // six-way lightmaps instead of the previewed look
    bool flipbookTransparent = true;
    bool flipbookMotion = false;     // also a motion-vector sheet
    bool flipbookMotionGreenUp = true;
    Lighting lighting;
};

struct CompiledScene {
    pyro::SimulationDesc simulation;
    std::vector<RenderLayer> layers;
    OutputSettings output;
};

}  // namespace pyro::nodes
