// Emitter: a continuous source of vortons (the flow) and tracers (what is rendered).
#include "types/types.h"

namespace pyro::nodes::types {

static pyro::EmitterShape shapeOf(const std::string& id) {
    if (id == "box") return pyro::EmitterShape::Box;
    if (id == "disc") return pyro::EmitterShape::Disc;
    return pyro::EmitterShape::Sphere;
}

NodeDecl declareEmitter() {
    DeclBuilder b("emitter", "Emitter", "Sources");
    b.description("Emits fluid continuously: vortons, which carry the flow, and tracers, which carry "
                  "what is rendered. The emitted fluid has a temperature and a composition "
                  "(mass fractions of fuel, flame and smoke).");
    b.addOutput("source", "Source", PortType::Source).tooltip("Connect to a Solver's Sources input.");
    b.group("Region");
    b.addEnum("shape", "Shape").option("sphere", "Sphere").option("box", "Box").option("disc", "Disc")
        .defaultValue(std::string("sphere")).tooltip("Region new particles appear in.");
    b.addVec3("center", "Center").unit("m").range(-1000, 1000).softRange(-5, 5)
        .defaultValue(pyro::Vec3{0, 0, 0}).tooltip("Centre of the emitting region.");
    b.addVec3("size", "Size").unit("m").range(0, 100).softRange(0, 2).defaultValue(pyro::Vec3{0.1f, 0.1f, 0.1f})
        .tooltip("Half extents of a box; x is the radius of a sphere or disc.");
    b.addVec3("normal", "Disc normal").range(-1, 1).defaultValue(pyro::Vec3{0, 1, 0})
        .tooltip("Axis of a disc emitter (normalised by the solver).");
    b.group("Rate");
    b.addFloat("vorton_rate", "Vorton rate").unit("1/s").range(0, 100000).softRange(0, 2000).defaultValue(100.0)
        .tooltip("Vortons emitted per second. More vortons give finer, costlier motion.");
    b.addFloat("tracer_rate", "Tracer rate").unit("1/s").range(0, 10000000).softRange(0, 50000).defaultValue(5000.0)
        .tooltip("Tracers emitted per second. Tracers are only drawn; they do not move the fluid.");
    b.group("Emitted fluid");
    b.addVec3("velocity", "Velocity").unit("m/s").range(-1000, 1000).softRange(-10, 10)
        .defaultValue(pyro::Vec3{0, 1, 0}).tooltip("Initial velocity of emitted fluid.");
    b.addFloat("vorticity", "Vorticity").unit("1/s").range(0, 10000).softRange(0, 50).defaultValue(0.0)
        .tooltip("Magnitude of random vorticity given to emitted vortons: initial turbulence.");
    b.addFloat("temperature", "Temperature").unit("K").range(1, 100000).softRange(200, 3000).defaultValue(300.0)
        .tooltip("Temperature of emitted fluid. Above the activation temperature, fuel ignites.");
    b.addFloat("fuel", "Fuel fraction").range(0, 1).defaultValue(0.0)
        .tooltip("Mass fraction of fuel in the emitted fluid. Fuel + flame + smoke must not exceed 1.");
    b.addFloat("flame", "Flame fraction").range(0, 1).defaultValue(0.0)
        .tooltip("Mass fraction of flame (glowing hot soot) in the emitted fluid.");
    b.addFloat("smoke", "Smoke fraction").range(0, 1).defaultValue(0.0)
        .tooltip("Mass fraction of smoke in the emitted fluid.");
    b.addFloat("jitter", "Jitter").range(0, 10).softRange(0, 1).defaultValue(0.1)
        .tooltip("Random velocity added to each particle, as a fraction of the speed.");
    b.addFloat("vorton_radius", "Vorton radius").unit("m").range(0.0001, 100).softRange(0.005, 0.5).defaultValue(0.05)
        .tooltip("Core radius of emitted vortons: the smallest eddy the flow can hold.");
    b.group("Timing");
    b.addFloat("start_time", "Start time").unit("s").range(0, 100000).softRange(0, 10).defaultValue(0.0)
        .tooltip("Simulation time at which emission starts.");
    b.addFloat("duration", "Duration").unit("s").range(-1, 100000).softRange(-1, 10).defaultValue(-1.0)
        .tooltip("How long the emitter runs; a negative value emits forever.");
    b.compile([](const Node& n, CompileContext& ctx) {
        pyro::EmitterDesc e;
        e.shape = shapeOf(n.getEnum("shape"));
        e.center = n.getVec3("center");
        e.halfExtents = n.getVec3("size");
        e.normal = n.getVec3("normal");
        e.vortonRate = f(n, "vorton_rate");
        e.tracerRate = f(n, "tracer_rate");
        e.velocity = n.getVec3("velocity");
        e.vorticity = f(n, "vorticity");
        e.temperature = f(n, "temperature");
        e.fuel = f(n, "fuel");
        e.flame = f(n, "flame");
        e.smoke = f(n, "smoke");
        e.jitter = f(n, "jitter");
        e.vortonRadius = f(n, "vorton_radius");
        e.startTime = f(n, "start_time");
        e.duration = f(n, "duration");
        if (n.getFloat("fuel") + n.getFloat("flame") + n.getFloat("smoke") > 1.0 + 1e-9)
            ctx.issues.push_back({Severity::Error, n.id, "fuel",
                                  "fuel + flame + smoke fractions add up to more than 1"});
        if (e.shape == pyro::EmitterShape::Disc && !pyro::usableDirection(e.normal))
            ctx.issues.push_back({Severity::Error, n.id, "normal",
                                  "a disc emitter needs a normal: this one is too short to give a direction (length at most 1e-10)"});
        ctx.scene.simulation.emitters.push_back(e);
        ctx.stages.insert(pyro::StageId::Emit);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
