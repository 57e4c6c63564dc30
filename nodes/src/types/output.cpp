// Output: the end of the graph; viewport and bake settings.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareOutput() {
    DeclBuilder b("output", "Output", "Output");
    b.description("What the viewport shows and the bake writes: the simulation and its render layers, "
                  "drawn in the order they are connected. Holds the OpenVDB bake, preview, flipbook and lighting settings.");
    b.unique();
    b.addInput("simulation", "Simulation", PortType::Simulation).required().tooltip("The Solver's output.");
    b.addInput("layers", "Layers", PortType::Layer).multiple().tooltip("Render layers, drawn in wire order.");
    b.group("OpenVDB bake");
    b.addFloat("voxel_size", "Voxel size").unit("m").range(0.0001, 10).softRange(0.005, 0.2).defaultValue(0.05)
        .tooltip("Edge of a voxel in the baked OpenVDB grids.");
    b.addBool("half_precision", "Half precision").defaultValue(false)
        .tooltip("Store baked float grids as 16-bit halves: smaller files.");
    b.addBool("compress", "Compress").defaultValue(true).tooltip("Compress the baked .vdb files.");
    b.addInt("bake_start", "Bake start").range(1, 1000000).softRange(1, 500).defaultValue(1LL)
        .tooltip("First frame baked.");
    b.addInt("bake_end", "Bake end").range(1, 1000000).softRange(1, 500).defaultValue(100LL)
        .tooltip("Last frame baked (inclusive).");
    b.group("Preview");
    b.addInt("preview_fps", "Preview rate").unit("frames/s").range(1, 240).softRange(12, 120).defaultValue(60LL)
        .tooltip("Playback rate of the viewport and the flipbook.");
    b.group("Flipbook");
    b.addInt("flipbook_rows", "Flipbook rows").range(1, 64).softRange(1, 16).defaultValue(4LL)
        .tooltip("Rows of frames in an exported flipbook texture.");
    b.addInt("flipbook_columns", "Flipbook columns").range(1, 64).softRange(1, 16).defaultValue(4LL)
        .tooltip("Columns of frames in an exported flipbook texture.");
    b.addInt("flipbook_cell_size", "Flipbook cell size").unit("px").range(8, 8192).softRange(64, 1024)
        .defaultValue(256LL).tooltip("Size of one flipbook frame.");
    b.group("Lighting");
    b.addVec3("key_light_direction", "Key light direction").range(-1, 1).defaultValue(pyro::Vec3{0.4f, 0.8f, 0.3f})
        .tooltip("Direction towards the key light (the sun or the sky above), normalised. It lights the "
                 "blended layers, which shadow themselves along it, and the bodies. Ctrl+drag in the viewport turns it.");
    b.addFloat("ambient", "Ambient light").range(0, 1).softRange(0, 1).defaultValue(0.3)
        .tooltip("Share of the key light that still reaches smoke in full shadow: the light of the sky. "
                 "1 turns the shadows off.");
    b.addColor("key_light_color", "Key light colour").range(0, 100).softRange(0, 2).defaultValue(Color{1.0f, 1.0f, 1.0f})
        .tooltip("Linear RGB of the key light on the lit side of the smoke: warm for a low sun, white by day.");
    b.addColor("sky_color", "Sky colour").range(0, 100).softRange(0, 2).defaultValue(Color{1.0f, 1.0f, 1.0f})
        .tooltip("Linear RGB of the ambient light that fills the smoke's shadows: bluish under an open sky.");
    b.compile([](const Node& n, CompileContext& ctx) {
        OutputSettings& o = ctx.scene.output;
        o.voxelSize = f(n, "voxel_size");
        o.halfPrecision = n.getBool("half_precision");
        o.compress = n.getBool("compress");
        o.bakeStart = static_cast<int>(n.getInt("bake_start"));
        o.bakeEnd = static_cast<int>(n.getInt("bake_end"));
        o.previewFps = static_cast<int>(n.getInt("preview_fps"));
        o.flipbookRows = static_cast<int>(n.getInt("flipbook_rows"));
        o.flipbookColumns = static_cast<int>(n.getInt("flipbook_columns"));
        o.flipbookCellSize = static_cast<int>(n.getInt("flipbook_cell_size"));
        o.lighting.keyDirection = n.getVec3("key_light_direction");
        o.lighting.ambient = f(n, "ambient");
        o.lighting.keyColor = n.getColor("key_light_color");
        o.lighting.skyColor = n.getColor("sky_color");
        if (!pyro::usableDirection(o.lighting.keyDirection))
            ctx.issues.push_back({Severity::Error, n.id, "key_light_direction",
                                  "the key light needs a direction: this one is too short to give one (length at most 1e-10)"});
        if (o.bakeEnd < o.bakeStart)
            ctx.issues.push_back({Severity::Error, n.id, "bake_end", "bake end (" + std::to_string(o.bakeEnd) +
                                  ") is before bake start (" + std::to_string(o.bakeStart) + ")"});
    });
    return b.build();
}

}  // namespace pyro::nodes::types
