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
    b.addInt("flipbook_frames_per_cell", "Frames per cell").range(1, 1000).softRange(1, 10).defaultValue(2LL)
        .tooltip("Simulation frames between two cells of the sheet.");
    b.addInt("flipbook_warmup", "Warm-up frames").range(0, 100000).softRange(0, 300).defaultValue(30LL)
        .tooltip("Frames simulated after a reset before the first cell.");
    b.addInt("flipbook_loop", "Loop crossfade").unit("cells").range(0, 4096).softRange(0, 16).defaultValue(0LL)
        .tooltip("0: the sheet ends where it ends. Otherwise the frames after the last cell are rendered too and "
                 "crossfaded into this many first cells, so the sheet plays round and round without a jump.");
    b.addEnum("flipbook_lighting", "Flipbook lighting").option("previewed", "As previewed (one sheet)")
        .option("six_way", "Six-way lightmaps (two sheets)").defaultValue(std::string("previewed"))
        .tooltip("Six-way lightmaps: the smoke lit from the camera's right, top and behind in one sheet (with its "
                 "opacity) and from the left, bottom and front in the other (with the flame's emission), so a game "
                 "can light it from any side.");
    b.addBool("flipbook_transparent", "Transparent background").defaultValue(true)
        .tooltip("Clear background and alpha in the sheet (six-way sheets always are).");
    b.addBool("flipbook_motion", "Motion vectors").defaultValue(false)
        .tooltip("Also write NAME-motion.png: how far the effect moves on screen from each cell to the next, so a "
                 "game can blend the cells smoothly instead of cross-fading them.");
    b.addEnum("flipbook_motion_green", "Motion vector green").option("up", "Up (OpenGL, Unity)")
        .option("down", "Down (DirectX, Unreal)").defaultValue(std::string("up"))
        .tooltip("Which way of the texture's vertical the motion vectors' green channel counts.");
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
        o.flipbookFramesPerCell = static_cast<int>(n.getInt("flipbook_frames_per_cell"));
        o.flipbookWarmup = static_cast<int>(n.getInt("flipbook_warmup"));
        o.flipbookLoop = static_cast<int>(n.getInt("flipbook_loop"));
        o.flipbookSixWay = n.getEnum("flipbook_lighting") == "six_way";
        o.flipbookTransparent = n.getBool("flipbook_transparent");
        o.flipbookMotion = n.getBool("flipbook_motion");
        o.flipbookMotionGreenUp = n.getEnum("flipbook_motion_green") != "down";
        // Only the flipbook export uses it, and refuses such a sheet: the preview, the bake and
        // the runtime export go on.
        if (o.flipbookLoop > o.flipbookRows * o.flipbookColumns)
            ctx.issues.push_back({Severity::Warning, n.id, "flipbook_loop",
                                  "the loop crossfade (" + std::to_string(o.flipbookLoop) + " cells) is longer than the sheet (" +
                                      std::to_string(o.flipbookRows * o.flipbookColumns) + " cells): the flipbook cannot be exported"});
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
