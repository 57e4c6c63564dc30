#include "clipboard.h"

#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "pyrograph/nodes/json_io.h"

namespace pyro::editor {

using json = nlohmann::ordered_json;  // keys in insertion order, as presets write them

namespace {

json valueToJson(const nodes::ParamValue& v) {
    return std::visit(
        [](const auto& x) -> json {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, nodes::Color>)
                return json::array({x.r, x.g, x.b});
            else if constexpr (std::is_same_v<T, pyro::Vec3>)
                return json::array({x.x, x.y, x.z});
            else
                return json(x);
        },
        v);
}

float component(const json& a, int i, const std::string& where) {
    if (!a.is_array() || a.size() != 3 || !a[i].is_number())
        throw ClipboardError(where + ": expected an array of 3 numbers");
    return a[i].get<float>();
}

nodes::ParamValue valueFromJson(const json& j, const nodes::ParamDecl& decl,
                                const std::string& where) {
    switch (decl.type) {
    case nodes::ParamType::Float:
        if (!j.is_number()) throw ClipboardError(where + ": expected a number");
        return j.get<double>();
    case nodes::ParamType::Int:
        if (!j.is_number_integer()) throw ClipboardError(where + ": expected an integer");
        return j.get<long long>();
    case nodes::ParamType::Bool:
        if (!j.is_boolean()) throw ClipboardError(where + ": expected true or false");
        return j.get<bool>();
    case nodes::ParamType::Enum:
        if (!j.is_string()) throw ClipboardError(where + ": expected an option id");
        return j.get<std::string>();
    case nodes::ParamType::Color:
        return nodes::Color{component(j, 0, where), component(j, 1, where), component(j, 2, where)};
    case nodes::ParamType::Vec3:
        return pyro::Vec3{component(j, 0, where), component(j, 1, where), component(j, 2, where)};
    }
    throw ClipboardError(where + ": unknown parameter type");
}

}  // namespace

NodeBundle bundleFromGraph(const nodes::Graph& graph, const std::vector<std::string>& ids) {
    NodeBundle b;
    std::set<std::string> want(ids.begin(), ids.end());
    for (const auto& n : graph.nodes())  // graph order, so paste keeps it
        if (want.count(n.id)) b.nodes.push_back(n);
    for (const auto& c : graph.connections())
        if (want.count(c.fromNode) && want.count(c.toNode)) b.connections.push_back(c);
    return b;
}

QString bundleToJson(const NodeBundle& bundle) {
    json doc;
    doc["format"] = "pyrograph-clipboard";
    doc["version"] = 1;
    json ns = json::array();
    for (const auto& n : bundle.nodes) {
        json jn;
        jn["id"] = n.id;
        jn["type"] = n.type;
        jn["muted"] = n.muted;
        jn["x"] = n.meta.x;
        jn["y"] = n.meta.y;
        json params = json::object();
        for (const auto& [k, v] : n.params) params[k] = valueToJson(v);
        jn["params"] = params;
        ns.push_back(jn);
    }
    doc["nodes"] = ns;
    json cs = json::array();
    for (const auto& c : bundle.connections)
        cs.push_back({{"from", c.fromNode}, {"fromPort", c.fromPort}, {"to", c.toNode}, {"toPort", c.toPort}});
    doc["connections"] = cs;
    return QString::fromStdString(doc.dump(2));
}

NodeBundle bundleFromJson(const QString& text) {
    // Safely: the clipboard is anyone's text, and a plain parse of deeply nested arrays
    // overflows the stack.
    json doc;
    if (pyro::nodes::parseJsonSafely(text.toStdString(), doc)) throw ClipboardError("clipboard: not JSON");
    if (!doc.is_object() || doc.value("format", std::string()) != "pyrograph-clipboard")
        throw ClipboardError("clipboard: not Pyrograph nodes");
    NodeBundle b;
    const json& ns = doc.contains("nodes") ? doc["nodes"] : json::array();
    if (!ns.is_array()) throw ClipboardError("clipboard: /nodes is not an array");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < ns.size(); ++i) {
        const json& jn = ns[i];
        const std::string where = "clipboard: /nodes/" + std::to_string(i);
        if (!jn.is_object() || !jn.contains("type") || !jn["type"].is_string() ||
            !jn.contains("id") || !jn["id"].is_string())
            throw ClipboardError(where + ": needs string 'id' and 'type'");
        nodes::Node n;
        n.id = jn["id"].get<std::string>();
        n.type = jn["type"].get<std::string>();
        if (!seen.insert(n.id).second) throw ClipboardError(where + ": duplicate id " + n.id);
        const nodes::NodeDecl* decl = nodes::findNodeType(n.type);
        if (!decl) throw ClipboardError(where + ": unknown node type '" + n.type + "'");
        n.muted = jn.value("muted", false);
        n.meta.x = jn.value("x", 0.0);
        n.meta.y = jn.value("y", 0.0);
        const json params = jn.value("params", json::object());
        for (const auto& p : decl->params) {
            if (params.is_object() && params.contains(p.id))
                n.params[p.id] = valueFromJson(params[p.id], p, where + "/params/" + p.id);
            else
                n.params[p.id] = p.defaultValue;
        }
        b.nodes.push_back(std::move(n));
    }
    const json& cs = doc.contains("connections") ? doc["connections"] : json::array();
    if (!cs.is_array()) throw ClipboardError("clipboard: /connections is not an array");
    for (const auto& jc : cs) {
        if (!jc.is_object()) continue;
        nodes::Connection c{jc.value("from", std::string()), jc.value("fromPort", std::string()),
                            jc.value("to", std::string()), jc.value("toPort", std::string())};
        if (seen.count(c.fromNode) && seen.count(c.toNode)) b.connections.push_back(c);
    }
    return b;
}

void rebaseBundle(NodeBundle& bundle, const nodes::Graph& target, double dx, double dy) {
    std::map<std::string, std::string> rename;
    std::set<std::string> taken;
    for (const auto& n : target.nodes()) taken.insert(n.id);
    for (auto& n : bundle.nodes) {
        std::string id;
        for (int k = 1;; ++k) {
            id = n.type + std::to_string(k);
            if (!taken.count(id)) break;
        }
        taken.insert(id);
        rename[n.id] = id;
        n.id = id;
        n.meta.x += dx;
        n.meta.y += dy;
    }
    for (auto& c : bundle.connections) {
        c.fromNode = rename[c.fromNode];
        c.toNode = rename[c.toNode];
    }
}

}  // namespace pyro::editor
