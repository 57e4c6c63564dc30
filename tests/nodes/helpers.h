// Small graph builders shared by the nodes tests.
#pragma once

#include <QtTest/QtTest>

#include <string>

#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/graph.h"

namespace testing {

using namespace pyro::nodes;

inline void wire(Graph& g, const std::string& from, const std::string& fromPort, const std::string& to,
                 const std::string& toPort) {
    g.connect({from, fromPort, to, toPort});
}

// emitter1 -> solver1 -> output1: the smallest graph that compiles.
inline Graph minimalGraph() {
    Graph g;
    g.name = "minimal";
    g.addNode("emitter", "emitter1");
    g.addNode("solver", "solver1");
    g.addNode("output", "output1");
    wire(g, "emitter1", "source", "solver1", "sources");
    wire(g, "solver1", "simulation", "output1", "simulation");
    return g;
}

// Adds a node of `type` and wires its only output into the solver (or the output for layers).
inline std::string addAndWire(Graph& g, const std::string& type, const std::string& id = {}) {
    const std::string n = g.addNode(type, id);
    const NodeDecl& d = *findNodeType(type);
    const PortDecl& out = d.outputs.front();
    switch (out.type) {
        case PortType::Source: wire(g, n, out.id, "solver1", "sources"); break;
        case PortType::Physics: wire(g, n, out.id, "solver1", "physics"); break;
        case PortType::Body: wire(g, n, out.id, "solver1", "bodies"); break;
        case PortType::Layer: wire(g, n, out.id, "output1", "layers"); break;
        case PortType::Simulation: break;
    }
    return n;
}

inline std::string issuesText(const std::vector<Issue>& issues) {
    std::string s;
    for (const Issue& i : issues) s += (i.severity == Severity::Error ? "error: " : "warning: ") + i.toString() + "\n";
    return s;
}

inline CompiledScene compileOk(const Graph& g) {
    CompileResult r = compile(g);
    if (!r.scene) {
        QTest::qFail(("graph does not compile:\n" + issuesText(r.issues)).c_str(), __FILE__, __LINE__);
        return {};
    }
    return *r.scene;
}

inline bool hasStage(const CompiledScene& s, pyro::StageId id) {
    for (pyro::StageId x : s.simulation.stages)
        if (x == id) return true;
    return false;
}

}  // namespace testing
