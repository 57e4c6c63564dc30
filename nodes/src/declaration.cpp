#include "pyrograph/nodes/declaration.h"

namespace pyro::nodes {

const char* portTypeName(PortType t) {
    switch (t) {
        case PortType::Source: return "Source";
        case PortType::Physics: return "Physics";
        case PortType::Body: return "Body";
        case PortType::Simulation: return "Simulation";
        case PortType::Layer: return "Layer";
    }
    return "?";
}

const char* paramTypeName(ParamType t) {
    switch (t) {
        case ParamType::Float: return "float";
        case ParamType::Int: return "int";
        case ParamType::Bool: return "bool";
        case ParamType::Enum: return "enum";
        case ParamType::Color: return "color";
        case ParamType::Vec3: return "vec3";
    }
    return "?";
}

const ParamDecl* NodeDecl::param(const std::string& id) const {
    for (const ParamDecl& p : params)
        if (p.id == id) return &p;
    return nullptr;
}

const PortDecl* NodeDecl::input(const std::string& id) const {
    for (const PortDecl& p : inputs)
        if (p.id == id) return &p;
    return nullptr;
}

const PortDecl* NodeDecl::output(const std::string& id) const {
    for (const PortDecl& p : outputs)
        if (p.id == id) return &p;
    return nullptr;
}

const NodeDecl* findNodeType(const std::string& type) {
    for (const NodeDecl& d : nodeTypes())
        if (d.type == type) return &d;
    return nullptr;
}

}  // namespace pyro::nodes
