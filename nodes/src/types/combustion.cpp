// Combustion: fuel -> flame by an Arrhenius rate, releasing heat.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareCombustion() {
    DeclBuilder b("combustion", "Combustion", "Physics");
    b.description("Burns fuel into flame at the Arrhenius rate dY/dt = -A Y exp(-Ta/T) and heats the fluid "
                  "by G dY / c_p. Optionally limited by the oxygen in the fluid.");
    b.unique();
    b.addOutput("physics", "Physics", PortType::Physics).tooltip("Connect to a Solver's Physics input.");
    b.addFloat("rate_factor", "Rate factor A").unit("1/s").range(0, 100000).softRange(0, 100).defaultValue(10.0)
        .tooltip("Pre-exponential factor: increase for more intense flames.");
    b.addFloat("activation_temperature", "Activation temperature Ta").unit("K").range(1, 100000)
        .softRange(100, 3000).defaultValue(600.0)
        .tooltip("Decrease to make fuel ignite at a lower temperature.");
    b.addFloat("heat_release", "Heat release G").unit("J/kg").range(0, 100000000).softRange(0, 2000000)
        .defaultValue(500000.0).tooltip("Heat released per kg of fuel burned: more heat, more buoyant rise.");
    b.addFloat("specific_heat", "Specific heat c_p").unit("J/(kg K)").range(1, 100000).softRange(500, 5000)
        .defaultValue(1005.0).tooltip("Heat capacity of the fluid: the temperature rise is G dY / c_p.");
    b.addBool("oxygen_limited", "Oxygen limited").defaultValue(false)
        .tooltip("Track oxygen and stop burning where it runs out (a flame can starve).");
    b.addFloat("oxygen_per_fuel", "Oxygen per fuel").range(0, 100).softRange(0, 10).defaultValue(3.5)
        .tooltip("kg of oxygen consumed per kg of fuel burned (oxygen-limited only).");
    b.addFloat("ambient_oxygen", "Ambient oxygen").range(0, 1).defaultValue(0.23)
        .tooltip("Mass fraction of oxygen in fresh air (oxygen-limited only).");
    b.compile([](const Node& n, CompileContext& ctx) {
        auto& c = ctx.scene.simulation.combustion;
        c.enabled = true;
        c.rateFactor = f(n, "rate_factor");
        c.activationTemperature = f(n, "activation_temperature");
        c.heatRelease = f(n, "heat_release");
        c.oxygenLimited = n.getBool("oxygen_limited");
        c.oxygenPerFuel = f(n, "oxygen_per_fuel");
        c.ambientOxygen = f(n, "ambient_oxygen");
        ctx.scene.simulation.fluid.specificHeat = f(n, "specific_heat");
        ctx.stages.insert(pyro::StageId::Combust);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
