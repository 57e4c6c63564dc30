// Presets: canonical round trip, migration from version 1, and clear errors for bad input.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <QTemporaryDir>

#include <nlohmann/json.hpp>

#include "helpers.h"
#include "pyrograph/nodes/preset.h"

using namespace testing;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = PYROGRAPH_SOURCE_DIR;

std::string readAll(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeAll(const fs::path& p, const std::string& s) {
    std::ofstream out(p, std::ios::binary);
    out << s;
}

// Loading `text` throws a PresetError whose pointer is `pointer` and whose problem contains `words`.
void expectError(const std::string& text, const std::string& pointer, const std::string& words) {
    try {
        graphFromString(text, "bad.json");
        QFAIL(("accepted: " + text.substr(0, 200)).c_str());
    } catch (const PresetError& e) {
        QVERIFY2(e.jsonPath() == pointer, ("pointer '" + e.jsonPath() + "' (expected '" + pointer + "'): " + e.what()).c_str());
        QVERIFY2(e.problem().find(words) != std::string::npos, e.what());
        QCOMPARE(QString::fromStdString(e.file()), QString("bad.json"));
    }
}

void expectFileError(const fs::path& path, const std::string& words) {
    try {
        loadPresetFile(path);
        QFAIL(("accepted " + path.string()).c_str());
    } catch (const PresetError& e) {
        QVERIFY2(e.problem().find(words) != std::string::npos, e.what());
        QCOMPARE(QString::fromStdString(e.file()), QString::fromStdString(path.string()));
    }
}

std::string minimalText() { return graphToString(minimalGraph()); }

// `text` without the line holding "key" (one parameter of a canonically written preset).
std::string withoutKey(std::string text, const std::string& key) {
    const std::size_t at = text.find("\"" + key + "\"");
    if (at == std::string::npos) throw std::runtime_error("no key " + key);
    const std::size_t line = text.rfind('\n', at) + 1;
    text.erase(line, text.find('\n', at) + 1 - line);
    return text;
}

}  // namespace

