// The headless graph model: nodes, parameters, wires and editor metadata. No Qt.
// The editor is a view on this model; every edit goes through this API.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pyrograph/nodes/declaration.h"

namespace pyro::nodes {

// Misuse of the graph API (unknown node id or type, illegal wire, wrong value type).
class GraphError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Editor-only data, kept apart from simulation data in presets.
struct NodeMeta {
    double x = 0.0, y = 0.0;  // canvas position
    bool collapsed = false;
};

class Node {
public:
    std::string id;      // stable within a graph, e.g. "emitter1"
    std::string type;    // NodeDecl::type
    std::map<std::string, ParamValue> params;  // every declared param is present
    bool muted = false;  // bypassed: contributes nothing to the compiled scene
    NodeMeta meta;

    const NodeDecl& decl() const;  // throws GraphError if the type is unknown
    double getFloat(const std::string& param) const;
    long long getInt(const std::string& param) const;
    bool getBool(const std::string& param) const;
    const std::string& getEnum(const std::string& param) const;
    Color getColor(const std::string& param) const;
    pyro::Vec3 getVec3(const std::string& param) const;
};

// Editor-only viewport camera, saved in the preset's "editor" object.
struct ViewportCamera {
    pyro::Vec3 target{0.0f, 1.0f, 0.0f};  // m, orbit centre
    double yaw = 30.0;       // degrees about +y
    double pitch = 15.0;     // degrees above the horizon
    double distance = 4.0;   // m from target
    bool operator==(const ViewportCamera&) const = default;
};

struct Connection {
    std::string fromNode, fromPort;  // an output
    std::string toNode, toPort;      // an input
    bool operator==(const Connection&) const = default;
};

struct ConnectCheck {
    bool ok = false;
    std::string reason;  // why not, e.g. "type mismatch: Source output to Body input"
};

struct ParamCheck {
    bool ok = false;
    std::string reason;  // why not, e.g. "node 'emitter1', param 'temperature': value is not finite"
};

class Graph {
public:
    std::string name;         // preset name, used for file names of bakes
    std::string description;
    ViewportCamera camera;    // editor metadata

    const std::vector<Node>& nodes() const { return nodes_; }
    const std::vector<Connection>& connections() const { return connections_; }
    const Node* findNode(const std::string& id) const;
    Node* findNode(const std::string& id);

    // Adds a node with default parameters. id empty => a fresh "<type><n>". Returns the id.
    std::string addNode(const std::string& type, const std::string& id = {}, NodeMeta meta = {});
    // Re-inserts a complete node (undo of a removal, paste). Throws if the id exists.
    void insertNode(const Node& node, std::size_t index = std::size_t(-1));
    // Removes the node and every wire touching it. Returns the removed wires in their order in
    // connections(); *wireIndices (if given) receives the index each had there (ascending), so
    // inserting them back in that order with insertConnectionUnchecked restores the list.
    std::vector<Connection> removeNode(const std::string& id, std::vector<std::size_t>* wireIndices = nullptr);
    // Throws GraphError for an unknown node or param or a value of the wrong type. Any value of
    // the right type is stored, even a non-finite one (validate() reports it); editors check
    // canSetParam first.
    void setParam(const std::string& nodeId, const std::string& param, const ParamValue& value);
    // Whether an edit may store `value`: the node and param exist, the value has the param's
    // type (a whole number for a float param is taken as that float), and a float, vec3 or
    // colour value is finite in every component (JSON cannot hold NaN or Inf: a preset with
    // one would be saved as null and could not be opened again).
    ParamCheck canSetParam(const std::string& nodeId, const std::string& param, const ParamValue& value) const;
    void setMeta(const std::string& nodeId, const NodeMeta& meta);
    void setMuted(const std::string& nodeId, bool muted);

    ConnectCheck canConnect(const Connection& c) const;
    // Throws GraphError with canConnect's reason when refused. The new wire is appended.
    // Connecting to a single input that already has a wire replaces it; the replaced wire is
    // returned, and *replacedIndex (if given) receives the index it had in connections().
    std::optional<Connection> connect(const Connection& c, std::size_t* replacedIndex = nullptr);
    bool disconnect(const Connection& c);
    // Inserts a wire at `index` in connections() (default: appends) without any check (loaders
    // and undo, which put a wire back exactly where it was). validate() reports what is wrong
    // with it (dangling, duplicate, self, cycle, type mismatch).
    void insertConnectionUnchecked(const Connection& c, std::size_t index = std::size_t(-1));
    // Index of the first wire equal to c in connections(); npos when absent.
    std::size_t indexOfConnection(const Connection& c) const;

    std::string uniqueId(const std::string& type) const;
    std::size_t indexOf(const std::string& nodeId) const;  // npos when absent

    // Wires into node's input port / out of its output port.
    std::vector<Connection> inputsOf(const std::string& nodeId, const std::string& port = {}) const;
    std::vector<Connection> outputsOf(const std::string& nodeId, const std::string& port = {}) const;

    bool operator==(const Graph&) const;

private:
    std::vector<Node> nodes_;
    std::vector<Connection> connections_;
};

}  // namespace pyro::nodes
