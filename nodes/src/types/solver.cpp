// Solver: the vorton simulation every source, process and body feeds into.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareSolver() {
    DeclBuilder b("solver", "Solver", "Solver");
    b.description("The vortex-particle simulation. Computes velocity from vorticity, stretches, diffuses "
                  "and advects vortons, and carries fuel, flame, smoke and temperature to the tracers. "
                  "Only the processes connected to it run.");
    b.unique();
    b.addInput("sources", "Sources", PortType::Source).required().multiple()
        .tooltip("Emitters and initial shapes (directly or through Merge nodes).");
    b.addInput("physics", "Physics", PortType::Physics).multiple()
        .tooltip("Combustion, Flame to Smoke, Buoyancy, Heat, Wind, Lifetime.");
    b.addInput("bodies", "Bodies", PortType::Body).multiple().tooltip("Sphere bodies.");
    b.addOutput("simulation", "Simulation", PortType::Simulation).tooltip("Connect to the Output node.");
    b.group("Velocity solve");
    b.addEnum("velocity_method", "Velocity method")
        .option("direct", "Direct (exact, O(N^2))").option("treecode", "Treecode (Barnes-Hut)")
        .option("poisson", "Poisson (multigrid)").defaultValue(std::string("treecode"))
        .tooltip("How velocity is computed from vorticity.");
    b.addEnum("kernel", "Kernel")
        .option("gaussian", "Gaussian").option("winckelmans_leonard", "Winckelmans-Leonard")
        .option("top_hat", "Top hat (classic)").defaultValue(std::string("gaussian"))
        .tooltip("Regularisation of the Biot-Savart kernel inside a vorton's core.");
    b.addFloat("theta", "Opening angle theta").range(0, 2).softRange(0, 1).defaultValue(0.5)
        .tooltip("Treecode accuracy: 0 is exact, larger is faster and coarser.");
    b.addEnum("grid_sizing", "Grid sizing")
        .option("per_vorton", "Match the vortons (Gourlay's rule)").option("fixed", "Fixed resolution")
        .defaultValue(std::string("per_vorton"))
        .tooltip("Size the velocity grid to about 'Grid points per vorton' points per vorton (fast, follows "
                 "the detail the vortons carry), or always use 'Grid resolution'.");
    b.addFloat("grid_points_per_vorton", "Grid points per vorton").range(0.01, 1000).softRange(0.25, 8)
        .defaultValue(4.0).logarithmic()
        .tooltip("With 'Match the vortons' sizing: grid points per vorton. 1 is Gourlay's rule and the fastest; "
                 "more keeps finer swirls and brighter, less diluted flame on the tracers, and costs more.");
    b.addInt("grid_resolution", "Grid resolution").range(4, 512).softRange(8, 128).defaultValue(32LL)
        .tooltip("Velocity grid points along the longest axis of the fluid's bounding box (the most, with "
                 "'Match the vortons' sizing). Grids above 128^3 points are lowered to that, with a warning.");
    b.group("Viscosity and vorticity");
    b.addFloat("viscosity", "Viscosity nu").unit("m^2/s").range(0, 100).softRange(0, 0.01).defaultValue(0.0)
        .logarithmic().tooltip("Kinematic viscosity: diffuses vorticity, smoothing the flow. 0 disables diffusion.");
    b.addFloat("subgrid_constant", "Subgrid turbulence C_s").range(0, 10).softRange(0, 1).defaultValue(0.3)
        .tooltip("Smagorinsky constant of the subgrid model: an eddy viscosity (C_s * 2h)^2 |S| per vorton "
                 "(h its spacing, |S| the strain rate) drains the swirl that stretching piles up below the "
                 "scale the vortons resolve. 0 turns it off (the flow then grows noisy and ever faster).");
    b.addFloat("auto_mollify", "Auto-mollify").unit("grid cells").range(0, 4).softRange(0, 2).defaultValue(0.5)
        .tooltip("Smallest vorton core the velocity solve uses, as a fraction of a velocity-grid cell (Gourlay's "
                 "auto-mollification). A vorton smaller than a cell swirls finer than the grid can carry; sampled "
                 "back, that swirl jerks it and its neighbours along at many times the flow's speed, which also "
                 "asks for more substeps. 0.5 gives each vorton about a cell's volume; 0 turns it off. Keeps the "
                 "circulation and the flow beyond a few cores; larger values smooth the finest swirls.");
    b.addBool("vortex_stretching", "Vortex stretching").defaultValue(true)
        .tooltip("Stretch and tilt vortices: the source of turbulent detail in 3D.");
    b.group("Time stepping");
    b.addFloat("time_step", "Time step").unit("s").range(0.00001, 1).softRange(0.001, 0.05)
        .defaultValue(1.0 / 60.0).tooltip("Simulated seconds per frame.");
    b.addInt("substeps", "Substeps").range(1, 64).softRange(1, 8).defaultValue(1LL)
        .tooltip("Minimum substeps per frame.");
    b.addInt("max_substeps", "Max substeps").range(1, 256).softRange(1, 32).defaultValue(8LL)
        .tooltip("The CFL limit may raise the substeps up to this.");
    b.addFloat("cfl", "CFL number").range(0.01, 10).softRange(0.1, 2).defaultValue(0.5)
        .tooltip("Largest fraction of a grid cell a particle may move in one substep.");
    b.group("Particles");
    b.addInt("max_vortons", "Max vortons").range(1, 4000000).softRange(64, 16384).defaultValue(4096LL)
        .tooltip("Cap on the vorton count: emission stops at the cap.");
    b.addInt("max_tracers", "Max tracers").range(0, 50000000).softRange(0, 1000000).defaultValue(262144LL)
        .tooltip("Cap on the tracer count.");
    b.addInt("seed", "Random seed").range(0, 9007199254740991.0).softRange(0, 1000).defaultValue(1LL)
        .tooltip("Seed of every random choice: same seed, same fire.");
    b.group("Advection");
    b.addEnum("advection", "Advection")
        .option("euler", "Euler (first order)").option("midpoint", "Midpoint (second order)")
        .defaultValue(std::string("midpoint"))
        .tooltip("How vortons (and tracers, with 'Tracer advection' set to 'Same as vortons') are moved through "
                 "the velocity field.");
    b.addEnum("tracer_advection", "Tracer advection")
        .option("adams_bashforth", "Adams-Bashforth 2 (second order, one sample)")
        .option("as_vortons", "Same as vortons").defaultValue(std::string("adams_bashforth"))
        .tooltip("How tracers are moved. Adams-Bashforth 2 reuses each tracer's velocity from its last substep, "
                 "so it samples the flow once per substep where the midpoint rule samples twice: about half "
                 "the cost of moving the tracers, at second order as well. A tracer whose velocity jumped "
                 "since its last substep (a sharp turn, a fast swirl) takes a midpoint step instead. Tracers "
                 "are passive, so this changes where the smoke and flame are drawn, hardly the flow.");
    b.addFloat("escape_radius", "Escape radius").unit("m").range(0.01, 100000).softRange(1, 200).defaultValue(100.0)
        .tooltip("Particles farther than this from the origin are removed.");
    b.compile([](const Node& n, CompileContext& ctx) {
        auto& s = ctx.scene.simulation.solver;
        const std::string& m = n.getEnum("velocity_method");
        s.velocityMethod = m == "direct" ? pyro::VelocityMethod::Direct
                         : m == "poisson" ? pyro::VelocityMethod::Poisson
                                          : pyro::VelocityMethod::Treecode;
        const std::string& k = n.getEnum("kernel");
        s.kernel = k == "winckelmans_leonard" ? pyro::KernelKind::WinckelmansLeonard
                 : k == "top_hat" ? pyro::KernelKind::TopHat
                                  : pyro::KernelKind::Gaussian;
        s.theta = f(n, "theta");
        s.gridResolution = static_cast<int>(n.getInt("grid_resolution"));
        s.gridSizing = n.getEnum("grid_sizing") == "fixed" ? pyro::GridSizing::Fixed : pyro::GridSizing::PerVorton;
        s.gridPointsPerVorton = f(n, "grid_points_per_vorton");
        s.viscosity = f(n, "viscosity");
        s.subgridConstant = f(n, "subgrid_constant");
        s.autoMollify = f(n, "auto_mollify");
        s.timeStep = f(n, "time_step");
        s.substeps = static_cast<int>(n.getInt("substeps"));
        s.maxSubsteps = static_cast<int>(n.getInt("max_substeps"));
        s.cfl = f(n, "cfl");
        s.maxVortons = static_cast<std::uint32_t>(n.getInt("max_vortons"));
        s.maxTracers = static_cast<std::uint32_t>(n.getInt("max_tracers"));
        s.seed = static_cast<std::uint64_t>(n.getInt("seed"));
        s.escapeRadius = f(n, "escape_radius");
        s.advection = n.getEnum("advection") == "euler" ? pyro::AdvectionScheme::Euler : pyro::AdvectionScheme::Midpoint;
        s.tracerAdvection = n.getEnum("tracer_advection") == "as_vortons" ? pyro::TracerAdvection::AsVortons
                                                                          : pyro::TracerAdvection::AdamsBashforth2;
        if (s.maxSubsteps < s.substeps)
            ctx.issues.push_back({Severity::Error, n.id, "max_substeps",
                                  "max substeps (" + std::to_string(s.maxSubsteps) + ") is below substeps (" +
                                      std::to_string(s.substeps) + ")"});
        ctx.stages.insert({pyro::StageId::Velocity, pyro::StageId::Advect, pyro::StageId::TracerTransfer,
                           pyro::StageId::Kill});
        if (n.getBool("vortex_stretching")) ctx.stages.insert(pyro::StageId::Stretch);
        if (s.viscosity > 0.0f || s.subgridConstant > 0.0f) ctx.stages.insert(pyro::StageId::Diffuse);
    });
    return b.build();
}

}  // namespace pyro::nodes::types
