#include "pyrograph/nodes/graph.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

namespace pyro::nodes {

// ---- Node -----------------------------------------------------------------------------------

const NodeDecl& Node::decl() const {
    const NodeDecl* d = findNodeType(type);
    if (!d) throw GraphError("node '" + id + "': unknown node type '" + type + "'");
    return *d;
}

namespace {

template <class T>
const T& getAs(const Node& n, const std::string& param, const char* what) {
    auto it = n.params.find(param);
    if (it == n.params.end()) throw GraphError("node '" + n.id + "': no param '" + param + "'");
    const T* v = std::get_if<T>(&it->second);
    if (!v) throw GraphError("node '" + n.id + "', param '" + param + "': not a " + what);
    return *v;
}

bool valueMatches(ParamType t, const ParamValue& v) {
    switch (t) {
        case ParamType::Float: return std::holds_alternative<double>(v);
        case ParamType::Int: return std::holds_alternative<long long>(v);
        case ParamType::Bool: return std::holds_alternative<bool>(v);
        case ParamType::Enum: return std::holds_alternative<std::string>(v);
        case ParamType::Color: return std::holds_alternative<Color>(v);
        case ParamType::Vec3: return std::holds_alternative<pyro::Vec3>(v);
    }
    return false;
}

bool sameNode(const Node& a, const Node& b) {
    return a.id == b.id && a.type == b.type && a.params == b.params && a.muted == b.muted &&
           a.meta.x == b.meta.x && a.meta.y == b.meta.y && a.meta.collapsed == b.meta.collapsed;
}

}  // namespace

double Node::getFloat(const std::string& p) const { return getAs<double>(*this, p, "float"); }
long long Node::getInt(const std::string& p) const { return getAs<long long>(*this, p, "int"); }
bool Node::getBool(const std::string& p) const { return getAs<bool>(*this, p, "bool"); }
const std::string& Node::getEnum(const std::string& p) const { return getAs<std::string>(*this, p, "enum"); }
Color Node::getColor(const std::string& p) const { return getAs<Color>(*this, p, "color"); }
pyro::Vec3 Node::getVec3(const std::string& p) const { return getAs<pyro::Vec3>(*this, p, "vec3"); }

// ---- Graph ----------------------------------------------------------------------------------

const Node* Graph::findNode(const std::string& id) const {
    for (const Node& n : nodes_)
        if (n.id == id) return &n;
    return nullptr;
}

Node* Graph::findNode(const std::string& id) {
    for (Node& n : nodes_)
        if (n.id == id) return &n;
    return nullptr;
}

std::size_t Graph::indexOf(const std::string& nodeId) const {
    for (std::size_t i = 0; i < nodes_.size(); ++i)
        if (nodes_[i].id == nodeId) return i;
    return std::size_t(-1);
}

std::string Graph::uniqueId(const std::string& type) const {
    for (int i = 1;; ++i) {
        std::string id = type + std::to_string(i);
        if (!findNode(id)) return id;
    }
}

std::string Graph::addNode(const std::string& type, const std::string& id, NodeMeta meta) {
    const NodeDecl* d = findNodeType(type);
    if (!d) throw GraphError("unknown node type '" + type + "'");
    Node n;
    n.id = id.empty() ? uniqueId(type) : id;
    if (findNode(n.id)) throw GraphError("a node with id '" + n.id + "' already exists");
    n.type = type;
    n.meta = meta;
    for (const ParamDecl& p : d->params) n.params[p.id] = p.defaultValue;
    nodes_.push_back(std::move(n));
    return nodes_.back().id;
}

void Graph::insertNode(const Node& node, std::size_t index) {
    if (node.id.empty()) throw GraphError("a node needs an id");
    if (findNode(node.id)) throw GraphError("a node with id '" + node.id + "' already exists");
    if (index > nodes_.size()) index = nodes_.size();
    nodes_.insert(nodes_.begin() + std::ptrdiff_t(index), node);
}

std::vector<Connection> Graph::removeNode(const std::string& id, std::vector<std::size_t>* wireIndices) {
    const std::size_t i = indexOf(id);
    if (i == std::size_t(-1)) throw GraphError("no node '" + id + "'");
    if (wireIndices) wireIndices->clear();
    std::vector<Connection> removed;
    std::vector<Connection> kept;
    for (std::size_t k = 0; k < connections_.size(); ++k) {
        const Connection& c = connections_[k];
        const bool touches = c.fromNode == id || c.toNode == id;
        if (touches && wireIndices) wireIndices->push_back(k);
        (touches ? removed : kept).push_back(c);
    }
    connections_ = std::move(kept);
    nodes_.erase(nodes_.begin() + std::ptrdiff_t(i));
    return removed;
}

ParamCheck Graph::canSetParam(const std::string& nodeId, const std::string& param,
                              const ParamValue& value) const {
    const Node* n = findNode(nodeId);
    if (!n) return {false, "no node '" + nodeId + "'"};
    const NodeDecl* d = findNodeType(n->type);
    if (!d) return {false, "node '" + nodeId + "': unknown node type '" + n->type + "'"};
    const ParamDecl* p = d->param(param);
    if (!p) return {false, "node '" + nodeId + "': unknown param '" + param + "'"};
    const std::string where = "node '" + nodeId + "', param '" + param + "': ";
    const bool wholeForFloat = p->type == ParamType::Float && std::holds_alternative<long long>(value);
    if (!wholeForFloat && !valueMatches(p->type, value))
        return {false, where + "expected a " + paramTypeName(p->type) + " value"};
    auto finite = [](double x) { return std::isfinite(x); };
    bool ok = true;
    if (const double* f = std::get_if<double>(&value))
        ok = finite(*f);
    else if (const pyro::Vec3* v = std::get_if<pyro::Vec3>(&value))
        ok = finite(v->x) && finite(v->y) && finite(v->z);
    else if (const Color* c = std::get_if<Color>(&value))
        ok = finite(c->r) && finite(c->g) && finite(c->b);
    if (!ok) return {false, where + "value is not finite (NaN or Inf)"};
    return {true, {}};
}

void Graph::setParam(const std::string& nodeId, const std::string& param, const ParamValue& value) {
    Node* n = findNode(nodeId);
    if (!n) throw GraphError("no node '" + nodeId + "'");
    const ParamDecl* p = n->decl().param(param);
    if (!p) throw GraphError("node '" + nodeId + "': unknown param '" + param + "'");
    ParamValue v = value;
    // A whole number given for a float param is taken as that float.
    if (p->type == ParamType::Float && std::holds_alternative<long long>(v))
        v = static_cast<double>(std::get<long long>(v));
    if (!valueMatches(p->type, v))
        throw GraphError("node '" + nodeId + "', param '" + param + "': expected a " + paramTypeName(p->type) +
                         " value");
    n->params[param] = std::move(v);
}

void Graph::setMeta(const std::string& nodeId, const NodeMeta& meta) {
    Node* n = findNode(nodeId);
    if (!n) throw GraphError("no node '" + nodeId + "'");
    n->meta = meta;
}

void Graph::setMuted(const std::string& nodeId, bool muted) {
    Node* n = findNode(nodeId);
    if (!n) throw GraphError("no node '" + nodeId + "'");
    n->muted = muted;
}

ConnectCheck Graph::canConnect(const Connection& c) const {
    const Node* from = findNode(c.fromNode);
    const Node* to = findNode(c.toNode);
    if (!from) return {false, "unknown node '" + c.fromNode + "'"};
    if (!to) return {false, "unknown node '" + c.toNode + "'"};
    if (c.fromNode == c.toNode) return {false, "self connection: node '" + c.fromNode + "' cannot feed itself"};
    const NodeDecl* fd = findNodeType(from->type);
    const NodeDecl* td = findNodeType(to->type);
    if (!fd) return {false, "node '" + from->id + "' has unknown type '" + from->type + "'"};
    if (!td) return {false, "node '" + to->id + "' has unknown type '" + to->type + "'"};
    const PortDecl* out = fd->output(c.fromPort);
    if (!out) {
        if (fd->input(c.fromPort))
            return {false, "port '" + c.fromNode + "." + c.fromPort + "' is an input: wires run from an output"};
        return {false, "unknown port '" + c.fromPort + "' on node '" + c.fromNode + "'"};
    }
    const PortDecl* in = td->input(c.toPort);
    if (!in) {
        if (td->output(c.toPort))
            return {false, "output-to-output: port '" + c.toNode + "." + c.toPort +
                               "' is an output; wires run into an input"};
        return {false, "unknown port '" + c.toPort + "' on node '" + c.toNode + "'"};
    }
    if (out->type != in->type)
        return {false, std::string("type mismatch: ") + portTypeName(out->type) + " output to " +
                           portTypeName(in->type) + " input"};
    for (const Connection& e : connections_)
        if (e == c) return {false, "duplicate connection: these ports are already connected"};
    // Would the new wire close a loop? It does if `from` is reachable downstream of `to`.
    std::set<std::string> seen;
    std::vector<std::string> stack{c.toNode};
    while (!stack.empty()) {
        std::string id = stack.back();
        stack.pop_back();
        if (id == c.fromNode) return {false, "would create a cycle through node '" + c.toNode + "'"};
        if (!seen.insert(id).second) continue;
        for (const Connection& e : connections_)
            if (e.fromNode == id) stack.push_back(e.toNode);
    }
    return {true, {}};
}

std::optional<Connection> Graph::connect(const Connection& c, std::size_t* replacedIndex) {
    ConnectCheck check = canConnect(c);
    if (!check.ok) throw GraphError(check.reason);
    std::optional<Connection> replaced;
    const PortDecl* in = findNodeType(findNode(c.toNode)->type)->input(c.toPort);
    if (!in->multiple) {
        auto it = std::find_if(connections_.begin(), connections_.end(), [&](const Connection& e) {
            return e.toNode == c.toNode && e.toPort == c.toPort;
        });
        if (it != connections_.end()) {
            replaced = *it;
            if (replacedIndex) *replacedIndex = std::size_t(it - connections_.begin());
            connections_.erase(it);
        }
    }
    connections_.push_back(c);
    return replaced;
}

bool Graph::disconnect(const Connection& c) {
    auto it = std::find(connections_.begin(), connections_.end(), c);
    if (it == connections_.end()) return false;
    connections_.erase(it);
    return true;
}

void Graph::insertConnectionUnchecked(const Connection& c, std::size_t index) {
    if (index > connections_.size()) index = connections_.size();
    connections_.insert(connections_.begin() + std::ptrdiff_t(index), c);
}

std::size_t Graph::indexOfConnection(const Connection& c) const {
    auto it = std::find(connections_.begin(), connections_.end(), c);
    return it == connections_.end() ? std::size_t(-1) : std::size_t(it - connections_.begin());
}

std::vector<Connection> Graph::inputsOf(const std::string& nodeId, const std::string& port) const {
    std::vector<Connection> r;
    for (const Connection& c : connections_)
        if (c.toNode == nodeId && (port.empty() || c.toPort == port)) r.push_back(c);
    return r;
}

std::vector<Connection> Graph::outputsOf(const std::string& nodeId, const std::string& port) const {
    std::vector<Connection> r;
    for (const Connection& c : connections_)
        if (c.fromNode == nodeId && (port.empty() || c.fromPort == port)) r.push_back(c);
    return r;
}

bool Graph::operator==(const Graph& o) const {
    if (name != o.name || description != o.description || !(camera == o.camera)) return false;
    if (nodes_.size() != o.nodes_.size() || connections_ != o.connections_) return false;
    for (std::size_t i = 0; i < nodes_.size(); ++i)
        if (!sameNode(nodes_[i], o.nodes_[i])) return false;
    return true;
}

}  // namespace pyro::nodes
