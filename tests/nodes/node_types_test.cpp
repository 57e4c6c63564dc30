// Each node type compiles into its part of the CompiledScene, and only present processes run.
#include <algorithm>

#include "helpers.h"

using namespace testing;
using pyro::StageId;
using pyro::Vec3;

class EachNodeTypeCompiles : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void emitterBecomesAnEmitterDescAndAnEmitStage() {
        Graph g = minimalGraph();
        g.setParam("emitter1", "shape", std::string("disc"));
        g.setParam("emitter1", "center", Vec3{1, 2, 3});
        g.setParam("emitter1", "size", Vec3{0.3f, 0.2f, 0.1f});
        g.setParam("emitter1", "vorton_rate", 250.0);
        g.setParam("emitter1", "tracer_rate", 9000.0);
        g.setParam("emitter1", "velocity", Vec3{0, 2.5f, 0});
        g.setParam("emitter1", "temperature", 1200.0);
        g.setParam("emitter1", "fuel", 0.7);
        g.setParam("emitter1", "smoke", 0.1);
        g.setParam("emitter1", "jitter", 0.25);
        g.setParam("emitter1", "duration", 0.5);
        CompiledScene s = compileOk(g);
        QCOMPARE(s.simulation.emitters.size(), std::size_t(1));
        const pyro::EmitterDesc& e = s.simulation.emitters[0];
        QVERIFY(e.shape == pyro::EmitterShape::Disc);
        QVERIFY(e.center == (Vec3{1, 2, 3}));
        QVERIFY(e.halfExtents == (Vec3{0.3f, 0.2f, 0.1f}));
        QCOMPARE(e.vortonRate, 250.0f);
        QCOMPARE(e.tracerRate, 9000.0f);
        QVERIFY(e.velocity == (Vec3{0, 2.5f, 0}));
        QCOMPARE(e.temperature, 1200.0f);
        QCOMPARE(e.fuel, 0.7f);
        QCOMPARE(e.flame, 0.0f);
        QCOMPARE(e.smoke, 0.1f);
        QCOMPARE(e.jitter, 0.25f);
        QCOMPARE(e.duration, 0.5f);
        QVERIFY(hasStage(s, StageId::Emit));
    }

    void initialShapeBecomesAnInitialShapeDescWithoutAnEmitStage() {
        Graph g = minimalGraph();
        g.removeNode("emitter1");
        addAndWire(g, "initial_shape", "ring");
        g.setParam("ring", "kind", std::string("hot_ball"));
        g.setParam("ring", "radius", 0.75);
        g.setParam("ring", "temperature", 900.0);
        g.setParam("ring", "vortons", 300LL);
        g.setParam("ring", "tracers", 4000LL);
        CompiledScene s = compileOk(g);
        QCOMPARE(s.simulation.initialShapes.size(), std::size_t(1));
        const pyro::InitialShapeDesc& i = s.simulation.initialShapes[0];
        QVERIFY(i.kind == pyro::InitialShapeKind::HotBall);
        QCOMPARE(i.radius, 0.75f);
        QCOMPARE(i.temperature, 900.0f);
        QCOMPARE(i.vortons, 300u);
        QCOMPARE(i.tracers, 4000u);
        QVERIFY(s.simulation.emitters.empty());
        QVERIFY(!hasStage(s, StageId::Emit));
    }

    void mergeForwardsItsSourcesEvenWhenMuted() {
        Graph g = minimalGraph();
        g.disconnect({"emitter1", "source", "solver1", "sources"});
        g.addNode("emitter", "emitter2");
        g.addNode("merge", "m1");
        g.addNode("merge", "m2");
        wire(g, "emitter1", "source", "m1", "in");
        wire(g, "emitter2", "source", "m1", "in");
        wire(g, "m1", "out", "m2", "in");
        wire(g, "m2", "out", "solver1", "sources");
        QCOMPARE(compileOk(g).simulation.emitters.size(), std::size_t(2));
        g.setMuted("m1", true);
        QCOMPARE(compileOk(g).simulation.emitters.size(), std::size_t(2));
        g.setMuted("emitter2", true);  // a muted emitter contributes nothing
        QCOMPARE(compileOk(g).simulation.emitters.size(), std::size_t(1));
    }

    void combustionEnablesTheCombustStageOnlyWhenPresent() {
        Graph g = minimalGraph();
        CompiledScene without = compileOk(g);
        QVERIFY(!without.simulation.combustion.enabled);
        QVERIFY(!hasStage(without, StageId::Combust));
        addAndWire(g, "combustion", "burn");
        g.setParam("burn", "rate_factor", 25.0);
        g.setParam("burn", "activation_temperature", 550.0);
        g.setParam("burn", "heat_release", 8e5);
        g.setParam("burn", "specific_heat", 1200.0);
        g.setParam("burn", "oxygen_limited", true);
        g.setParam("burn", "ambient_oxygen", 0.2);
        CompiledScene s = compileOk(g);
        QVERIFY(s.simulation.combustion.enabled);
        QCOMPARE(s.simulation.combustion.rateFactor, 25.0f);
        QCOMPARE(s.simulation.combustion.activationTemperature, 550.0f);
        QCOMPARE(s.simulation.combustion.heatRelease, 8e5f);
        QCOMPARE(s.simulation.fluid.specificHeat, 1200.0f);
        QVERIFY(s.simulation.combustion.oxygenLimited);
        QCOMPARE(s.simulation.combustion.ambientOxygen, 0.2f);
        QVERIFY(hasStage(s, StageId::Combust));
        g.setMuted("burn", true);
        QVERIFY(!hasStage(compileOk(g), StageId::Combust));
    }

    void flameToSmokeEnablesItsStage() {
        Graph g = minimalGraph();
        QVERIFY(!hasStage(compileOk(g), StageId::FlameToSmoke));
        addAndWire(g, "flame_to_smoke", "fts");
        g.setParam("fts", "smoke_temperature", 800.0);
        g.setParam("fts", "rate_factor", 4.0);
        CompiledScene s = compileOk(g);
        QVERIFY(s.simulation.flameToSmoke.enabled);
        QCOMPARE(s.simulation.flameToSmoke.smokeTemperature, 800.0f);
        QCOMPARE(s.simulation.flameToSmoke.rateFactor, 4.0f);
        QVERIFY(hasStage(s, StageId::FlameToSmoke));
    }

    void buoyancySetsGravityAndAmbientAir() {
        Graph g = minimalGraph();
        QVERIFY(!hasStage(compileOk(g), StageId::Buoyancy));
        addAndWire(g, "buoyancy", "b");
        g.setParam("b", "gravity", Vec3{0, -5, 0});
        g.setParam("b", "ambient_temperature", 290.0);
        g.setParam("b", "ambient_density", 1.1);
        g.setParam("b", "scale", 2.0);
        CompiledScene s = compileOk(g);
        QVERIFY(s.simulation.fluid.gravity == (Vec3{0, -5, 0}));
        QCOMPARE(s.simulation.fluid.ambientTemperature, 290.0f);
        QCOMPARE(s.simulation.fluid.ambientDensity, 1.1f);
        QCOMPARE(s.simulation.fluid.buoyancyScale, 2.0f);
        QVERIFY(hasStage(s, StageId::Buoyancy));
    }

    void heatSetsDiffusivityAndWithoutItKappaIsZero() {
        Graph g = minimalGraph();
        CompiledScene without = compileOk(g);
        QCOMPARE(without.simulation.fluid.thermalDiffusivity, 0.0f);
        QCOMPARE(without.simulation.fluid.radiativeCooling, 0.0f);
        QVERIFY(!hasStage(without, StageId::Heat));
        addAndWire(g, "heat", "h");
        g.setParam("h", "diffusivity", 0.004);
        g.setParam("h", "radiative_cooling", 1e-10);
        CompiledScene s = compileOk(g);
        QCOMPARE(s.simulation.fluid.thermalDiffusivity, 0.004f);
        QCOMPARE(s.simulation.fluid.radiativeCooling, 1e-10f);
        QVERIFY(hasStage(s, StageId::Heat));
    }

    void sphereBodyBecomesABodyAndABodiesStage() {
        Graph g = minimalGraph();
        QVERIFY(!hasStage(compileOk(g), StageId::Bodies));
        addAndWire(g, "sphere_body", "ball");
        g.setParam("ball", "motion", std::string("free"));
        g.setParam("ball", "center", Vec3{0, 1.5f, 0});
        g.setParam("ball", "radius", 0.3);
        g.setParam("ball", "density", 1.3);
        g.setParam("ball", "heat_capacity", 200.0);
        g.setParam("ball", "thermal_expansion", false);
        CompiledScene s = compileOk(g);
        QCOMPARE(s.simulation.bodies.size(), std::size_t(1));
        const pyro::SphereBodyDesc& b = s.simulation.bodies[0];
        QVERIFY(b.free);
        QVERIFY(b.center == (Vec3{0, 1.5f, 0}));
        QCOMPARE(b.radius, 0.3f);
        QCOMPARE(b.density, 1.3f);
        QCOMPARE(b.heatCapacity, 200.0f);
        QVERIFY(!b.thermalExpansion);
        QVERIFY(hasStage(s, StageId::Bodies));
    }

    void windsAddUp() {
        Graph g = minimalGraph();
        addAndWire(g, "wind", "w1");
        addAndWire(g, "wind", "w2");
        g.setParam("w2", "velocity", Vec3{0, 0, -2});
        g.setParam("w2", "gust", 1.5);
        CompiledScene s = compileOk(g);
        QCOMPARE(s.simulation.winds.size(), std::size_t(2));
        QVERIFY(s.simulation.winds[0].velocity == (Vec3{1, 0, 0}));
        QVERIFY(s.simulation.winds[1].velocity == (Vec3{0, 0, -2}));
        QCOMPARE(s.simulation.winds[1].gust, 1.5f);
    }

    void vortexAndTurbulenceBecomeBodyForcesAndAForcesStage() {
        Graph g = minimalGraph();
        QVERIFY(!hasStage(compileOk(g), StageId::Forces));
        addAndWire(g, "vortex", "whirl");
        g.setParam("whirl", "center", Vec3{0, 0.5f, 0});
        g.setParam("whirl", "axis", Vec3{0, 0, 1});
        g.setParam("whirl", "radius", 0.3);
        g.setParam("whirl", "height", 2.0);
        g.setParam("whirl", "strength", -4.0);
        addAndWire(g, "turbulence", "stir");
        g.setParam("stir", "amplitude", 8.0);
        g.setParam("stir", "scale", 0.25);
        g.setParam("stir", "speed", 3.0);
        g.setParam("stir", "radius", 1.5);
        g.setParam("stir", "seed", 4000000000LL);
        CompiledScene s = compileOk(g);
        QVERIFY(hasStage(s, StageId::Forces));
        QCOMPARE(s.simulation.vortexForces.size(), std::size_t(1));
        const pyro::VortexForceDesc& v = s.simulation.vortexForces[0];
        QVERIFY(v.center == (Vec3{0, 0.5f, 0}));
        QVERIFY(v.axis == (Vec3{0, 0, 1}));
        QCOMPARE(v.radius, 0.3f);
        QCOMPARE(v.height, 2.0f);
        QCOMPARE(v.strength, -4.0f);
        QCOMPARE(s.simulation.turbulences.size(), std::size_t(1));
        const pyro::TurbulenceDesc& t = s.simulation.turbulences[0];
        QCOMPARE(t.amplitude, 8.0f);
        QCOMPARE(t.scale, 0.25f);
        QCOMPARE(t.speed, 3.0f);
        QCOMPARE(t.radius, 1.5f);
        QVERIFY(t.center == (Vec3{0, 1, 0}));
        QCOMPARE(t.seed, 4000000000u);  // the whole unsigned range
        // An axis too short to normalise has no direction to turn about: refused on the node's
        // axis, by the same threshold as the solver's (pyro::usableDirection), zero or not.
        for (Vec3 axis : {Vec3{0, 0, 0}, Vec3{1e-12f, 0, 0}}) {
            g.setParam("whirl", "axis", axis);
            const auto r = compile(g);
            QVERIFY(!r.scene);
            bool named = false;
            for (const auto& i : r.issues)
                named |= i.nodeId == "whirl" && i.field == "axis" && i.severity == Severity::Error &&
                         i.message.find("too short to give a direction") != std::string::npos;
            QVERIFY2(named, issuesText(r.issues).c_str());
        }
        g.setParam("whirl", "axis", Vec3{1e-9f, 0, 0});  // short, but a direction
        QVERIFY(compile(g).scene.has_value());
    }

    void lifetimeSetsMaximumAges() {
        Graph g = minimalGraph();
        QCOMPARE(compileOk(g).simulation.lifetime.tracerMaxAge, 0.0f);
        addAndWire(g, "lifetime", "life");
        g.setParam("life", "vorton_max_age", 4.0);
        g.setParam("life", "tracer_max_age", 2.5);
        CompiledScene s = compileOk(g);
        QCOMPARE(s.simulation.lifetime.vortonMaxAge, 4.0f);
        QCOMPARE(s.simulation.lifetime.tracerMaxAge, 2.5f);
        QVERIFY(hasStage(s, StageId::Kill));
    }

    void solverSetsTheSolverSettingsAndCoreStages() {
        Graph g = minimalGraph();
        g.setParam("solver1", "velocity_method", std::string("direct"));
        g.setParam("solver1", "kernel", std::string("top_hat"));
        g.setParam("solver1", "theta", 0.3);
        g.setParam("solver1", "grid_resolution", 24LL);
        g.setParam("solver1", "time_step", 0.02);
        g.setParam("solver1", "substeps", 2LL);
        g.setParam("solver1", "max_vortons", 1000LL);
        g.setParam("solver1", "max_tracers", 20000LL);
        g.setParam("solver1", "seed", 42LL);
        g.setParam("solver1", "advection", std::string("euler"));
        CompiledScene s = compileOk(g);
        const pyro::SolverSettings& v = s.simulation.solver;
        QVERIFY(v.velocityMethod == pyro::VelocityMethod::Direct);
        QVERIFY(v.kernel == pyro::KernelKind::TopHat);
        QVERIFY(v.advection == pyro::AdvectionScheme::Euler);
        // Tracers default to the one-sample Adams-Bashforth scheme; "as_vortons" gives them the vortons'.
        QVERIFY(v.tracerAdvection == pyro::TracerAdvection::AdamsBashforth2);
        g.setParam("solver1", "tracer_advection", std::string("as_vortons"));
        QVERIFY(compileOk(g).simulation.solver.tracerAdvection == pyro::TracerAdvection::AsVortons);
        QCOMPARE(v.theta, 0.3f);
        QCOMPARE(v.gridResolution, 24);
        QCOMPARE(v.timeStep, 0.02f);
        QCOMPARE(v.substeps, 2);
        QCOMPARE(v.maxVortons, 1000u);
        QCOMPARE(v.maxTracers, 20000u);
        QCOMPARE(v.seed, std::uint64_t(42));
        for (StageId id : {StageId::Velocity, StageId::Stretch, StageId::Advect, StageId::TracerTransfer, StageId::Kill})
            QVERIFY2(hasStage(s, id), pyro::stageName(id));
        // The subgrid model is on by default, and it diffuses vorticity.
        QCOMPARE(v.subgridConstant, 0.3f);
        QVERIFY(hasStage(s, StageId::Diffuse));
        g.setParam("solver1", "subgrid_constant", 0.0);
        QVERIFY(!hasStage(compileOk(g), StageId::Diffuse));  // viscosity 0 and no subgrid model: no diffusion
        g.setParam("solver1", "viscosity", 0.001);
        g.setParam("solver1", "vortex_stretching", false);
        CompiledScene t = compileOk(g);
        QVERIFY(hasStage(t, StageId::Diffuse));
        QVERIFY(!hasStage(t, StageId::Stretch));
        // Stages keep the default pipeline order.
        std::vector<StageId> order = pyro::defaultStages();
        std::size_t last = 0;
        for (StageId id : t.simulation.stages) {
            std::size_t at = std::size_t(std::find(order.begin(), order.end(), id) - order.begin());
            QVERIFY(at >= last);
            last = at;
        }
    }

    void renderLayersCompileInWireOrder() {
        Graph g = minimalGraph();
        addAndWire(g, "render_layer", "smoke");
        addAndWire(g, "render_layer", "flame");
        g.setParam("flame", "species", std::string("flame"));
        g.setParam("flame", "blend", std::string("additive"));
        g.setParam("flame", "color_mode", std::string("temperature_ramp"));
        g.setParam("flame", "gain", 3.0);
        g.setParam("flame", "color", Color{1.0f, 0.5f, 0.1f});
        g.setParam("smoke", "shadow", 0.4);
        // Rewire so the flame is drawn first.
        g.disconnect({"smoke", "layer", "output1", "layers"});
        wire(g, "smoke", "layer", "output1", "layers");
        CompiledScene s = compileOk(g);
        QCOMPARE(s.layers.size(), std::size_t(2));
        QCOMPARE(QString::fromStdString(s.layers[0].name), QString("flame"));
        QVERIFY(s.layers[0].species == Species::Flame);
        QVERIFY(s.layers[0].blend == BlendMode::Additive);
        QVERIFY(s.layers[0].colorMode == ColorMode::TemperatureRamp);
        QCOMPARE(s.layers[0].gain, 3.0f);
        QVERIFY(s.layers[0].color == (Color{1.0f, 0.5f, 0.1f}));
        QVERIFY(s.layers[1].species == Species::Smoke);
        QCOMPARE(s.layers[1].shadow, 0.4f);
    }

    void outputSetsBakeAndFlipbookSettings() {
        Graph g = minimalGraph();
        g.setParam("output1", "voxel_size", 0.02);
        g.setParam("output1", "half_precision", true);
        g.setParam("output1", "compress", false);
        g.setParam("output1", "bake_start", 10LL);
        g.setParam("output1", "bake_end", 20LL);
        g.setParam("output1", "flipbook_rows", 8LL);
        g.setParam("output1", "flipbook_columns", 2LL);
        CompiledScene s = compileOk(g);
        QCOMPARE(s.output.voxelSize, 0.02f);
        QVERIFY(s.output.halfPrecision);
        QVERIFY(!s.output.compress);
        QCOMPARE(s.output.bakeStart, 10);
        QCOMPARE(s.output.bakeEnd, 20);
        QCOMPARE(s.output.flipbookRows, 8);
        QCOMPARE(s.output.flipbookColumns, 2);
        g.setParam("output1", "key_light_direction", pyro::Vec3{0, -1, 0});
        g.setParam("output1", "ambient", 0.75);
        s = compileOk(g);
        QCOMPARE(s.output.lighting.keyDirection.y, -1.0f);
        QCOMPARE(s.output.lighting.ambient, 0.75f);
    }

    void aNodeTypesParameterGroupsAreEachDeclaredInOneRun() {
        // The inspector starts a section where the group changes: a group split in two would show twice.
        for (const NodeDecl& d : nodeTypes()) {
            std::vector<std::string> seen;
            for (std::size_t i = 0; i < d.params.size(); ++i) {
                const std::string& g = d.params[i].group;
                if (i > 0 && g == d.params[i - 1].group) continue;
                QVERIFY2(std::find(seen.begin(), seen.end(), g) == seen.end(),
                         (d.type + ": the group '" + g + "' is declared in two runs").c_str());
                seen.push_back(g);
            }
        }
    }

    void everyNodeTypeIsCoveredHere() {
        // A new node type needs a compile test in this file.
        QCOMPARE(int(nodeTypes().size()), 15);
    }
};

QTEST_APPLESS_MAIN(EachNodeTypeCompiles)
#include "node_types_test.moc"
