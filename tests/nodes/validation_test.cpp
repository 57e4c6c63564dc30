// Every validation error is reported, naming the node and the problem.
#include <cmath>
#include <limits>

#include "helpers.h"

using namespace testing;

namespace {

// True if some error names `node` (empty: graph-level) and its text contains `words`.
bool reports(const std::vector<Issue>& issues, const std::string& node, const std::string& words) {
    for (const Issue& i : issues)
        if (i.severity == Severity::Error && i.nodeId == node && i.toString().find(words) != std::string::npos)
            return true;
    return false;
}

#define QVERIFY_REPORTS(graph, node, words)                                                          \
    do {                                                                                             \
        const auto issues_ = validate(graph);                                                        \
        QVERIFY2(reports(issues_, node, words), ("expected an error on '" + std::string(node) +      \
                                                 "' saying '" + words + "', got:\n" + issuesText(issues_)).c_str()); \
        QVERIFY(!compile(graph).scene);                                                              \
    } while (0)

}  // namespace

class EveryValidationErrorIsReported : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void aCompleteGraphHasNoErrors() {
        Graph g = minimalGraph();
        auto issues = validate(g);
        QVERIFY2(!hasErrors(issues), issuesText(issues).c_str());
    }

    void unknownNodeType() {
        Graph g = minimalGraph();
        Node n;
        n.id = "mystery1";
        n.type = "teleporter";
        g.insertNode(n);
        QVERIFY_REPORTS(g, "mystery1", "unknown node type 'teleporter'");
    }

    void unknownParam() {
        Graph g = minimalGraph();
        Node n = *g.findNode("emitter1");
        g.removeNode("emitter1");
        n.params["colour_of_magic"] = 8.0;
        g.insertNode(n);
        wire(g, "emitter1", "source", "solver1", "sources");
        QVERIFY_REPORTS(g, "emitter1", "param 'colour_of_magic': unknown param");
    }

    void missingRequiredInput() {
        Graph g = minimalGraph();
        g.disconnect({"solver1", "simulation", "output1", "simulation"});
        QVERIFY_REPORTS(g, "output1", "port 'simulation': missing required input");
    }

    void typeMismatch() {
        Graph g = minimalGraph();
        g.addNode("sphere_body", "ball");
        g.insertConnectionUnchecked({"ball", "body", "solver1", "sources"});
        QVERIFY_REPORTS(g, "solver1", "type mismatch: Body output to Source input");
    }

    void valueOfTheWrongType() {
        Graph g = minimalGraph();
        Node n = *g.findNode("emitter1");
        g.removeNode("emitter1");
        n.params["vorton_rate"] = std::string("lots");
        g.insertNode(n);
        wire(g, "emitter1", "source", "solver1", "sources");
        QVERIFY_REPORTS(g, "emitter1", "param 'vorton_rate': type mismatch: expected a float");
    }

    void danglingConnection() {
        Graph g = minimalGraph();
        g.insertConnectionUnchecked({"ghost", "source", "solver1", "sources"});
        QVERIFY_REPORTS(g, "solver1", "dangling connection: no node 'ghost'");
    }

    void duplicateConnection() {
        Graph g = minimalGraph();
        g.insertConnectionUnchecked({"emitter1", "source", "solver1", "sources"});
        QVERIFY_REPORTS(g, "solver1", "duplicate connection");
    }

    void selfConnection() {
        Graph g = minimalGraph();
        g.addNode("merge", "m1");
        wire(g, "emitter1", "source", "m1", "in");
        g.insertConnectionUnchecked({"m1", "out", "m1", "in"});
        QVERIFY_REPORTS(g, "m1", "self connection");
    }

    void outputToOutput() {
        Graph g = minimalGraph();
        g.addNode("emitter", "emitter2");
        g.insertConnectionUnchecked({"emitter2", "source", "emitter1", "source"});
        QVERIFY_REPORTS(g, "emitter1", "output-to-output");
    }

    void twoWiresIntoASingleInput() {
        Graph g = minimalGraph();
        g.addNode("solver", "solver2");
        g.insertConnectionUnchecked({"solver2", "simulation", "output1", "simulation"});
        QVERIFY_REPORTS(g, "output1", "accepts one wire but has 2");
    }

    void cycle() {
        Graph g = minimalGraph();
        g.addNode("merge", "m1");
        g.addNode("merge", "m2");
        wire(g, "emitter1", "source", "m1", "in");
        wire(g, "m1", "out", "m2", "in");
        wire(g, "m2", "out", "solver1", "sources");
        g.insertConnectionUnchecked({"m2", "out", "m1", "in"});
        QVERIFY_REPORTS(g, "m1", "cycle: m1 -> m2 -> m1");
    }

    void valueOutOfRange() {
        Graph g = minimalGraph();
        g.setParam("emitter1", "vorton_rate", -3.0);
        QVERIFY_REPORTS(g, "emitter1", "param 'vorton_rate': value -3 is outside the allowed range [0, 100000] 1/s");
        g.setParam("emitter1", "vorton_rate", 100.0);
        g.setParam("solver1", "max_vortons", -5LL);  // a negative count
        QVERIFY_REPORTS(g, "solver1", "param 'max_vortons': value -5 is outside");
        g.setParam("solver1", "max_vortons", 4096LL);
        g.setParam("emitter1", "center", pyro::Vec3{0, 1e9f, 0});  // huge
        QVERIFY_REPORTS(g, "emitter1", "param 'center': component y value 1000000000 is outside");
    }

    void notANumberAndInfinity() {
        Graph g = minimalGraph();
        g.setParam("emitter1", "temperature", std::numeric_limits<double>::quiet_NaN());
        QVERIFY_REPORTS(g, "emitter1", "param 'temperature': value is not finite");
        g.setParam("emitter1", "temperature", 300.0);
        g.setParam("emitter1", "velocity", pyro::Vec3{0, std::numeric_limits<float>::infinity(), 0});
        QVERIFY_REPORTS(g, "emitter1", "param 'velocity': component y value is not finite");
    }

    void unknownEnumOption() {
        Graph g = minimalGraph();
        g.setParam("emitter1", "shape", std::string("torus"));
        QVERIFY_REPORTS(g, "emitter1", "unknown option 'torus'");
    }

    void twoSolvers() {
        Graph g = minimalGraph();
        g.addNode("solver", "solver2");
        QVERIFY_REPORTS(g, "solver2", "two Solver nodes ('solver1' and 'solver2')");
    }

    void twoCombustionNodes() {
        Graph g = minimalGraph();
        addAndWire(g, "combustion", "c1");
        addAndWire(g, "combustion", "c2");
        QVERIFY_REPORTS(g, "c2", "two Combustion nodes");
        g.setMuted("c2", true);  // a muted duplicate is harmless
        QVERIFY(!hasErrors(validate(g)));
    }

    void noEmitter() {
        Graph g = minimalGraph();
        g.removeNode("emitter1");
        QVERIFY_REPORTS(g, "", "no emitter or initial shape");
        g.addNode("emitter", "loose");  // present but not wired to the solver
        QVERIFY_REPORTS(g, "solver1", "no emitter or initial shape reaches the solver");
    }

    void noSolver() {
        Graph g = minimalGraph();
        g.removeNode("solver1");
        QVERIFY_REPORTS(g, "", "no solver");
    }

    void noOutput() {
        Graph g = minimalGraph();
        g.removeNode("output1");
        QVERIFY_REPORTS(g, "", "no output");
    }

    void mutedSolver() {
        Graph g = minimalGraph();
        g.setMuted("solver1", true);
        QVERIFY_REPORTS(g, "solver1", "cannot be muted");
    }

    void fractionsAboveOne() {
        Graph g = minimalGraph();
        g.setParam("emitter1", "fuel", 0.8);
        g.setParam("emitter1", "smoke", 0.5);
        QVERIFY(!hasErrors(validate(g)));  // each value is in range; the sum is a compile-time check
        CompileResult r = compile(g);
        QVERIFY(!r.scene);
        QVERIFY(reports(r.issues, "emitter1", "add up to more than 1"));
    }

    void bakeRangeBackwards() {
        Graph g = minimalGraph();
        g.setParam("output1", "bake_start", 50LL);
        g.setParam("output1", "bake_end", 10LL);
        CompileResult r = compile(g);
        QVERIFY(!r.scene);
        QVERIFY(reports(r.issues, "output1", "bake end (10) is before bake start (50)"));
    }

    // A loop crossfade takes its frames from the sheet's first cells: it cannot be longer. Only
    // the flipbook export uses it, so it is a warning: the graph still compiles.
    void aLoopLongerThanTheSheetIsAWarning() {
        Graph g = minimalGraph();
        g.setParam("output1", "flipbook_rows", 2LL);
        g.setParam("output1", "flipbook_columns", 3LL);
        g.setParam("output1", "flipbook_loop", 6LL);
        auto warned = [](const CompileResult& r) {
            for (const Issue& i : r.issues)
                if (i.nodeId == "output1" && i.field == "flipbook_loop" && i.severity == Severity::Warning &&
                    i.toString().find("the loop crossfade (7 cells) is longer than the sheet (6 cells)") != std::string::npos)
                    return true;
            return false;
        };
        CompileResult fits = compile(g);
        QVERIFY(fits.scene);
        for (const Issue& i : fits.issues) QVERIFY(i.field != "flipbook_loop");
        g.setParam("output1", "flipbook_loop", 7LL);
        CompileResult r = compile(g);
        QVERIFY(r.scene);
        QVERIFY(!hasErrors(r.issues));
        QVERIFY(warned(r));
    }

    void aKeyLightWithoutADirection() {
        Graph g = minimalGraph();
        g.setParam("output1", "key_light_direction", pyro::Vec3{0, 0, 0});
        CompileResult r = compile(g);
        QVERIFY(!r.scene);
        QVERIFY(reports(r.issues, "output1", "the key light needs a direction"));
    }

    void anUnconnectedNodeIsOnlyAWarning() {
        Graph g = minimalGraph();
        g.addNode("wind", "stray");
        auto issues = validate(g);
        QVERIFY(!hasErrors(issues));
        bool warned = false;
        for (const Issue& i : issues) warned = warned || (i.nodeId == "stray" && i.severity == Severity::Warning);
        QVERIFY(warned);
        QVERIFY(compile(g).scene->simulation.winds.empty());
    }
};

QTEST_APPLESS_MAIN(EveryValidationErrorIsReported)
#include "validation_test.moc"
