// The list of node types, in menu order. Adding a node type adds one line here.
#include "types/types.h"

namespace pyro::nodes {

const std::vector<NodeDecl>& nodeTypes() {
    static const std::vector<NodeDecl> all = {
        types::declareEmitter(),     types::declareInitialShape(), types::declareMerge(),
        types::declareCombustion(),  types::declareFlameToSmoke(), types::declareBuoyancy(),
        types::declareHeat(),        types::declareWind(),         types::declareVortex(),
        types::declareTurbulence(),  types::declareLifetime(),
        types::declareSphereBody(),  types::declareSolver(),       types::declareRenderLayer(),
        types::declareOutput(),
    };
    return all;
}

}  // namespace pyro::nodes