class PresetsRoundTripAndRefuseBadInput : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void saveLoadSaveIsIdentical() {
        Graph g = minimalGraph();
        addAndWire(g, "render_layer", "flame");
        addAndWire(g, "sphere_body", "ball");
        g.setParam("emitter1", "vorton_rate", 0.1);
        g.setParam("emitter1", "center", pyro::Vec3{0.1f, 1.0f / 3.0f, -2.7f});
        g.setParam("flame", "color", Color{0.9f, 0.3f, 0.05f});
        g.setParam("solver1", "time_step", 1.0 / 60.0);
        g.setMeta("ball", {123.25, -40.5, true});
        g.setMuted("ball", true);
        g.camera.yaw = 77.5;
        const std::string first = graphToString(g);
        Graph loaded = graphFromString(first);
        QVERIFY(loaded == g);
        QCOMPARE(graphToString(loaded), first);
    }

    void shippedPresetsAreCanonical() {
        int count = 0;
        for (const auto& entry : fs::directory_iterator(kSource / "presets")) {
            if (entry.path().extension() != ".json") continue;
            ++count;
            const std::string text = readAll(entry.path());
            Graph g = loadPresetFile(entry.path());
            const std::string once = graphToString(g);
            QVERIFY2(once == text, (entry.path().string() + " is not in canonical form").c_str());
            QCOMPARE(graphToString(graphFromString(once)), once);
        }
        QVERIFY(count >= 7);
    }

    void savesAreAtomicAndReplaceTheFile() {
        QTemporaryDir dir;
        const fs::path path = fs::path(dir.path().toStdString()) / "fire.json";
        writeAll(path, "old contents");
        Graph g = minimalGraph();
        savePresetFile(g, path);
        QCOMPARE(readAll(path), graphToString(g));
        int files = 0;
        for (const auto& e : fs::directory_iterator(path.parent_path())) { (void)e; ++files; }
        QCOMPARE(files, 1);  // no temporary file left behind
        QVERIFY(loadPresetFile(path) == g);
        QVERIFY_THROWS_EXCEPTION(std::runtime_error,
                                 savePresetFile(g, path.parent_path() / "no-such-dir" / "x.json"));
        QCOMPARE(readAll(path), graphToString(g));
    }

    void aVersion1PresetMigrates() {
        Graph g = loadPresetFile(kSource / "tests/nodes/data/v1-campfire.json");
        QCOMPARE(QString::fromStdString(g.name), QString("old campfire"));
        QCOMPARE(g.nodes().size(), std::size_t(7));
        const Node* logs = g.findNode("logs");
        QVERIFY(logs);
        QCOMPARE(logs->getFloat("vorton_rate"), 180.0);         // was "rate"
        QCOMPARE(logs->getFloat("tracer_rate"), 12000.0);       // was "tracers_per_second"
        QCOMPARE(logs->getFloat("fuel"), 0.8);                  // was "fuel_fraction"
        QVERIFY(logs->getVec3("size") == (pyro::Vec3{0.3f, 0.05f, 0.3f}));  // was {x,y,z}
        QCOMPARE(logs->getFloat("jitter"), 0.1);                // absent: the default
        QCOMPARE(logs->meta.x, -320.0);                         // "pos" moved to the editor data
        QVERIFY(logs->meta.collapsed);
        const Node* fire = g.findNode("fire");
        QCOMPARE(fire->getFloat("rate_factor"), 12.0);
        QCOMPARE(fire->getFloat("activation_temperature"), 620.0);
        QCOMPARE(fire->getFloat("heat_release"), 600000.0);
        QCOMPARE(QString::fromStdString(g.findNode("rock")->type), QString("sphere_body"));
        QVERIFY(g.findNode("rock")->muted);                     // was "bypass"
        QCOMPARE(QString::fromStdString(g.findNode("hub")->type), QString("merge"));
        QCOMPARE(g.findNode("sim")->getFloat("time_step"), 0.02);
        QCOMPARE(QString::fromStdString(g.findNode("sim")->getEnum("velocity_method")), QString("direct"));
        QVERIFY(g.findNode("glow")->getColor("color") == (Color{1.0f, 0.45f, 0.1f}));
        QCOMPARE(g.connections().size(), std::size_t(6));
        QVERIFY(g.connections()[0] == (Connection{"logs", "source", "hub", "in"}));
        // Version 1 had no subgrid model and no auto-mollification: the migrated solver runs
        // without either.
        QCOMPARE(g.findNode("sim")->getFloat("subgrid_constant"), 0.0);
        QCOMPARE(g.findNode("sim")->getFloat("auto_mollify"), 0.0);
        // The migrated graph saves as the current version and compiles.
        const std::string text = graphToString(g);
        QVERIFY(text.find("\"version\": 5") != std::string::npos);
        QVERIFY(graphFromString(text) == g);
        CompileResult r = compile(g);
        QVERIFY2(r.scene.has_value(), issuesText(r.issues).c_str());
        QCOMPARE(r.scene->simulation.combustion.rateFactor, 12.0f);
        QVERIFY(r.scene->simulation.bodies.empty());  // the rock was bypassed
    }

    void aVersion2SolverKeepsRunningWithoutTheSubgridModel() {
        // A version 2 file has no subgrid_constant: it meant "no subgrid model", so migration
        // writes 0 and the old preset keeps its look; a solver node made now gets the default.
        std::string text = withoutKey(minimalText(), "subgrid_constant");
        text = withoutKey(text, "auto_mollify");
        text.replace(text.find("\"version\": 5"), 12, "\"version\": 2");
        const Graph g = graphFromString(text);
        QCOMPARE(g.findNode("solver1") ? g.findNode("solver1")->getFloat("subgrid_constant") : -1.0, 0.0);
        QCOMPARE(minimalGraph().findNode("solver1")->getFloat("subgrid_constant"), 0.3);
        const CompileResult r = compile(g);
        QVERIFY2(r.scene.has_value(), issuesText(r.issues).c_str());
        QCOMPARE(r.scene->simulation.solver.subgridConstant, 0.0f);
    }

    void aVersion3SolverKeepsTheVortonsOwnCores() {
        // A version 3 file has no auto_mollify: its velocity solve used the vortons' own core
        // radii, so migration writes 0 (off); a solver node made now mollifies to half a cell.
        std::string text = withoutKey(minimalText(), "auto_mollify");
        text.replace(text.find("\"version\": 5"), 12, "\"version\": 3");
        const Graph g = graphFromString(text);
        QCOMPARE(g.findNode("solver1") ? g.findNode("solver1")->getFloat("auto_mollify") : -1.0, 0.0);
        QCOMPARE(g.findNode("solver1")->getFloat("subgrid_constant"), 0.3);  // a version 3 key is kept
        QCOMPARE(minimalGraph().findNode("solver1")->getFloat("auto_mollify"), 0.5);
        const CompileResult r = compile(g);
        QVERIFY2(r.scene.has_value(), issuesText(r.issues).c_str());
        QCOMPARE(r.scene->simulation.solver.autoMollify, 0.0f);
        QCOMPARE(compile(minimalGraph()).scene->simulation.solver.autoMollify, 0.5f);
    }

    void aVersion4SolverKeepsMovingItsTracersAsTheVortons() {
        // A version 4 solver without tracer_advection (the editor writes every key; a hand-made
        // file may not) moved its tracers with that version's default, the vortons' scheme: migration
        // writes as_vortons, while a solver node made now takes Adams-Bashforth 2.
        std::string text = withoutKey(minimalText(), "tracer_advection");
        text.replace(text.find("\"version\": 5"), 12, "\"version\": 4");
        const Graph g = graphFromString(text);
        QCOMPARE(QString::fromStdString(g.findNode("solver1")->getEnum("tracer_advection")), QString("as_vortons"));
        QCOMPARE(g.findNode("solver1")->getFloat("auto_mollify"), 0.5);  // a version 4 key is kept
        QCOMPARE(QString::fromStdString(minimalGraph().findNode("solver1")->getEnum("tracer_advection")),
                 QString("adams_bashforth"));
        const CompileResult r = compile(g);
        QVERIFY2(r.scene.has_value(), issuesText(r.issues).c_str());
        QVERIFY(r.scene->simulation.solver.tracerAdvection == pyro::TracerAdvection::AsVortons);
        QVERIFY(compile(minimalGraph()).scene->simulation.solver.tracerAdvection ==
                pyro::TracerAdvection::AdamsBashforth2);
    }

    void aFutureVersionIsRefused() {
        std::string text = minimalText();
        text.replace(text.find("\"version\": 5"), 12, "\"version\": 6");
        expectError(text, "/version", "version 6 is from the future");
        std::string zero = minimalText();
        zero.replace(zero.find("\"version\": 5"), 12, "\"version\": 0");
        expectError(zero, "/version", "does not exist");
    }

    void notAPreset() {
        expectError(R"({"format":"blender-nodes","version":2,"nodes":[]})", "/format", "not a Pyrograph preset");
        expectError(R"({"version":2,"nodes":[]})", "", "missing key 'format'");
    }

    void truncatedJson() {
        const std::string text = minimalText();
        expectError(text.substr(0, text.size() / 2), expectedPointerOfTruncation(text), "not valid JSON");
    }

    void aParseErrorInsideAnArrayNamesTheElementBeingRead() {
        auto doc = graphToJson(minimalGraph());
        doc["nodes"][0]["params"]["center"] = {0, 12345, 0};
        std::string text = doc.dump();
        text.replace(text.find("12345"), 5, "-1e999");
        expectError(text, "/nodes/0/params/center/1", "number overflow");
        text = doc.dump();
        text.replace(text.find("12345"), 5, "tru");
        expectError(text, "/nodes/0/params/center/1", "not valid JSON");
    }

    void trailingGarbage() { expectError(minimalText() + "}\n", "", "not valid JSON"); }
    void arrayAtTheRoot() { expectError("[1, 2, 3]", "", "expected an object, found an array"); }
    void emptyDocument() { expectError("", "", "empty document"); }
    void binaryGarbage() { expectError(std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), "", "not valid JSON"); }
    void duplicateKeys() { expectError(R"({"format":"pyrograph-preset","format":"x"})", "/format", "duplicate key"); }

    void wrongTypes() {
        auto doc = graphToJson(minimalGraph());
        doc["nodes"][0]["params"]["vorton_rate"] = "fast";
        expectError(doc.dump(), "/nodes/0/params/vorton_rate", "expected a number, found a string");
        doc = graphToJson(minimalGraph());
        doc["nodes"][1]["params"]["max_vortons"] = 10.5;
        expectError(doc.dump(), "/nodes/1/params/max_vortons", "expected an integer");
        doc = graphToJson(minimalGraph());
        doc["nodes"][0]["params"]["center"] = {1, 2};
        expectError(doc.dump(), "/nodes/0/params/center", "expected an array of 3 numbers");
        doc = graphToJson(minimalGraph());
        doc["nodes"] = "many";
        expectError(doc.dump(), "/nodes", "expected an array, found a string");
    }

    // The viewport holds its camera in floats, at a distance above 0: a saved camera beyond them
    // would show nothing and save back as null.
    void aCameraBeyondTheViewportsNumbersIsRefused() {
        auto doc = graphToJson(minimalGraph());
        doc["editor"]["camera"]["yaw"] = 1e39;
        expectError(doc.dump(), "/editor/camera/yaw", "must fit a float, got 1e+39");
        doc = graphToJson(minimalGraph());
        doc["editor"]["camera"]["target"][1] = -1e300;
        expectError(doc.dump(), "/editor/camera/target/1", "must fit a float");
        doc = graphToJson(minimalGraph());
        doc["editor"]["camera"]["distance"] = 0.0;
        expectError(doc.dump(), "/editor/camera/distance", "must be above 0, got 0");
        doc = graphToJson(minimalGraph());
        doc["editor"]["camera"]["distance"] = 3e38;  // a float still (FLT_MAX is 3.4e38): fine
        QCOMPARE(graphFromString(doc.dump(), "ok.json").camera.distance, 3e38);
    }

    void unknownNodeTypePortAndParam() {
        auto doc = graphToJson(minimalGraph());
        doc["nodes"][0]["type"] = "teleporter";
        expectError(doc.dump(), "/nodes/0/type", "unknown node type 'teleporter'");
        doc = graphToJson(minimalGraph());
        doc["nodes"][0]["params"]["sparkle"] = 1;
        expectError(doc.dump(), "/nodes/0/params/sparkle", "unknown param 'sparkle'");
        doc = graphToJson(minimalGraph());
        doc["connections"][0]["to_port"] = "fuel_line";
        expectError(doc.dump(), "/connections/0/to_port", "unknown port 'fuel_line'");
        doc = graphToJson(minimalGraph());
        doc["connections"][0]["from"] = "ghost";
        expectError(doc.dump(), "/connections/0/from", "dangling connection: no node 'ghost'");
        doc = graphToJson(minimalGraph());
        doc["nodes"][1]["id"] = "emitter1";
        expectError(doc.dump(), "/nodes/1/id", "duplicate node id");
        doc = graphToJson(minimalGraph());
        doc["nodes"][0]["colour"] = "red";
        expectError(doc.dump(), "/nodes/0/colour", "unknown key 'colour'");
    }

    void graphProblemsLoadAndValidateReportsThem() {
        // Cycles, self and duplicate wires load (so the editor can show them) but do not validate.
        auto doc = graphToJson(minimalGraph());
        doc["connections"].push_back(doc["connections"][0]);
        Graph g = graphFromString(doc.dump());
        QVERIFY(hasErrors(validate(g)));
    }

    void aNestingBombIsRefusedBeforeRecursing() {
        const int depth = 100000;
        std::string text = "{\"format\":\"pyrograph-preset\",\"version\":2,\"nodes\":" + std::string(depth, '[') +
                           std::string(depth, ']') + "}";
        try {
            graphFromString(text, "bomb.json");
            QFAIL("accepted a nesting bomb");
        } catch (const PresetError& e) {
            QVERIFY2(e.problem().find("nested more than") != std::string::npos, e.what());
            QVERIFY(e.jsonPath().rfind("/nodes/0/0/0", 0) == 0);
        }
    }

    void filesThatAreNotPresets() {
        QTemporaryDir dir;
        const fs::path d = dir.path().toStdString();
        expectFileError(d / "missing.json", "no such file");
        expectFileError(d, "is a directory");
        writeAll(d / "empty.json", "");
        expectFileError(d / "empty.json", "empty document");
        // A 20 MB file (sparse, so the test stays cheap) is refused without being read.
        { std::ofstream big(d / "big.json", std::ios::binary); big.seekp(20 * 1024 * 1024); big.put(' '); }
        expectFileError(d / "big.json", "file too large");
        writeAll(d / "binary.json", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
        expectFileError(d / "binary.json", "not valid JSON");
    }

private:
    // The parser stops inside the node list, so the pointer names where it was.
    static std::string expectedPointerOfTruncation(const std::string& text) {
        try {
            graphFromString(text.substr(0, text.size() / 2));
        } catch (const PresetError& e) {
            if (e.jsonPath().rfind("/nodes", 0) == 0 || e.jsonPath().rfind("/connections", 0) == 0)
                return e.jsonPath();
        }
        return "<a pointer into /nodes>";
    }
};

QTEST_APPLESS_MAIN(PresetsRoundTripAndRefuseBadInput)
#include "preset_test.moc"
