// Sphere Body: a rigid ball the fluid flows around and exchanges heat with.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareSphereBody() {
    DeclBuilder b("sphere_body", "Sphere Body", "Bodies");
    b.description("A rigid sphere. The fluid flows around it and exchanges heat with it. A free body is "
                  "pushed by the fluid and by buoyancy and gravity; with thermal expansion its density "
                  "follows its temperature, so a heated ball can float away.");
    b.addOutput("body", "Body", PortType::Body).tooltip("Connect to a Solver's Bodies input.");
    b.addEnum("motion", "Motion").option("fixed", "Fixed").option("free", "Free")
        .defaultValue(std::string("fixed")).tooltip("Fixed bodies never move; free bodies respond to forces.");
    b.addVec3("center", "Center").unit("m").range(-1000, 1000).softRange(-5, 5).defaultValue(pyro::Vec3{0, 0, 0})
        .requiresReset().tooltip("Initial centre.");
    b.addVec3("velocity", "Velocity").unit("m/s").range(-1000, 1000).softRange(-10, 10)
        .defaultValue(pyro::Vec3{0, 0, 0}).requiresReset().tooltip("Initial velocity of a free body.");
    b.addFloat("radius", "Radius").unit("m").range(0.001, 100).softRange(0.02, 2).defaultValue(0.25)
        .tooltip("Radius of the sphere.");
    b.addFloat("density", "Density").unit("kg/m^3").range(0.001, 100000).softRange(0.1, 10).defaultValue(1.2)
        .tooltip("Density of the body; equal to the ambient air density it is neutrally buoyant.");
    b.addFloat("temperature", "Temperature").unit("K").range(1, 100000).softRange(200, 2000).defaultValue(300.0)
        .requiresReset().tooltip("Initial temperature.");
    b.addFloat("heat_capacity", "Heat capacity").unit("J/(kg K)").range(0.001, 1000000).softRange(10, 5000)
        .defaultValue(1000.0).tooltip("Specific heat of the body: low values heat up quickly.");
    b.addFloat("heat_transfer", "Heat transfer h").unit("W/(m^2 K)").range(0, 1000000).softRange(0, 500)
        .defaultValue(50.0).tooltip("Coefficient of heat exchange between the body and the fluid touching it.");
    b.addBool("thermal_expansion", "Thermal expansion").defaultValue(true)
        .tooltip("A free body's density follows its temperature, like a balloon.");
    b.compile([](const Node& n, CompileContext& ctx) {
        pyro::SphereBodyDesc s;
        s.free = n.getEnum("motion") == "free";
        s.center = n.getVec3("center");
        s.velocity = n.getVec3("velocity");
        s.radius = f(n, "radius");
        s.density = f(n, "density");
        s.temperature = f(n, "temperature");
        s.heatCapacity = f(n, "heat_capacity");
        s.heatTransfer = f(n, "heat_transfer");
        s.thermalExpansion = n.getBool("thermal_expansion");
        ctx.scene.simulation.bodies.push_back(s);
        ctx.stages.insert(pyro::StageId::Bodies);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
