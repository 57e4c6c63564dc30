// Heat: diffusion of heat through the fluid and radiative cooling.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareHeat() {
    DeclBuilder b("heat", "Heat", "Physics");
    b.description("Spreads heat between neighbouring vortons (dT/dt = kappa lap T, by particle strength "
                  "exchange) and cools hot fluid radiatively (dT/dt = -k (T^4 - T_amb^4)). Without this "
                  "node, kappa = 0 and nothing cools except by mixing.");
    b.unique();
    b.addOutput("physics", "Physics", PortType::Physics).tooltip("Connect to a Solver's Physics input.");
    b.addFloat("diffusivity", "Diffusivity kappa").unit("m^2/s").range(0, 100).softRange(0, 0.01)
        .defaultValue(0.001).logarithmic().tooltip("Thermal diffusivity: how fast heat spreads.");
    b.addFloat("radiative_cooling", "Radiative cooling k").unit("1/(s K^3)").range(0, 0.000001)
        .softRange(0, 1e-9).defaultValue(2e-11).logarithmic()
        .tooltip("Coefficient of the T^4 radiative loss: makes hot flames cool faster.");
    b.compile([](const Node& n, CompileContext& ctx) {
        auto& fl = ctx.scene.simulation.fluid;
        fl.thermalDiffusivity = f(n, "diffusivity");
        fl.radiativeCooling = f(n, "radiative_cooling");
        ctx.stages.insert(pyro::StageId::Heat);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
