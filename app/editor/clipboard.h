// Copy/paste format: JSON text holding a set of nodes and the wires between them.
//   {"format": "pyrograph-clipboard", "version": 1, "nodes": [...], "connections": [...]}
// Node ids are rewritten on paste so they never clash with the target graph.
#pragma once

#include <QString>
#include <stdexcept>
#include <string>
#include <vector>

#include "pyrograph/nodes/graph.h"

namespace pyro::editor {

inline constexpr const char* kClipboardMime = "application/x-pyrograph-nodes";

struct NodeBundle {
    std::vector<nodes::Node> nodes;
    std::vector<nodes::Connection> connections;  // only between nodes of the bundle
};

class ClipboardError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The nodes with the given ids and the wires among them.
NodeBundle bundleFromGraph(const nodes::Graph& graph, const std::vector<std::string>& ids);
QString bundleToJson(const NodeBundle& bundle);
// Throws ClipboardError for text that is not a valid bundle (unknown type, wrong value type).
NodeBundle bundleFromJson(const QString& text);
// Gives every node a fresh id unique in `target` (and within the bundle), fixes the wires,
// and shifts positions by (dx, dy).
void rebaseBundle(NodeBundle& bundle, const nodes::Graph& target, double dx, double dy);

}  // namespace pyro::editor
