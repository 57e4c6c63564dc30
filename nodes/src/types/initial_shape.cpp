// Initial Shape: fluid placed once, when the simulation starts or resets.
#include "types/types.h"

namespace pyro::nodes::types {

static pyro::InitialShapeKind kindOf(const std::string& id) {
    if (id == "vortex_tube") return pyro::InitialShapeKind::VortexTube;
    if (id == "noise") return pyro::InitialShapeKind::Noise;
    if (id == "hot_ball") return pyro::InitialShapeKind::HotBall;
    if (id == "heavy_ball") return pyro::InitialShapeKind::HeavyBall;
    return pyro::InitialShapeKind::VortexRing;
}

NodeDecl declareInitialShape() {
    DeclBuilder b("initial_shape", "Initial Shape", "Sources");
    b.description("Places vortons and tracers once, at the start (and on reset): a vortex ring or tube, "
                  "a ball of random vorticity (noise), or a ball of hot (rising) or heavy (sinking) fluid.");
    b.addOutput("source", "Source", PortType::Source).tooltip("Connect to a Solver's Sources input.");
    b.addEnum("kind", "Kind")
        .option("vortex_ring", "Vortex ring").option("vortex_tube", "Vortex tube").option("noise", "Noise")
        .option("hot_ball", "Hot ball").option("heavy_ball", "Heavy ball")
        .defaultValue(std::string("vortex_ring")).requiresReset().tooltip("What to place.");
    b.addVec3("center", "Center").unit("m").range(-1000, 1000).softRange(-5, 5).defaultValue(pyro::Vec3{0, 0, 0})
        .requiresReset().tooltip("Centre of the shape.");
    b.addVec3("axis", "Axis").range(-1, 1).defaultValue(pyro::Vec3{0, 1, 0}).requiresReset()
        .tooltip("Axis of a ring (direction it travels) or tube.");
    b.addFloat("radius", "Radius").unit("m").range(0.001, 100).softRange(0.05, 3).defaultValue(0.5).requiresReset()
        .tooltip("Ring radius, half length of a tube, or radius of a ball or noise region.");
    b.addFloat("thickness", "Thickness").unit("m").range(0.001, 50).softRange(0.01, 1).defaultValue(0.1).requiresReset()
        .tooltip("Core radius of a ring or tube.");
    b.addFloat("strength", "Strength").range(-10000, 10000).softRange(-10, 10).defaultValue(1.0).requiresReset()
        .tooltip("Circulation in m^2/s for a ring or tube; vorticity magnitude in 1/s for noise.");
    b.addFloat("temperature", "Temperature").unit("K").range(1, 100000).softRange(100, 3000).defaultValue(300.0)
        .requiresReset().tooltip("Temperature of the placed fluid: above ambient it rises, below it sinks.");
    b.addFloat("fuel", "Fuel fraction").range(0, 1).defaultValue(0.0).requiresReset()
        .tooltip("Mass fraction of fuel in the placed fluid.");
    b.addInt("vortons", "Vortons").range(0, 1000000).softRange(0, 4096).defaultValue(512LL).requiresReset()
        .tooltip("Number of vortons placed.");
    b.addInt("tracers", "Tracers").range(0, 10000000).softRange(0, 100000).defaultValue(8192LL).requiresReset()
        .tooltip("Number of tracers placed.");
    b.compile([](const Node& n, CompileContext& ctx) {
        pyro::InitialShapeDesc s;
        s.kind = kindOf(n.getEnum("kind"));
        s.center = n.getVec3("center");
        s.axis = n.getVec3("axis");
        s.radius = f(n, "radius");
        s.thickness = f(n, "thickness");
        s.strength = f(n, "strength");
        s.temperature = f(n, "temperature");
        s.fuel = f(n, "fuel");
        s.vortons = static_cast<std::uint32_t>(n.getInt("vortons"));
        s.tracers = static_cast<std::uint32_t>(n.getInt("tracers"));
        // The simulation normalises every kind's axis (only rings and tubes use it): one too short
        // to give a direction is refused here, on the node, rather than by the solver.
        if (!pyro::usableDirection(s.axis))
            ctx.issues.push_back({Severity::Error, n.id, "axis",
                                  "the axis is too short to give a direction (length at most 1e-10)"});
        ctx.scene.simulation.initialShapes.push_back(s);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
