// The graph API refuses illegal wires with a reason, and keeps its invariants.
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
};

QTEST_APPLESS_MAIN(GraphRefusesIllegalWires)
#include "graph_test.moc"
