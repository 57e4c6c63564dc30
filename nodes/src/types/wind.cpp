// Wind: a uniform, optionally gusting, background flow.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareWind() {
    DeclBuilder b("wind", "Wind", "Physics");
    b.description("Adds a uniform velocity to the whole field, optionally varying slowly (gusts). "
                  "Several winds add up.");
    b.addOutput("physics", "Physics", PortType::Physics).tooltip("Connect to a Solver's Physics input.");
    b.addVec3("velocity", "Velocity").unit("m/s").range(-1000, 1000).softRange(-10, 10)
        .defaultValue(pyro::Vec3{1, 0, 0}).tooltip("Wind velocity.");
    b.addFloat("gust", "Gust").unit("m/s").range(0, 1000).softRange(0, 5).defaultValue(0.0)
        .tooltip("Amplitude of the slow variation of the wind speed.");
    b.addFloat("gust_frequency", "Gust frequency").unit("Hz").range(0, 100).softRange(0, 5).defaultValue(0.5)
        .tooltip("How often the gusts come.");
    b.compile([](const Node& n, CompileContext& ctx) {
        pyro::WindDesc w;
        w.velocity = n.getVec3("velocity");
        w.gust = f(n, "gust");
        w.gustFrequency = f(n, "gust_frequency");
        ctx.scene.simulation.winds.push_back(w);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
