// Fluent declaration builder, in the style of Blender's node declarations:
//
//   DeclBuilder b("emitter", "Emitter", "Sources");
//   b.addFloat("vorton_rate", "Vorton rate").unit("1/s").range(0, 1e5).softRange(0, 2000)
//    .defaultValue(100.0).tooltip("Vortons emitted per second.");
//   b.addOutput("source", "Source", PortType::Source);
//   b.compile([](const Node& n, CompileContext& ctx) { ... });
//   NodeDecl decl = b.build();
//
// Each node type is declared once, in its own file under nodes/src/types/.
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include "pyrograph/nodes/declaration.h"

namespace pyro::nodes {

class ParamBuilder {
public:
    ParamBuilder(NodeDecl& decl, std::size_t index) : decl_(&decl), index_(index) {}
    // Hard range (validation refuses values outside it). Also sets the soft range.
    ParamBuilder& range(double min, double max) {
        p().min = min; p().max = max; p().softMin = min; p().softMax = max;
        return *this;
    }
    // Slider range, within the hard range.
    ParamBuilder& softRange(double min, double max) { p().softMin = min; p().softMax = max; return *this; }
    ParamBuilder& unit(std::string u) { p().unit = std::move(u); return *this; }
    ParamBuilder& defaultValue(ParamValue v) { p().defaultValue = std::move(v); return *this; }
    ParamBuilder& tooltip(std::string t) { p().tooltip = std::move(t); return *this; }
    ParamBuilder& option(std::string id, std::string label) {
        p().options.push_back({std::move(id), std::move(label)});
        return *this;
    }
    ParamBuilder& logarithmic(bool on = true) { p().logarithmic = on; return *this; }
    ParamBuilder& requiresReset(bool on = true) { p().requiresReset = on; return *this; }

private:
    ParamDecl& p() { return decl_->params[index_]; }
    NodeDecl* decl_;
    std::size_t index_;
};

class PortBuilder {
public:
    PortBuilder(std::vector<PortDecl>& ports, std::size_t index) : ports_(&ports), index_(index) {}
    PortBuilder& required(bool on = true) { p().required = on; return *this; }
    PortBuilder& multiple(bool on = true) { p().multiple = on; return *this; }
    PortBuilder& tooltip(std::string t) { p().tooltip = std::move(t); return *this; }

private:
    PortDecl& p() { return (*ports_)[index_]; }
    std::vector<PortDecl>* ports_;
    std::size_t index_;
};

class DeclBuilder {
public:
    DeclBuilder(std::string type, std::string label, std::string category) {
        decl_.type = std::move(type);
        decl_.label = std::move(label);
        decl_.category = std::move(category);
    }
    DeclBuilder& description(std::string d) { decl_.description = std::move(d); return *this; }
    DeclBuilder& unique(bool on = true) { decl_.unique = on; return *this; }
    // A muted pass-through node forwards its inputs instead of contributing nothing.
    DeclBuilder& passThrough(bool on = true) { decl_.passThrough = on; return *this; }
    // The parameters declared from here on belong to the section `name` (ParamDecl::group).
    DeclBuilder& group(std::string name) { group_ = std::move(name); return *this; }
    DeclBuilder& compile(std::function<void(const Node&, CompileContext&)> f) {
        decl_.compile = std::move(f);
        return *this;
    }

    ParamBuilder addFloat(std::string id, std::string label) { return add(std::move(id), std::move(label), ParamType::Float, 0.0); }
    ParamBuilder addInt(std::string id, std::string label) { return add(std::move(id), std::move(label), ParamType::Int, 0LL); }
    ParamBuilder addBool(std::string id, std::string label) { return add(std::move(id), std::move(label), ParamType::Bool, false); }
    ParamBuilder addEnum(std::string id, std::string label) { return add(std::move(id), std::move(label), ParamType::Enum, std::string()); }
    ParamBuilder addColor(std::string id, std::string label) { return add(std::move(id), std::move(label), ParamType::Color, Color{}); }
    ParamBuilder addVec3(std::string id, std::string label) { return add(std::move(id), std::move(label), ParamType::Vec3, pyro::Vec3{}); }

    PortBuilder addInput(std::string id, std::string label, PortType type) {
        decl_.inputs.push_back({std::move(id), std::move(label), type, false, false, {}});
        return PortBuilder(decl_.inputs, decl_.inputs.size() - 1);
    }
    PortBuilder addOutput(std::string id, std::string label, PortType type) {
        decl_.outputs.push_back({std::move(id), std::move(label), type, false, false, {}});
        return PortBuilder(decl_.outputs, decl_.outputs.size() - 1);
    }

    NodeDecl build() const { return decl_; }

private:
    ParamBuilder add(std::string id, std::string label, ParamType type, ParamValue def) {
        ParamDecl p;
        p.id = std::move(id);
        p.label = std::move(label);
        p.type = type;
        p.defaultValue = std::move(def);
        p.group = group_;
        if (type == ParamType::Bool || type == ParamType::Enum) { p.min = 0; p.max = 0; p.softMin = 0; p.softMax = 0; }
        decl_.params.push_back(std::move(p));
        return ParamBuilder(decl_, decl_.params.size() - 1);
    }
    NodeDecl decl_;
    std::string group_;
};

}  // namespace pyro::nodes
