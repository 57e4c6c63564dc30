// The node type declarations, one file each (nodes/src/types/<type>.cpp), and small helpers
// they share. Adding a node type: write its file, add it to registry.cpp and sources.cmake.
#pragma once

#include <string>

#include "pyrograph/nodes/builder.h"
#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/graph.h"

namespace pyro::nodes::types {

NodeDecl declareEmitter();
NodeDecl declareInitialShape();
NodeDecl declareCombustion();
NodeDecl declareFlameToSmoke();
NodeDecl declareBuoyancy();
NodeDecl declareHeat();
NodeDecl declareSphereBody();
NodeDecl declareWind();
NodeDecl declareVortex();
NodeDecl declareTurbulence();
NodeDecl declareLifetime();
NodeDecl declareSolver();
NodeDecl declareRenderLayer();
NodeDecl declareOutput();
NodeDecl declareMerge();

inline float f(const Node& n, const char* param) { return static_cast<float>(n.getFloat(param)); }

}  // namespace pyro::nodes::types
