// How a node type is declared, once: ports, parameters and how it compiles.
// The inspector, JSON loading, validation, docs/nodes.md and the compiler all read these.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "pyrograph/core/vec3.h"

namespace pyro::nodes {

struct Color {
    float r = 1, g = 1, b = 1;  // linear RGB, 0..1 (may exceed 1 for emissive gains)
    bool operator==(const Color&) const = default;
};

// A parameter value. Enum values are stored as their stable option id (std::string).
using ParamValue = std::variant<double, long long, bool, std::string, Color, pyro::Vec3>;

enum class ParamType { Float, Int, Bool, Enum, Color, Vec3 };

struct EnumOption {
    std::string id;     // stable, written to JSON
    std::string label;  // shown in the UI
};

struct ParamDecl {
    std::string id;           // stable, written to JSON
    std::string label;
    ParamType type = ParamType::Float;
    std::string unit;         // "K", "m/s", "1/s", ... ("" when dimensionless)
    double min = 0.0, max = 1.0;   // inclusive range for Float, Int and each Vec3 component
    double softMin = 0.0, softMax = 1.0;  // slider range (within [min,max])
    ParamValue defaultValue = 0.0;
    std::string tooltip;
    std::vector<EnumOption> options;  // Enum only
    bool logarithmic = false;         // slider hint
    // Changing this parameter needs a simulation reset (e.g. an initial shape's count).
    bool requiresReset = false;
    // The section the inspector and docs/nodes.md show it under ("" : the node's first, untitled
    // one). A node's parameters of one group are declared together.
    std::string group;
};

// Data flowing along wires. A connection is legal only between equal types.
enum class PortType {
    Source,   // emitters and initial shapes -> solver
    Physics,  // combustion, flame to smoke, buoyancy, heat, wind, vortex, turbulence, lifetime -> solver
    Body,     // sphere bodies -> solver
    Simulation,  // solver -> output
    Layer,    // render layers -> output
};
const char* portTypeName(PortType t);

struct PortDecl {
    std::string id;        // stable, written to JSON
    std::string label;
    PortType type = PortType::Source;
    bool required = false;  // inputs only: validation fails when unconnected
    bool multiple = false;  // inputs only: accepts many wires
    std::string tooltip;
};

class Node;
struct CompileContext;

struct NodeDecl {
    std::string type;       // stable type id, e.g. "emitter"
    std::string label;      // "Emitter"
    std::string category;   // "Sources", "Physics", "Bodies", "Solver", "Render", "Output", "Utility"
    std::string description;
    std::vector<PortDecl> inputs;
    std::vector<PortDecl> outputs;
    std::vector<ParamDecl> params;
    // Adds this node's contribution to the compiled scene. Called in dependency order.
    std::function<void(const Node&, CompileContext&)> compile;
    // At most one node of this type per graph (e.g. solver, output).
    bool unique = false;
    // When muted, forwards what arrives on its inputs to its outputs (Merge / Reroute).
    // Other muted nodes contribute nothing.
    bool passThrough = false;

    const ParamDecl* param(const std::string& id) const;
    const PortDecl* input(const std::string& id) const;
    const PortDecl* output(const std::string& id) const;
};

// Fluent builder in the style of Blender's node declarations (pyrograph/nodes/builder.h):
//   b.addFloat("rate", "Rate").unit("1/s").range(0, 1e5).defaultValue(100).tooltip("...");
class DeclBuilder;
const char* paramTypeName(ParamType t);  // "float", "int", "bool", "enum", "color", "vec3"

// All node types, in menu order.
const std::vector<NodeDecl>& nodeTypes();
// nullptr when unknown.
const NodeDecl* findNodeType(const std::string& type);

}  // namespace pyro::nodes
