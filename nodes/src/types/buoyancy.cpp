// Buoyancy: hot fluid rises, heavy fluid sinks (baroclinic generation of vorticity).
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareBuoyancy() {
    DeclBuilder b("buoyancy", "Buoyancy", "Physics");
    b.description("Generates vorticity where density varies across the pressure gradient of gravity "
                  "(the baroclinic term), so hot, light fluid rises and cold, heavy fluid sinks. Also sets "
                  "the ambient air the fluid is compared with.");
    b.unique();
    b.addOutput("physics", "Physics", PortType::Physics).tooltip("Connect to a Solver's Physics input.");
    b.addVec3("gravity", "Gravity").unit("m/s^2").range(-1000, 1000).softRange(-20, 20)
        .defaultValue(pyro::Vec3{0, -9.81f, 0}).tooltip("Acceleration of gravity.");
    b.addFloat("ambient_temperature", "Ambient temperature").unit("K").range(1, 100000).softRange(200, 400)
        .defaultValue(300.0).tooltip("Temperature of the surrounding air.");
    b.addFloat("ambient_density", "Ambient density").unit("kg/m^3").range(0.001, 100000).softRange(0.5, 2)
        .defaultValue(1.2).tooltip("Density of the surrounding air at the ambient temperature.");
    b.addFloat("scale", "Scale").range(0, 1000).softRange(0, 5).defaultValue(1.0)
        .tooltip("Artist gain on the buoyant generation of vorticity (1 = physical).");
    b.compile([](const Node& n, CompileContext& ctx) {
        auto& fl = ctx.scene.simulation.fluid;
        fl.gravity = n.getVec3("gravity");
        fl.ambientTemperature = f(n, "ambient_temperature");
        fl.ambientDensity = f(n, "ambient_density");
        fl.buoyancyScale = f(n, "scale");
        ctx.stages.insert(pyro::StageId::Buoyancy);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
