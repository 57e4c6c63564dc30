// Turbulence: a smooth random force that stirs the fluid, for detail the flow does not make.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareTurbulence() {
    DeclBuilder b("turbulence", "Turbulence", "Physics");
    b.description("Stirs the fluid with a smooth random force of one wavelength that keeps changing, "
                  "breaking a calm plume into eddies of about that size. Only where the force swirls does it "
                  "move the fluid, so it adds motion without pushing the fire anywhere on average. Several "
                  "turbulences add up; give them different scales for eddies of several sizes.");
    b.addOutput("physics", "Physics", PortType::Physics).tooltip("Connect to a Solver's Physics input.");
    b.addFloat("amplitude", "Amplitude").unit("m/s^2").range(0, 100000).softRange(0, 50).defaultValue(5.0)
        .tooltip("Root-mean-square strength of the force.");
    b.addFloat("scale", "Scale").unit("m").range(0.001, 10000).softRange(0.05, 5).defaultValue(0.5)
        .tooltip("Wavelength of the stirring: the size of the eddies it makes.");
    b.addFloat("speed", "Speed").unit("Hz").range(0, 1000).softRange(0, 10).defaultValue(1.0)
        .tooltip("How often the pattern changes; 0 holds it still.");
    b.addVec3("center", "Center").unit("m").range(-1000, 1000).softRange(-5, 5).defaultValue(pyro::Vec3{0, 1, 0})
        .tooltip("Centre of the stirred region, and of the pattern.");
    b.addFloat("radius", "Radius").unit("m").range(0, 10000).softRange(0, 10).defaultValue(0.0)
        .tooltip("Radius of the stirred region, full strength within half of it; 0 stirs everywhere.");
    b.addInt("seed", "Seed").range(0, 4294967295LL).softRange(0, 100).defaultValue(1LL)
        .tooltip("Which random pattern; the solver's seed varies it too.");
    b.compile([](const Node& n, CompileContext& ctx) {
        pyro::TurbulenceDesc t;
        t.amplitude = f(n, "amplitude");
        t.scale = f(n, "scale");
        t.speed = f(n, "speed");
        t.center = n.getVec3("center");
        t.radius = f(n, "radius");
        t.seed = static_cast<std::uint32_t>(n.getInt("seed"));
        ctx.scene.simulation.turbulences.push_back(t);
        ctx.stages.insert(pyro::StageId::Forces);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
