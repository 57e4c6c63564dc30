#include "clipboard.h"

#include <cmath>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "pyrograph/nodes/json_io.h"
#include "pyrograph/nodes/preset.h"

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

// A pasted value is checked as a preset's is (its type, an enum's options, a float's range),
// so that a paste cannot put into the graph what saving would write and loading refuse.
nodes::ParamValue valueFromJson(const json& j, const nodes::ParamDecl& decl, const std::string& where) {
    try {
        return nodes::paramFromJson(decl, j, "clipboard", where);
    } catch (const nodes::PresetError& e) {
        throw ClipboardError(e.jsonPath() + ": " + e.problem());  // the path begins "clipboard: /nodes/..."
    }
}

// The optional member `key` of `j`: `fallback` when absent, else `want`'s check or an error.
template <class T>
T optional(const json& j, const char* key, T fallback, bool (json::*want)() const, const char* expected,
           const std::string& where) {
    const auto it = j.find(key);
    if (it == j.end()) return fallback;
    if (!((*it).*want)()) throw ClipboardError(where + "/" + key + ": expected " + expected);
    return it->template get<T>();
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

namespace {

NodeBundle bundleFromDocument(const json& doc) {
    const auto format = doc.is_object() ? doc.find("format") : doc.end();
    if (!doc.is_object() || format == doc.end() || !format->is_string() ||
        format->get<std::string>() != "pyrograph-clipboard")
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
        n.muted = optional(jn, "muted", false, &json::is_boolean, "true or false", where);
        n.meta.x = optional(jn, "x", 0.0, &json::is_number, "a number", where);
        n.meta.y = optional(jn, "y", 0.0, &json::is_number, "a number", where);
        if (!std::isfinite(n.meta.x) || !std::isfinite(n.meta.y)) throw ClipboardError(where + ": position out of range");
        const json params = jn.contains("params") ? jn["params"] : json::object();
        if (!params.is_object()) throw ClipboardError(where + "/params: expected an object");
        for (const auto& p : decl->params) {
            if (params.contains(p.id))
                n.params[p.id] = valueFromJson(params[p.id], p, where + "/params/" + p.id);
            else
                n.params[p.id] = p.defaultValue;
        }
        b.nodes.push_back(std::move(n));
    }
    const json& cs = doc.contains("connections") ? doc["connections"] : json::array();
    if (!cs.is_array()) throw ClipboardError("clipboard: /connections is not an array");
    for (std::size_t i = 0; i < cs.size(); ++i) {
        const json& jc = cs[i];
        const std::string where = "clipboard: /connections/" + std::to_string(i);
        if (!jc.is_object()) throw ClipboardError(where + ": expected an object");
        auto text = [&](const char* key) {
            return optional(jc, key, std::string(), &json::is_string, "a string", where);
        };
        nodes::Connection c{text("from"), text("fromPort"), text("to"), text("toPort")};
        if (seen.count(c.fromNode) && seen.count(c.toNode)) b.connections.push_back(c);
    }
    return b;
}

}  // namespace

NodeBundle bundleFromJson(const QString& text) {
    // Safely: the clipboard is anyone's text, and a plain parse of deeply nested arrays
    // overflows the stack.
    json doc;
    if (pyro::nodes::parseJsonSafely(text.toStdString(), doc)) throw ClipboardError("clipboard: not JSON");
    try {
        return bundleFromDocument(doc);
    } catch (const json::exception& e) {  // a check missed above: still a refusal, never a crash
        throw ClipboardError(std::string("clipboard: ") + e.what());
    }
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
