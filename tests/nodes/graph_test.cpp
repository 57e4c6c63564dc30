// The graph API refuses illegal wires with a reason, and keeps its invariants.
#include <limits>

#include "helpers.h"

using namespace testing;

class GraphRefusesIllegalWires : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void aCycleIsRefused() {
        Graph g = minimalGraph();
        g.addNode("merge", "m1");
        g.addNode("merge", "m2");
        g.addNode("merge", "m3");
        wire(g, "m1", "out", "m2", "in");
        wire(g, "m2", "out", "m3", "in");
        ConnectCheck c = g.canConnect({"m3", "out", "m1", "in"});
        QVERIFY(!c.ok);
        QVERIFY2(c.reason.find("would create a cycle") != std::string::npos, c.reason.c_str());
        QVERIFY_THROWS_EXCEPTION(GraphError, g.connect({"m3", "out", "m1", "in"}));
        QCOMPARE(g.connections().size(), std::size_t(4));
    }

    void reasonsNameTheProblem() {
        Graph g = minimalGraph();
        g.addNode("sphere_body", "ball");
        g.addNode("merge", "m1");
        auto reason = [&](const Connection& c) {
            ConnectCheck r = g.canConnect(c);
            return r.ok ? std::string("ok") : r.reason;
        };
        QVERIFY(reason({"ball", "body", "solver1", "sources"}).find("type mismatch: Body output to Source input") == 0);
        QVERIFY(reason({"emitter1", "source", "ball", "body"}).find("output-to-output") == 0);
        QVERIFY(reason({"m1", "out", "m1", "in"}).find("self connection") == 0);
        QVERIFY(reason({"emitter1", "nozzle", "solver1", "sources"}).find("unknown port 'nozzle'") == 0);
        QVERIFY(reason({"emitter1", "source", "solver1", "fuel_line"}).find("unknown port 'fuel_line'") == 0);
        QVERIFY(reason({"ghost", "source", "solver1", "sources"}).find("unknown node 'ghost'") == 0);
        QVERIFY(reason({"solver1", "sources", "m1", "in"}).find("is an input") != std::string::npos);
        QVERIFY(reason({"emitter1", "source", "solver1", "sources"}).find("duplicate connection") == 0);
        QCOMPARE(reason({"emitter1", "source", "m1", "in"}), std::string("ok"));
    }

    void aSingleInputKeepsOneWire() {
        Graph g = minimalGraph();
        g.addNode("solver", "solver2");
        auto replaced = g.connect({"solver2", "simulation", "output1", "simulation"});
        QVERIFY(replaced.has_value());
        QCOMPARE(QString::fromStdString(replaced->fromNode), QString("solver1"));
        QCOMPARE(g.inputsOf("output1", "simulation").size(), std::size_t(1));
        // A multiple input keeps them all.
        g.addNode("emitter", "emitter2");
        QVERIFY(!g.connect({"emitter2", "source", "solver1", "sources"}).has_value());
        QCOMPARE(g.inputsOf("solver1", "sources").size(), std::size_t(2));
    }

    void removingANodeRemovesAndReturnsItsWires() {
        Graph g = minimalGraph();
        auto wires = g.removeNode("solver1");
        QCOMPARE(wires.size(), std::size_t(2));
        QVERIFY(g.connections().empty());
        QVERIFY(!g.findNode("solver1"));
        QVERIFY_THROWS_EXCEPTION(GraphError, g.removeNode("solver1"));
    }

    void nodesGetFreshIdsAndDefaults() {
        Graph g;
        QCOMPARE(QString::fromStdString(g.addNode("emitter")), QString("emitter1"));
        QCOMPARE(QString::fromStdString(g.addNode("emitter")), QString("emitter2"));
        QVERIFY_THROWS_EXCEPTION(GraphError, g.addNode("emitter", "emitter1"));
        QVERIFY_THROWS_EXCEPTION(GraphError, g.addNode("warp_drive"));
        const Node* n = g.findNode("emitter1");
        QCOMPARE(n->params.size(), findNodeType("emitter")->params.size());
        QCOMPARE(n->getFloat("vorton_rate"), 100.0);
        QCOMPARE(g.indexOf("emitter2"), std::size_t(1));
        QCOMPARE(g.indexOf("nope"), std::size_t(-1));
    }

    void setParamChecksTheValueType() {
        Graph g = minimalGraph();
        QVERIFY_THROWS_EXCEPTION(GraphError, g.setParam("emitter1", "vorton_rate", std::string("many")));
        QVERIFY_THROWS_EXCEPTION(GraphError, g.setParam("emitter1", "no_such_param", 1.0));
        QVERIFY_THROWS_EXCEPTION(GraphError, g.setParam("nobody", "vorton_rate", 1.0));
        g.setParam("emitter1", "vorton_rate", 7LL);  // a whole number is accepted for a float
        QCOMPARE(g.findNode("emitter1")->getFloat("vorton_rate"), 7.0);
        QVERIFY_THROWS_EXCEPTION(GraphError, g.findNode("emitter1")->getInt("vorton_rate"));
    }

    void reinsertingANodeRestoresTheGraph() {
        Graph g = minimalGraph();
        Graph before = g;
        const std::size_t index = g.indexOf("solver1");
        Node n = *g.findNode("solver1");
        auto wires = g.removeNode("solver1");
        g.insertNode(n, index);
        for (const Connection& c : wires) g.connect(c);
        QVERIFY(g == before);
        QVERIFY_THROWS_EXCEPTION(GraphError, g.insertNode(n));
    }

    // Undo needs every wire back at its index (Output's layers are drawn in wire order): the
    // API says where a removed or replaced wire was, and puts a wire back at an index.
    void removedAndReplacedWiresGoBackToTheirIndices() {
        Graph g = minimalGraph();  // wires: emitter1->solver1, solver1->output1.simulation
        for (const char* id : {"l1", "l2", "l3"}) addAndWire(g, "render_layer", id);
        const Graph before = g;
        QCOMPARE(g.indexOfConnection({"l2", "layer", "output1", "layers"}), std::size_t(3));
        QCOMPARE(g.indexOfConnection({"l2", "layer", "solver1", "sources"}), std::size_t(-1));

        // A node in the middle of the wire list: its wires' indices, then back in that order.
        const std::size_t index = g.indexOf("l2");
        const Node l2 = *g.findNode("l2");
        std::vector<std::size_t> at;
        const auto wires = g.removeNode("l2", &at);
        QCOMPARE(wires.size(), std::size_t(1));
        QCOMPARE(at, std::vector<std::size_t>{3});
        g.insertNode(l2, index);
        for (std::size_t k = 0; k < wires.size(); ++k) g.insertConnectionUnchecked(wires[k], at[k]);
        QVERIFY(g == before);

        // A node with several wires, not adjacent in the list.
        g.addNode("solver", "solver2");
        const Graph withSolver2 = g;
        at.clear();
        const auto solverWires = g.removeNode("solver1", &at);
        QCOMPARE(at, (std::vector<std::size_t>{0, 1}));
        g.insertNode(*withSolver2.findNode("solver1"), withSolver2.indexOf("solver1"));
        for (std::size_t k = 0; k < solverWires.size(); ++k) g.insertConnectionUnchecked(solverWires[k], at[k]);
        QVERIFY(g == withSolver2);

        // connect() appends, and says where the single-input wire it replaced was.
        std::size_t replacedAt = 99;
        const auto replaced = g.connect({"solver2", "simulation", "output1", "simulation"}, &replacedAt);
        QVERIFY(replaced.has_value());
        QCOMPARE(replacedAt, std::size_t(1));
        QCOMPARE(g.connections().back(), (Connection{"solver2", "simulation", "output1", "simulation"}));
        QVERIFY(g.disconnect(g.connections().back()));
        g.insertConnectionUnchecked(*replaced, replacedAt);
        QVERIFY(g == withSolver2);
        // No replacement (a multiple input): nothing returned, the index is left alone.
        g.addNode("emitter", "emitter2");
        replacedAt = 99;
        QVERIFY(!g.connect({"emitter2", "source", "solver1", "sources"}, &replacedAt).has_value());
        QCOMPARE(replacedAt, std::size_t(99));
    }

    // Values a preset cannot hold (NaN, Inf; JSON would write null) are refused by
    // canSetParam with a reason; setParam itself stores any value of the right type, so
    // validate() can be tested on such graphs.
    void canSetParamRefusesNonFiniteValuesWithAReason() {
        Graph g = minimalGraph();
        g.addNode("render_layer", "layer1");
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const double inf = std::numeric_limits<double>::infinity();
        const float finf = std::numeric_limits<float>::infinity();
        const std::pair<std::pair<const char*, const char*>, ParamValue> refused[] = {
            {{"emitter1", "temperature"}, nan},
            {{"emitter1", "temperature"}, inf},
            {{"emitter1", "temperature"}, -inf},
            {{"emitter1", "velocity"}, pyro::Vec3{0, finf, 0}},
            {{"emitter1", "velocity"}, pyro::Vec3{std::numeric_limits<float>::quiet_NaN(), 0, 0}},
            {{"layer1", "color"}, Color{1, 1, -finf}},
        };
        for (const auto& [where, value] : refused) {
            const ParamCheck c = g.canSetParam(where.first, where.second, value);
            QVERIFY(!c.ok);
            QVERIFY2(c.reason.find("not finite") != std::string::npos, c.reason.c_str());
            QVERIFY2(c.reason.find(std::string("param '") + where.second + "'") != std::string::npos, c.reason.c_str());
        }
        QVERIFY(g.canSetParam("emitter1", "temperature", 900.0).ok);
        QVERIFY(g.canSetParam("emitter1", "temperature", 900LL).ok);  // a whole number for a float
        QVERIFY(g.canSetParam("emitter1", "velocity", pyro::Vec3{0, 2, 0}).ok);
        QVERIFY(g.canSetParam("layer1", "color", Color{1, 0.5f, 0}).ok);
        QVERIFY(g.canSetParam("solver1", "max_vortons", 100LL).ok);
        QVERIFY(g.canSetParam("emitter1", "vorton_rate", std::string("many")).reason.find("expected a float") !=
                std::string::npos);
        QVERIFY(g.canSetParam("emitter1", "no_such_param", 1.0).reason.find("unknown param") != std::string::npos);
        QVERIFY(g.canSetParam("nobody", "temperature", 1.0).reason.find("no node 'nobody'") != std::string::npos);
    }
};

QTEST_APPLESS_MAIN(GraphRefusesIllegalWires)
#include "graph_test.moc"
