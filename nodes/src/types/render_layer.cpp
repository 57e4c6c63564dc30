// Render Layer: how one species (fuel, flame or smoke) of the tracers is drawn.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareRenderLayer() {
    DeclBuilder b("render_layer", "Render Layer", "Render");
    b.description("Draws the tracers once for one species. Each tracer's opacity (alpha blending) or "
                  "brightness (additive blending) is its mass fraction of that species times the gain. "
                  "The colour is constant or follows a temperature ramp (blue near ignition, orange, "
                  "then white hot).");
    b.addOutput("layer", "Layer", PortType::Layer).tooltip("Connect to the Output node's Layers input.");
    b.addEnum("species", "Species").option("fuel", "Fuel").option("flame", "Flame").option("smoke", "Smoke")
        .defaultValue(std::string("smoke")).tooltip("Which mass fraction this layer shows.");
    b.addEnum("blend", "Blend").option("alpha", "Alpha (opacity)").option("additive", "Additive (glow)")
        .defaultValue(std::string("alpha")).tooltip("Alpha for fuel and smoke; additive for self-lit flame.");
    b.group("Appearance");
    b.addEnum("color_mode", "Colour mode").option("constant", "Constant").option("temperature_ramp", "Temperature ramp")
        .defaultValue(std::string("constant")).tooltip("A single colour, or a colour from the temperature.");
    b.addColor("color", "Colour").range(0, 1000).softRange(0, 1).defaultValue(Color{0.5f, 0.5f, 0.5f})
        .tooltip("Linear RGB colour (constant mode) or tint (ramp mode).");
    b.addFloat("gain", "Gain").range(0, 10000).softRange(0, 10).defaultValue(1.0)
        .tooltip("Opacity gain (alpha) or brightness gain (additive).");
    b.addFloat("particle_size", "Particle size").unit("m").range(0.0001, 100).softRange(0.005, 0.5).defaultValue(0.08)
        .tooltip("Size of each tracer's billboard.");
    b.group("Temperature ramp");
    b.addFloat("ramp_low", "Ramp low").unit("K").range(1, 100000).softRange(200, 3000).defaultValue(600.0)
        .tooltip("Temperature where the ramp starts (the blue core, where fuel ignites).");
    b.addFloat("ramp_high", "Ramp high").unit("K").range(1, 100000).softRange(200, 5000).defaultValue(1800.0)
        .tooltip("Temperature where the ramp reaches white hot.");
    b.addBool("blue_core", "Blue core").defaultValue(true)
        .tooltip("The ramp shows blue just above its low end where fuel is still burning, as at a flame's "
                 "base; spent flame cools through dark red.");
    b.group("Shading");
    b.addFloat("shadow", "Shadow density").range(0, 100).softRange(0, 1).defaultValue(0.15)
        .tooltip("Share of its opacity that a sprite of this layer takes from the Output node's key light, "
                 "shading the blended sprites behind it: 1 shades as much as the sprite hides, 0 casts no "
                 "shadow. Smoke scatters most of the light it meets onwards instead of absorbing it, so "
                 "0.1-0.3 looks like smoke. Additive layers give light and cast none.");
    b.compile([](const Node& n, CompileContext& ctx) {
        RenderLayer l;
        l.name = n.id;
        const std::string& sp = n.getEnum("species");
        l.species = sp == "fuel" ? Species::Fuel : sp == "flame" ? Species::Flame : Species::Smoke;
        l.blend = n.getEnum("blend") == "additive" ? BlendMode::Additive : BlendMode::Alpha;
        l.colorMode = n.getEnum("color_mode") == "temperature_ramp" ? ColorMode::TemperatureRamp : ColorMode::Constant;
        l.color = n.getColor("color");
        l.gain = f(n, "gain");
        l.particleSize = f(n, "particle_size");
        l.rampLow = f(n, "ramp_low");
        l.rampHigh = f(n, "ramp_high");
        l.blueCore = n.getBool("blue_core");
        l.shadow = f(n, "shadow");
        if (l.colorMode == ColorMode::TemperatureRamp && !(l.rampLow < l.rampHigh))
            ctx.issues.push_back({Severity::Error, n.id, "ramp_high", "ramp high must be above ramp low"});
        ctx.scene.layers.push_back(l);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
