// The runtime export holds exactly the compiled scene, simulates bit for bit like it, and its
// loader returns errors instead of throwing.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <QTemporaryDir>

#include <nlohmann/json.hpp>

#include "helpers.h"
#include "presets_list.h"
#include "pyrograph/core/simulation.h"
#include "pyrograph/nodes/preset.h"
#include "pyrograph/nodes/runtime.h"

using namespace testing;

bool runExportedEffect(const char* path, int frames);  // docs/runtime.md's example

namespace {

CompiledScene compilePreset(const std::string& name) {
    CompileResult r = compile(loadPresetFile(presetPath(name)));
    if (!r.scene) throw std::runtime_error(name + " does not compile:\n" + issuesText(r.issues));
    return *r.scene;
}

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectLoadError(const std::string& text, const std::string& words) {
    RuntimeLoadResult r = loadRuntime(text, "effect.json");
    QVERIFY2(!r.ok, ("accepted: " + text.substr(0, 120)).c_str());
    QVERIFY2(r.error.find("effect.json") == 0, r.error.c_str());
    QVERIFY2(r.error.find(words) != std::string::npos, r.error.c_str());
}

}  // namespace

class RuntimeExportMatchesThePreset : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void theRuntimeExportCompilesToTheSameDescription_data() {
        QTest::addColumn<QString>("name");
        for (const std::string& n : shippedPresetNames()) QTest::newRow(n.c_str()) << QString::fromStdString(n);
    }
    void theRuntimeExportCompilesToTheSameDescription() {
        QFETCH(QString, name);
        const CompiledScene scene = compilePreset(name.toStdString());
        const std::string text = exportRuntime(scene);
        QVERIFY(text.find("\"editor\"") == std::string::npos);
        RuntimeLoadResult r = loadRuntime(text);
        QVERIFY2(r.ok, r.error.c_str());
        QCOMPARE(exportRuntime(r.scene), text);
        const pyro::SimulationDesc& a = scene.simulation;
        const pyro::SimulationDesc& b = r.scene.simulation;
        QCOMPARE(b.emitters.size(), a.emitters.size());
        for (std::size_t i = 0; i < a.emitters.size(); ++i) {
            QVERIFY(std::memcmp(&a.emitters[i].temperature, &b.emitters[i].temperature, sizeof(float)) == 0);
            QVERIFY(a.emitters[i].velocity == b.emitters[i].velocity);
        }
        QCOMPARE(b.solver.timeStep, a.solver.timeStep);
        QCOMPARE(b.solver.seed, a.solver.seed);
        QVERIFY(b.stages == a.stages);
        QCOMPARE(r.scene.layers.size(), scene.layers.size());
    }

    void floatsRoundTripExactly() {
        CompiledScene s = compilePreset("campfire");
        // Values with no short decimal form must survive too.
        s.simulation.solver.timeStep = 1.0f / 60.0f;
        s.simulation.fluid.radiativeCooling = 1.17549435e-38f;  // smallest normal float
        s.simulation.emitters.at(0).temperature = 1234.5678f;
        s.layers.at(0).gain = std::nextafter(10000.0f, 0.0f);  // the largest float under the gain's bound
        RuntimeLoadResult r = loadRuntime(exportRuntime(s));
        QVERIFY2(r.ok, r.error.c_str());
        QVERIFY(r.scene.simulation.solver.timeStep == s.simulation.solver.timeStep);
        QVERIFY(r.scene.simulation.fluid.radiativeCooling == s.simulation.fluid.radiativeCooling);
        QVERIFY(r.scene.simulation.emitters[0].temperature == s.simulation.emitters[0].temperature);
        QVERIFY(r.scene.layers[0].gain == s.layers[0].gain);
    }

    void theExportSimulatesBitForBitLikeThePreset() {
        CompiledScene scene = compilePreset("seed-ball");
        capForTestBuild(scene);
        RuntimeLoadResult r = loadRuntime(exportRuntime(scene));
        QVERIFY2(r.ok, r.error.c_str());
        pyro::Simulation a(scene.simulation);
        pyro::Simulation b(r.scene.simulation);
        for (int i = 0; i < 60; ++i) {
            a.step();
            b.step();
        }
        QVERIFY(a.vortons().size() > 0);
        QVERIFY(sameBits(a.vortons().position, b.vortons().position));
        QVERIFY(sameBits(a.vortons().vorticity, b.vortons().vorticity));
        QVERIFY(sameBits(a.vortons().temperature, b.vortons().temperature));
        QVERIFY(sameBits(a.vortons().flame, b.vortons().flame));
        QVERIFY(sameBits(a.tracers().position, b.tracers().position));
        QVERIFY(sameBits(a.tracers().smoke, b.tracers().smoke));
        QCOMPARE(a.bodies().size(), b.bodies().size());
        for (std::size_t i = 0; i < a.bodies().size(); ++i)
            QVERIFY(std::memcmp(&a.bodies()[i].position, &b.bodies()[i].position, sizeof(pyro::Vec3)) == 0);
    }

    void theLoaderReturnsErrorsAndNeverThrows() {
        const std::string good = exportRuntime(compilePreset("campfire"));
        expectLoadError("", "empty document");
        expectLoadError("{\"format\": \"pyrograph-runtime\"", "not valid JSON");
        expectLoadError("[]", "expected a JSON object");
        expectLoadError(good + "garbage", "not valid JSON");
        expectLoadError(std::string(200000, '['), "nested more than");
        expectLoadError(graphToString(minimalGraph()), "not a Pyrograph runtime export");
        auto doc = nlohmann::ordered_json::parse(good);
        auto broken = doc;
        broken["version"] = 99;
        expectLoadError(broken.dump(), "version 99 is not supported");
        broken = doc;
        broken["simulation"]["emitters"][0]["vorton_rate"] = "many";
        expectLoadError(broken.dump(), "/simulation/emitters/0/vorton_rate: expected a number");
        broken = doc;
        broken["simulation"]["solver"].erase("seed");
        expectLoadError(broken.dump(), "/simulation/solver: missing key 'seed'");
        broken = doc;
        broken["simulation"]["solver"]["max_vortons"] = -4;
        expectLoadError(broken.dump(), "/simulation/solver/max_vortons: integer out of range: must lie in [0, 4294967295], got -4");
        // The force lists came after the first exports: a turbulence's seed is checked the same way.
        broken = nlohmann::ordered_json::parse(exportRuntime(compilePreset("fire-whirl")));
        broken["simulation"]["turbulences"][0]["seed"] = 4294967296ull;
        expectLoadError(broken.dump(), "/simulation/turbulences/0/seed: integer out of range: must lie in [0, 4294967295], got 4294967296");
        broken = doc;
        broken["simulation"]["stages"].push_back("teleport");
        expectLoadError(broken.dump(), "unknown stage 'teleport'");
        broken = doc;
        broken["layers"][0]["wobble"] = 1;
        expectLoadError(broken.dump(), "/layers/0/wobble: unknown key");
        broken = doc;
        broken["simulation"]["emitters"][0]["vorton_radius"] = -1.0;  // core refuses it, named by its JSON path
        expectLoadError(broken.dump(), "/simulation/emitters/0/vorton_radius: must be positive");
        broken = doc;
        broken["simulation"]["emitters"][0]["center"] = {1e30, 0, 0};  // beyond the core's coordinate bound
        expectLoadError(broken.dump(), "/simulation/emitters/0/center: must lie within");
        broken = doc;
        broken["simulation"]["stages"].push_back(broken["simulation"]["stages"][0]);
        expectLoadError(broken.dump(), "is listed twice");
        // Held to the ranges the Output and Render Layer nodes declare, as a preset is.
        broken = doc;
        broken["output"]["voxel_size"] = 0.0;
        expectLoadError(broken.dump(), "/output/voxel_size: must lie in [0.0001, 10] m, got 0");
        broken = doc;
        broken["layers"][0]["gain"] = -2.0;
        expectLoadError(broken.dump(), "/layers/0/gain: must lie in");
        broken = doc;
        broken["output"]["bake_start"] = 50;
        broken["output"]["bake_end"] = 10;
        expectLoadError(broken.dump(), "/output/bake_end: bake end (10) is before bake start (50)");
        // A list whose stage is missing would do nothing: refused, naming the list and the stage.
        auto withoutStage = [](nlohmann::ordered_json d, const char* stage) {
            auto& st = d["simulation"]["stages"];
            for (auto it = st.begin(); it != st.end(); ++it)
                if (*it == stage) { st.erase(it); break; }
            return d;
        };
        broken = withoutStage(nlohmann::ordered_json::parse(exportRuntime(compilePreset("fire-whirl"))), "forces");
        expectLoadError(broken.dump(), "/simulation/vortex_forces: 1 entry but /simulation/stages lacks 'forces'");
        broken = withoutStage(doc, "emit");
        expectLoadError(broken.dump(), "/simulation/emitters: 1 entry but /simulation/stages lacks 'emit'");
        broken = doc;
        broken["output"]["key_light_direction"] = {0, 0, 0};
        expectLoadError(broken.dump(), "/output/key_light_direction: the key light needs a direction");
        broken = doc;
        broken["output"]["key_light_direction"] = {0, 2, 0};  // each component within the node's range, as in a preset
        expectLoadError(broken.dump(), "/output/key_light_direction/1: must lie in [-1, 1], got 2");
        broken = doc;
        broken["output"]["key_light_direction"] = {1e39, 1, 0};  // beyond a float: named as out of range
        expectLoadError(broken.dump(), "/output/key_light_direction/0:");
        broken = doc;
        broken["layers"][0]["color"] = {-5, 0, 0};
        expectLoadError(broken.dump(), "/layers/0/color/0: must lie in [0, 1000], got -5");
        broken = doc;
        broken["output"]["ambient"] = 1.5;
        expectLoadError(broken.dump(), "/output/ambient: must lie in [0, 1], got 1.5");
        broken = doc;
        broken["layers"][0]["shadow"] = -1.0;
        expectLoadError(broken.dump(), "/layers/0/shadow: must lie in");
        broken = doc;
        broken["simulation"]["emitters"] = nlohmann::ordered_json::array();
        broken["simulation"]["initial_shapes"] = nlohmann::ordered_json::array();
        expectLoadError(broken.dump(), "nothing to simulate");
        RuntimeLoadResult missing = loadRuntimeFile("/nonexistent/dir/effect.json");
        QVERIFY(!missing.ok);
        QVERIFY2(missing.error.find("no such file") != std::string::npos, missing.error.c_str());
    }

    void anExportFromBeforeTheLightingKeepsTheDefaultLight() {
        // Exports written before the key light and the layers' shadow density had none of them.
        auto doc = nlohmann::ordered_json::parse(exportRuntime(compilePreset("campfire")));
        doc["output"].erase("key_light_direction");
        doc["output"].erase("ambient");
        doc["output"].erase("key_light_color");
        doc["output"].erase("sky_color");
        for (auto& layer : doc["layers"]) layer.erase("shadow");
        const RuntimeLoadResult r = loadRuntime(doc.dump());
        QVERIFY2(r.ok, r.error.c_str());
        const Lighting defaults;
        QCOMPARE(r.scene.output.lighting.ambient, defaults.ambient);
        QCOMPARE(r.scene.output.lighting.keyDirection.y, defaults.keyDirection.y);
        QVERIFY(!r.scene.layers.empty());
        QCOMPARE(r.scene.layers[0].shadow, RenderLayer{}.shadow);
    }

    void anExportFromBeforeTheFlipbookSettingsKeepsTheDefaults() {
        // Exports written before the flipbook settings joined the Output node had only its rows,
        // columns and cell size.
        auto doc = nlohmann::ordered_json::parse(exportRuntime(compilePreset("candle")));
        for (const char* key : {"flipbook_frames_per_cell", "flipbook_warmup", "flipbook_loop", "flipbook_six_way",
                                "flipbook_transparent", "flipbook_motion", "flipbook_motion_green_up"}) {
            QVERIFY2(doc["output"].contains(key), key);
            doc["output"].erase(key);
        }
        const RuntimeLoadResult r = loadRuntime(doc.dump());
        QVERIFY2(r.ok, r.error.c_str());
        const OutputSettings defaults;
        QCOMPARE(r.scene.output.flipbookFramesPerCell, defaults.flipbookFramesPerCell);
        QCOMPARE(r.scene.output.flipbookWarmup, defaults.flipbookWarmup);
        QCOMPARE(r.scene.output.flipbookLoop, 0);
        QCOMPARE(r.scene.output.flipbookSixWay, false);
        QCOMPARE(r.scene.output.flipbookMotion, false);
        QCOMPARE(r.scene.output.flipbookMotionGreenUp, true);
    }

    void theDocumentedExampleLoadsAndRunsAnExport() {
        QTemporaryDir dir;
        const std::string path = dir.path().toStdString() + "/candle.runtime.json";
        CompiledScene scene = compilePreset("candle");
        capForTestBuild(scene);
        writeFileAtomically(path, exportRuntime(scene));
        QVERIFY(runExportedEffect(path.c_str(), 10));
        QVERIFY(!runExportedEffect((dir.path().toStdString() + "/missing.json").c_str(), 10));
    }
};

QTEST_APPLESS_MAIN(RuntimeExportMatchesThePreset)
#include "runtime_test.moc"
