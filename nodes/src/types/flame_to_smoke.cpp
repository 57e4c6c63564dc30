// Flame to Smoke: glowing soot cools into smoke.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareFlameToSmoke() {
    DeclBuilder b("flame_to_smoke", "Flame to Smoke", "Physics");
    b.description("Turns flame into smoke at the rate B Y_flame exp(-(T/T_smoke)^2): quickly once the fluid "
                  "cools below T_smoke. Controls how long flames persist, independently of cooling.");
    b.unique();
    b.addOutput("physics", "Physics", PortType::Physics).tooltip("Connect to a Solver's Physics input.");
    b.addFloat("smoke_temperature", "Smoke temperature").unit("K").range(1, 100000).softRange(200, 3000)
        .defaultValue(1000.0).tooltip("Below this temperature flame turns to smoke quickly.");
    b.addFloat("rate_factor", "Rate factor B").unit("1/s").range(0, 100000).softRange(0, 50).defaultValue(2.0)
        .tooltip("How fast flame turns to smoke: increase for shorter flames.");
    b.compile([](const Node& n, CompileContext& ctx) {
        auto& s = ctx.scene.simulation.flameToSmoke;
        s.enabled = true;
        s.smokeTemperature = f(n, "smoke_temperature");
        s.rateFactor = f(n, "rate_factor");
        ctx.stages.insert(pyro::StageId::FlameToSmoke);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
