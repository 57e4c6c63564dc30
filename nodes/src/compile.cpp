// Validation and compilation of a graph into a CompiledScene.
#include "pyrograph/nodes/compile.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "pyrograph/core/errors.h"
#include "number_format.h"

namespace pyro::nodes {

std::string Issue::toString() const {
    std::string s;
    if (!nodeId.empty()) s = "node '" + nodeId + "'";
    if (!field.empty()) s += (s.empty() ? "" : ", ") + fieldKind + " '" + field + "'";
    return s.empty() ? message : s + ": " + message;
}

bool hasErrors(const std::vector<Issue>& issues) {
    return std::any_of(issues.begin(), issues.end(), [](const Issue& i) { return i.severity == Severity::Error; });
}

namespace {

void checkNumber(std::vector<Issue>& out, const Node& n, const ParamDecl& p, double v, const char* component) {
    std::string what = component ? std::string("component ") + component + " " : std::string();
    if (!std::isfinite(v)) {
        out.push_back({Severity::Error, n.id, p.id, what + "value is not finite (NaN or Inf)"});
        return;
    }
    if (v < p.min || v > p.max)
        out.push_back({Severity::Error, n.id, p.id,
                       what + "value " + formatNumber(v) + " is outside the allowed range " + declaredRangeText(p)});
}

void checkParams(std::vector<Issue>& out, const Node& n, const NodeDecl& d) {
    for (const auto& [id, value] : n.params)
        if (!d.param(id)) out.push_back({Severity::Error, n.id, id, "unknown param: the " + d.label + " node has no such parameter"});
    for (const ParamDecl& p : d.params) {
        auto it = n.params.find(p.id);
        if (it == n.params.end()) {
            out.push_back({Severity::Error, n.id, p.id, "missing value"});
            continue;
        }
        const ParamValue& v = it->second;
        auto typeError = [&] {
            out.push_back({Severity::Error, n.id, p.id, std::string("type mismatch: expected a ") +
                                                            paramTypeName(p.type) + " value"});
        };
        switch (p.type) {
            case ParamType::Float:
                if (auto* x = std::get_if<double>(&v)) checkNumber(out, n, p, *x, nullptr); else typeError();
                break;
            case ParamType::Int:
                if (auto* x = std::get_if<long long>(&v)) checkNumber(out, n, p, double(*x), nullptr); else typeError();
                break;
            case ParamType::Bool:
                if (!std::holds_alternative<bool>(v)) typeError();
                break;
            case ParamType::Enum:
                if (auto* x = std::get_if<std::string>(&v)) {
                    bool known = std::any_of(p.options.begin(), p.options.end(),
                                             [&](const EnumOption& o) { return o.id == *x; });
                    if (!known) {
                        std::string list;
                        for (const EnumOption& o : p.options) list += (list.empty() ? "" : ", ") + o.id;
                        out.push_back({Severity::Error, n.id, p.id,
                                       "unknown option '" + *x + "' (expected one of: " + list + ")"});
                    }
                } else {
                    typeError();
                }
                break;
            case ParamType::Color:
                if (auto* c = std::get_if<Color>(&v)) {
                    checkNumber(out, n, p, c->r, "r");
                    checkNumber(out, n, p, c->g, "g");
                    checkNumber(out, n, p, c->b, "b");
                } else {
                    typeError();
                }
                break;
            case ParamType::Vec3:
                if (auto* x = std::get_if<pyro::Vec3>(&v)) {
                    checkNumber(out, n, p, x->x, "x");
                    checkNumber(out, n, p, x->y, "y");
                    checkNumber(out, n, p, x->z, "z");
                } else {
                    typeError();
                }
                break;
        }
    }
}

std::string wireText(const Connection& c) {
    return c.fromNode + "." + c.fromPort + " -> " + c.toNode + "." + c.toPort;
}

bool isSourceType(const std::string& t) { return t == "emitter" || t == "initial_shape"; }

// The wires that make sense structurally: both ends exist with known types, from an output
// to an input of the same type. Only these take part in cycle detection and compilation.
struct WireCheck {
    std::vector<Issue> issues;
    std::vector<const Connection*> good;
};

WireCheck checkWires(const Graph& g) {
    WireCheck r;
    const auto& cs = g.connections();
    for (std::size_t i = 0; i < cs.size(); ++i) {
        const Connection& c = cs[i];
        const std::string where = "connection " + std::to_string(i) + " (" + wireText(c) + ")";
        auto err = [&](std::string node, std::string port, std::string msg) {
            Issue is{Severity::Error, std::move(node), std::move(port), where + ": " + msg};
            is.fieldKind = "port";
            r.issues.push_back(std::move(is));
        };
        const Node* from = g.findNode(c.fromNode);
        const Node* to = g.findNode(c.toNode);
        if (!from || !to) {
            err(from ? c.fromNode : (to ? c.toNode : std::string()), "",
                "dangling connection: no node '" + (from ? c.toNode : c.fromNode) + "'");
            continue;
        }
        const NodeDecl* fd = findNodeType(from->type);
        const NodeDecl* td = findNodeType(to->type);
        if (!fd || !td) continue;  // reported as an unknown node type
        if (c.fromNode == c.toNode) {
            err(c.fromNode, c.toPort, "self connection: a node cannot feed itself");
            continue;
        }
        const PortDecl* out = fd->output(c.fromPort);
        const PortDecl* in = td->input(c.toPort);
        if (!out) {
            err(c.fromNode, c.fromPort, fd->input(c.fromPort) ? "wire starts at an input port (input-to-input)"
                                                              : "unknown port '" + c.fromPort + "'");
            continue;
        }
        if (!in) {
            err(c.toNode, c.toPort, td->output(c.toPort) ? "output-to-output: wire ends at an output port"
                                                         : "unknown port '" + c.toPort + "'");
            continue;
        }
        if (out->type != in->type) {
            err(c.toNode, c.toPort, std::string("type mismatch: ") + portTypeName(out->type) + " output to " +
                                        portTypeName(in->type) + " input");
            continue;
        }
        bool dup = false;
        for (std::size_t j = 0; j < i; ++j) dup = dup || cs[j] == c;
        if (dup) {
            err(c.toNode, c.toPort, "duplicate connection: the same wire appears twice");
            continue;
        }
        r.good.push_back(&c);
    }
    // Single inputs with several wires.
    std::map<std::pair<std::string, std::string>, int> count;
    for (const Connection* c : r.good) ++count[{c->toNode, c->toPort}];
    for (const auto& [key, n] : count) {
        const NodeDecl* d = findNodeType(g.findNode(key.first)->type);
        if (n > 1 && !d->input(key.second)->multiple) {
            Issue is{Severity::Error, key.first, key.second,
                     "input accepts one wire but has " + std::to_string(n)};
            is.fieldKind = "port";
            r.issues.push_back(std::move(is));
        }
    }
    return r;
}

// One cycle per strongly connected loop found by depth-first search, as "a -> b -> a".
std::vector<std::vector<std::string>> findCycles(const Graph& g, const std::vector<const Connection*>& wires) {
    std::map<std::string, std::vector<std::string>> next;
    for (const Connection* c : wires) next[c->fromNode].push_back(c->toNode);
    std::map<std::string, int> state;  // 0 new, 1 on stack, 2 done
    std::vector<std::string> stack;
    std::vector<std::vector<std::string>> cycles;
    std::function<void(const std::string&)> visit = [&](const std::string& id) {
        state[id] = 1;
        stack.push_back(id);
        for (const std::string& to : next[id]) {
            if (state[to] == 1) {
                auto it = std::find(stack.begin(), stack.end(), to);
                std::vector<std::string> cyc(it, stack.end());
                cyc.push_back(to);
                cycles.push_back(std::move(cyc));
            } else if (state[to] == 0) {
                visit(to);
            }
        }
        stack.pop_back();
        state[id] = 2;
    };
    for (const Node& n : g.nodes())
        if (state[n.id] == 0) visit(n.id);
    return cycles;
}

// Nodes whose contribution reaches `root`, walking upstream along good wires. A muted node
// contributes nothing and stops the walk, unless it is a pass-through node.
std::set<std::string> upstreamOf(const Graph& g, const std::vector<const Connection*>& wires,
                                 const std::string& root) {
    std::set<std::string> seen;
    std::vector<std::string> todo{root};
    while (!todo.empty()) {
        std::string id = todo.back();
        todo.pop_back();
        if (!seen.insert(id).second) continue;
        const Node* n = g.findNode(id);
        if (n->muted && !(findNodeType(n->type) && findNodeType(n->type)->passThrough)) continue;
        for (const Connection* c : wires)
            if (c->toNode == id) todo.push_back(c->fromNode);
    }
    return seen;
}

const Node* activeNodeOfType(const Graph& g, const std::string& type) {
    for (const Node& n : g.nodes())
        if (n.type == type && !n.muted) return &n;
    return nullptr;
}

}  // namespace

std::vector<Issue> validate(const Graph& g) {
    std::vector<Issue> out;
    std::set<std::string> ids;
    for (const Node& n : g.nodes()) {
        if (!ids.insert(n.id).second) out.push_back({Severity::Error, n.id, "", "duplicate node id"});
        const NodeDecl* d = findNodeType(n.type);
        if (!d) {
            out.push_back({Severity::Error, n.id, "", "unknown node type '" + n.type + "'"});
            continue;
        }
        checkParams(out, n, *d);
    }

    WireCheck wires = checkWires(g);
    out.insert(out.end(), wires.issues.begin(), wires.issues.end());

    for (const Node& n : g.nodes()) {
        const NodeDecl* d = findNodeType(n.type);
        if (!d || n.muted) continue;
        for (const PortDecl& p : d->inputs) {
            if (!p.required) continue;
            bool connected = std::any_of(wires.good.begin(), wires.good.end(), [&](const Connection* c) {
                return c->toNode == n.id && c->toPort == p.id;
            });
            if (!connected) {
                Issue is{Severity::Error, n.id, p.id,
                         std::string("missing required input (") + portTypeName(p.type) + ")"};
                is.fieldKind = "port";
                out.push_back(std::move(is));
            }
        }
    }

    const auto cycles = findCycles(g, wires.good);
    for (const auto& cyc : cycles) {
        std::string path;
        for (const std::string& id : cyc) path += (path.empty() ? "" : " -> ") + id;
        out.push_back({Severity::Error, cyc.front(), "", "cycle: " + path});
    }

    // Unique node types (solver, output, and one of each global process).
    std::map<std::string, std::vector<std::string>> byType;
    for (const Node& n : g.nodes())
        if (!n.muted) byType[n.type].push_back(n.id);
    for (const auto& [type, list] : byType) {
        const NodeDecl* d = findNodeType(type);
        if (!d || !d->unique || list.size() < 2) continue;
        for (std::size_t i = 1; i < list.size(); ++i)
            out.push_back({Severity::Error, list[i], "",
                           "two " + d->label + " nodes ('" + list[0] + "' and '" + list[i] +
                               "'): at most one is allowed"});
    }

    for (const Node& n : g.nodes())
        if (n.muted && (n.type == "solver" || n.type == "output"))
            out.push_back({Severity::Error, n.id, "", "the " + n.type + " cannot be muted"});

    const Node* solver = activeNodeOfType(g, "solver");
    const Node* output = activeNodeOfType(g, "output");
    bool anySource = std::any_of(g.nodes().begin(), g.nodes().end(),
                                 [](const Node& n) { return isSourceType(n.type) && !n.muted; });
    if (!solver) out.push_back({Severity::Error, "", "", "no solver: add a Solver node"});
    if (!output) out.push_back({Severity::Error, "", "", "no output: add an Output node"});
    if (!anySource) out.push_back({Severity::Error, "", "", "no emitter or initial shape: nothing to simulate"});

    if (cycles.empty()) {
        if (solver && anySource) {
            auto up = upstreamOf(g, wires.good, solver->id);
            bool reaches = std::any_of(up.begin(), up.end(), [&](const std::string& id) {
                const Node* n = g.findNode(id);
                return isSourceType(n->type) && !n->muted;
            });
            if (!reaches)
                out.push_back({Severity::Error, solver->id, "sources",
                               "no emitter or initial shape reaches the solver"});
        }
        if (output) {
            auto up = upstreamOf(g, wires.good, output->id);
            for (const Node& n : g.nodes())
                if (!up.count(n.id) && !n.muted && findNodeType(n.type))
                    out.push_back({Severity::Warning, n.id, "", "not connected to the output: ignored"});
        }
    }
    return out;
}

CompileResult compile(const Graph& g) {
    CompileResult result;
    result.issues = validate(g);
    if (hasErrors(result.issues)) return result;

    WireCheck wires = checkWires(g);
    const Node* output = activeNodeOfType(g, "output");
    const std::set<std::string> used = upstreamOf(g, wires.good, output->id);

    // Kahn's algorithm over the used nodes, ties broken by graph order: sources compile first.
    std::map<std::string, int> indeg;
    for (const std::string& id : used) indeg[id] = 0;
    for (const Connection* c : wires.good)
        if (used.count(c->fromNode) && used.count(c->toNode)) ++indeg[c->toNode];
    std::vector<const Node*> order;
    std::set<std::string> done;
    while (order.size() < used.size()) {
        const Node* pick = nullptr;
        for (const Node& n : g.nodes())
            if (used.count(n.id) && !done.count(n.id) && indeg[n.id] == 0) { pick = &n; break; }
        if (!pick) break;  // cannot happen: validate refused cycles
        order.push_back(pick);
        done.insert(pick->id);
        for (const Connection* c : wires.good)
            if (c->fromNode == pick->id && used.count(c->toNode)) --indeg[c->toNode];
    }

    CompileContext ctx{g, CompiledScene{}, {}, {}};
    ctx.scene.simulation.name = g.name;
    for (const Node* n : order) {
        if (n->muted) continue;
        try {
            n->decl().compile(*n, ctx);
        } catch (const std::exception& e) {
            ctx.issues.push_back({Severity::Error, n->id, "", std::string("cannot compile: ") + e.what()});
        }
    }

    // Layers in the order their wires arrive at the output.
    const auto layerWires = g.inputsOf(output->id, "layers");
    auto rank = [&](const RenderLayer& l) {
        for (std::size_t i = 0; i < layerWires.size(); ++i)
            if (layerWires[i].fromNode == l.name) return i;
        return layerWires.size();
    };
    std::stable_sort(ctx.scene.layers.begin(), ctx.scene.layers.end(),
                     [&](const RenderLayer& a, const RenderLayer& b) { return rank(a) < rank(b); });

    std::vector<pyro::StageId> stages;
    for (pyro::StageId s : pyro::defaultStages())
        if (ctx.stages.count(s)) stages.push_back(s);
    ctx.scene.simulation.stages = stages;

    try {
        pyro::validateDescription(ctx.scene.simulation);
    } catch (const pyro::InvalidDescriptionError& e) {
        ctx.issues.push_back({Severity::Error, "", "", std::string("the simulation refuses this scene: ") + e.what()});
    } catch (const std::exception& e) {
        ctx.issues.push_back({Severity::Error, "", "", std::string("the simulation refuses this scene: ") + e.what()});
    }

    result.issues.insert(result.issues.end(), ctx.issues.begin(), ctx.issues.end());
    if (!hasErrors(result.issues)) result.scene = std::move(ctx.scene);
    return result;
}

}  // namespace pyro::nodes
