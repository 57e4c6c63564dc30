// Vortex: a swirling body force about an axis, for fire whirls and twisting smoke.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareVortex() {
    DeclBuilder b("vortex", "Vortex", "Physics");
    b.description("Spins the fluid about an axis, as a fire whirl. Inside the radius the force turns the "
                  "fluid like a solid body, speeding its spin up by Strength radians per second every second; "
                  "outside it falls off as around a line vortex and adds no vorticity. The fluid keeps the "
                  "spin it gained when it leaves. Several vortices add up.");
    b.addOutput("physics", "Physics", PortType::Physics).tooltip("Connect to a Solver's Physics input.");
    b.addVec3("center", "Center").unit("m").range(-1000, 1000).softRange(-5, 5).defaultValue(pyro::Vec3{0, 1, 0})
        .tooltip("A point on the axis; the middle of the column when it has a height.");
    b.addVec3("axis", "Axis").range(-1, 1).defaultValue(pyro::Vec3{0, 1, 0})
        .tooltip("Direction of the axis (normalised). Seen from the end it points to, a positive strength "
                 "turns the fluid counter-clockwise.");
    b.addFloat("radius", "Radius").unit("m").range(0.001, 10000).softRange(0.05, 5).defaultValue(0.5)
        .tooltip("Radius of the core that turns as a solid body.");
    b.addFloat("height", "Height").unit("m").range(0, 10000).softRange(0, 10).defaultValue(0.0)
        .tooltip("Length of the column along the axis, full strength over its middle half and fading to "
                 "nothing at its ends; 0 makes it endless.");
    b.addFloat("strength", "Strength").unit("rad/s^2").range(-10000, 10000).softRange(-20, 20).defaultValue(2.0)
        .tooltip("Angular acceleration of the fluid in the core; negative turns the other way.");
    b.compile([](const Node& n, CompileContext& ctx) {
        pyro::VortexForceDesc v;
        v.center = n.getVec3("center");
        v.axis = n.getVec3("axis");
        v.radius = f(n, "radius");
        v.height = f(n, "height");
        v.strength = f(n, "strength");
        if (!pyro::usableDirection(v.axis)) {
            ctx.issues.push_back({Severity::Error, n.id, "axis",
                                  "a vortex needs an axis: this one is too short to give a direction (length at most 1e-10)"});
            return;
        }
        ctx.scene.simulation.vortexForces.push_back(v);
        ctx.stages.insert(pyro::StageId::Forces);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
