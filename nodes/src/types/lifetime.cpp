// Lifetime: kills particles by age.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareLifetime() {
    DeclBuilder b("lifetime", "Lifetime", "Physics");
    b.description("Removes vortons and tracers older than a maximum age. Without it, particles live "
                  "until they leave the escape radius or the caps are reached.");
    b.unique();
    b.addOutput("physics", "Physics", PortType::Physics).tooltip("Connect to a Solver's Physics input.");
    b.addFloat("vorton_max_age", "Vorton max age").unit("s").range(0, 100000).softRange(0, 20).defaultValue(0.0)
        .tooltip("Vortons older than this are removed; 0 keeps them.");
    b.addFloat("tracer_max_age", "Tracer max age").unit("s").range(0, 100000).softRange(0, 20).defaultValue(3.0)
        .tooltip("Tracers older than this are removed; 0 keeps them.");
    b.compile([](const Node& n, CompileContext& ctx) {
        auto& l = ctx.scene.simulation.lifetime;
        l.vortonMaxAge = f(n, "vorton_max_age");
        l.tracerMaxAge = f(n, "tracer_max_age");
        ctx.stages.insert(pyro::StageId::Kill);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
