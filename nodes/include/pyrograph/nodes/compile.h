// Validation and compilation: pure functions of the graph.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pyrograph/nodes/graph.h"
#include "pyrograph/nodes/scene.h"

namespace pyro::nodes {

enum class Severity { Warning, Error };

// One validation result, shown on the node in the editor and printed by the CLI.
struct Issue {
    Severity severity = Severity::Error;
    std::string nodeId;  // empty for graph-level problems (e.g. "no emitter")
    std::string field;   // param or port id, may be empty
    std::string message;
    std::string fieldKind = "param";  // what `field` names: "param" or "port"
    std::string toString() const;  // "node 'emitter1', param 'rate': value -3 below minimum 0"
};

// Everything wrong with the graph: unknown types, missing required inputs, type mismatches,
// cycles, out-of-range or non-finite values, duplicate unique nodes, no emitter...
std::vector<Issue> validate(const Graph& graph);
bool hasErrors(const std::vector<Issue>& issues);

// Context handed to each node's compile function.
struct CompileContext {
    const Graph& graph;
    CompiledScene scene;
    std::vector<Issue> issues;
    // Processes present in the graph. compile() turns this into scene.simulation.stages,
    // in defaultStages() order: a process without a node does not run.
    std::set<pyro::StageId> stages;
};

struct CompileResult {
    std::optional<CompiledScene> scene;  // empty when there were errors
    std::vector<Issue> issues;
};

// Validates, then compiles. Never throws for a bad graph: problems are issues.
CompileResult compile(const Graph& graph);

}  // namespace pyro::nodes
