// A small smoke scene for the controller's tests (256 vortons, 4,096 tracers, a 12-point grid):
// cheap enough to step many frames in a debug build.
#pragma once

#include "pyrograph/nodes/scene.h"
#include "synthetic_fire.h"

namespace viewporttest {

inline pyro::nodes::CompiledScene smallScene() {
    pyro::nodes::CompiledScene scene;
    scene.simulation.name = "controller test";
    scene.simulation.solver.maxVortons = 256;
    scene.simulation.solver.maxTracers = 4096;
    scene.simulation.solver.gridResolution = 12;
    pyro::EmitterDesc e;
    e.vortonRate = 600.0f;
    e.tracerRate = 6000.0f;
    e.vorticity = 2.0f;
    e.temperature = 500.0f;
    e.smoke = 1.0f;
    scene.simulation.emitters.push_back(e);
    scene.layers = pyro::app::seedLayers(4096);
    scene.output.previewFps = 120;
    return scene;
}

}  // namespace viewporttest
