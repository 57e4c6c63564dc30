// JSON presets: reading (with migration from versions 1 to 3), canonical writing, atomic saving.
#include "pyrograph/nodes/preset.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "pyrograph/nodes/json_io.h"
#include "number_format.h"

namespace pyro::nodes {

using json = nlohmann::ordered_json;

static std::string presetMessage(const std::string& file, const std::string& path, const std::string& problem) {
    return file + (path.empty() ? "" : ": " + path) + ": " + problem;
}

PresetError::PresetError(std::string file, std::string jsonPath, std::string problem)
    : std::runtime_error(presetMessage(file, jsonPath, problem)),
      file_(std::move(file)), path_(std::move(jsonPath)), problem_(std::move(problem)) {}

namespace {

const char* typeOf(const json& j) {
    switch (j.type()) {
        case json::value_t::null: return "null";
        case json::value_t::object: return "an object";
        case json::value_t::array: return "an array";
        case json::value_t::string: return "a string";
        case json::value_t::boolean: return "a boolean";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned: return "an integer";
        case json::value_t::number_float: return "a number";
        default: return "binary data";
    }
}

// Walks a document with the JSON pointer of where it is, for messages.
class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}
    [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
        throw PresetError(file_, path, problem);
    }
    const json& object(const json& j, const std::string& path) const {
        if (!j.is_object()) fail(path, std::string("expected an object, found ") + typeOf(j));
        return j;
    }
    const json& array(const json& j, const std::string& path) const {
        if (!j.is_array()) fail(path, std::string("expected an array, found ") + typeOf(j));
        return j;
    }
    std::string string(const json& j, const std::string& path) const {
        if (!j.is_string()) fail(path, std::string("expected a string, found ") + typeOf(j));
        return j.get<std::string>();
    }
    bool boolean(const json& j, const std::string& path) const {
        if (!j.is_boolean()) fail(path, std::string("expected true or false, found ") + typeOf(j));
        return j.get<bool>();
    }
    double number(const json& j, const std::string& path) const {
        if (!j.is_number()) fail(path, std::string("expected a number, found ") + typeOf(j));
        return j.get<double>();
    }
    long long integer(const json& j, const std::string& path) const {
        if (j.is_number_unsigned()) {
            if (j.get<unsigned long long>() > static_cast<unsigned long long>(LLONG_MAX))
                fail(path, "integer too large");
            return static_cast<long long>(j.get<unsigned long long>());
        }
        if (j.is_number_integer()) return j.get<long long>();
        fail(path, std::string("expected an integer, found ") + typeOf(j));
    }
    std::array<double, 3> triple(const json& j, const std::string& path) const {
        if (!j.is_array() || j.size() != 3)
            fail(path, std::string("expected an array of 3 numbers, found ") +
                           (j.is_array() ? "an array of " + std::to_string(j.size()) : std::string(typeOf(j))));
        return {number(j[0], path + "/0"), number(j[1], path + "/1"), number(j[2], path + "/2")};
    }
    // A number stored as a 32-bit float: beyond its range it would become infinite, which
    // JSON cannot hold (it would be written as null and the file would not load again).
    float single(const json& j, const std::string& path) const {
        const double v = number(j, path);
        if (!std::isfinite(float(v))) {
            char text[32];
            std::snprintf(text, sizeof text, "%g", v);
            fail(path, std::string("out of range for a 32-bit float (magnitude above 3.4e38), got ") + text);
        }
        return float(v);
    }
    std::array<float, 3> singles(const json& j, const std::string& path) const {
        triple(j, path);  // the shape and types, with their messages
        return {single(j[0], path + "/0"), single(j[1], path + "/1"), single(j[2], path + "/2")};
    }
    // Refuses keys not in `allowed`: a typo must not be silently ignored.
    void onlyKeys(const json& j, const std::string& path, std::initializer_list<const char*> allowed) const {
        for (auto it = j.begin(); it != j.end(); ++it) {
            bool ok = false;
            for (const char* a : allowed) ok = ok || it.key() == a;
            if (!ok) fail(path + pointerToken(it.key()), "unknown key '" + it.key() + "'");
        }
    }
    const json* find(const json& j, const char* key) const {
        auto it = j.find(key);
        return it == j.end() ? nullptr : &*it;
    }
    const json& require(const json& j, const std::string& path, const char* key) const {
        const json* v = find(j, key);
        if (!v) fail(path, std::string("missing key '") + key + "'");
        return *v;
    }

private:
    std::string file_;
};

ParamValue readParam(const Reader& r, const ParamDecl& p, const json& j, const std::string& path) {
    switch (p.type) {
        case ParamType::Float: return r.number(j, path);
        case ParamType::Int: return r.integer(j, path);
        case ParamType::Bool: return r.boolean(j, path);
        case ParamType::Enum: {
            std::string v = r.string(j, path);
            bool known = false;
            for (const EnumOption& o : p.options) known = known || o.id == v;
            if (!known) {
                std::string list;
                for (const EnumOption& o : p.options) list += (list.empty() ? "" : ", ") + o.id;
                r.fail(path, "unknown option '" + v + "' (expected one of: " + list + ")");
            }
            return v;
        }
        case ParamType::Color: {
            auto t = r.singles(j, path);
            return Color{t[0], t[1], t[2]};
        }
        case ParamType::Vec3: {
            auto t = r.singles(j, path);
            return pyro::Vec3{t[0], t[1], t[2]};
        }
    }
    return 0.0;
}

}  // namespace

ParamValue paramFromJson(const ParamDecl& decl, const json& j, const std::string& file, const std::string& path) {
    return readParam(Reader(file), decl, j, path);
}

namespace {

json writeParam(const ParamValue& v) {
    return std::visit(
        [](const auto& x) -> json {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, Color>)
                return json::array({floatForJson(x.r), floatForJson(x.g), floatForJson(x.b)});
            else if constexpr (std::is_same_v<T, pyro::Vec3>)
                return json::array({floatForJson(x.x), floatForJson(x.y), floatForJson(x.z)});
            else
                return json(x);
        },
        v);
}

json triple(double a, double b, double c) { return json::array({a, b, c}); }

// ---- Version 1 -----------------------------------------------------------------------------
// Version 1 (Pyrograph 0.0) differed from version 2 as follows:
//   * nodes had "kind" instead of "type", "settings" instead of "params", "bypass" instead of
//     "muted", and the editor's "pos": [x, y] and "collapsed" inside each node;
//   * wires were "links": [[fromNode, fromPort, toNode, toPort], ...];
//   * vectors were objects {"x","y","z"} and colours {"r","g","b"};
//   * the node types "sphere" and "reroute" are now "sphere_body" and "merge", and a few
//     parameters were renamed (see kRenamedParams).
struct Rename { const char* type; const char* from; const char* to; };
constexpr Rename kRenamedParams[] = {
    {"emitter", "rate", "vorton_rate"},
    {"emitter", "tracers_per_second", "tracer_rate"},
    {"emitter", "fuel_fraction", "fuel"},
    {"combustion", "A", "rate_factor"},
    {"combustion", "Ta", "activation_temperature"},
    {"combustion", "G", "heat_release"},
    {"flame_to_smoke", "T_smoke", "smoke_temperature"},
    {"solver", "dt", "time_step"},
    {"solver", "method", "velocity_method"},
};

std::string migratedType(const std::string& t) {
    if (t == "sphere") return "sphere_body";
    if (t == "reroute") return "merge";
    return t;
}

json migrateValue(const Reader& r, const json& v, const std::string& path) {
    if (!v.is_object()) return v;
    if (v.size() == 3 && v.contains("x") && v.contains("y") && v.contains("z"))
        return json::array({v["x"], v["y"], v["z"]});
    if (v.size() == 3 && v.contains("r") && v.contains("g") && v.contains("b"))
        return json::array({v["r"], v["g"], v["b"]});
    r.fail(path, "expected a number, string, boolean, {x,y,z} or {r,g,b} (version 1)");
}

void migrateFrom1(json& doc, const Reader& r) {
    r.onlyKeys(doc, "", {"format", "version", "name", "description", "nodes", "links"});
    json out = json::object();
    out["format"] = kPresetFormat;
    out["version"] = 2;
    if (const json* n = r.find(doc, "name")) out["name"] = *n;
    if (const json* d = r.find(doc, "description")) out["description"] = *d;
    json nodes = json::array();
    json editorNodes = json::object();
    const json& inNodes = r.array(r.require(doc, "", "nodes"), "/nodes");
    for (std::size_t i = 0; i < inNodes.size(); ++i) {
        const std::string path = "/nodes/" + std::to_string(i);
        const json& n = r.object(inNodes[i], path);
        r.onlyKeys(n, path, {"id", "kind", "bypass", "settings", "pos", "collapsed"});
        json m = json::object();
        const std::string id = r.string(r.require(n, path, "id"), path + "/id");
        const std::string type = migratedType(r.string(r.require(n, path, "kind"), path + "/kind"));
        m["id"] = id;
        m["type"] = type;
        if (const json* b = r.find(n, "bypass")) m["muted"] = r.boolean(*b, path + "/bypass");
        json params = json::object();
        if (const json* s = r.find(n, "settings")) {
            r.object(*s, path + "/settings");
            for (auto it = s->begin(); it != s->end(); ++it) {
                std::string key = it.key();
                for (const Rename& rn : kRenamedParams)
                    if (type == rn.type && key == rn.from) key = rn.to;
                params[key] = migrateValue(r, it.value(), path + "/settings" + pointerToken(it.key()));
            }
        }
        m["params"] = params;
        nodes.push_back(m);
        json meta = json::object();
        if (const json* p = r.find(n, "pos")) {
            if (!p->is_array() || p->size() != 2) r.fail(path + "/pos", "expected [x, y]");
            meta["x"] = r.number((*p)[0], path + "/pos/0");
            meta["y"] = r.number((*p)[1], path + "/pos/1");
        }
        if (const json* c = r.find(n, "collapsed")) meta["collapsed"] = r.boolean(*c, path + "/collapsed");
        if (!meta.empty()) editorNodes[id] = meta;
    }
    out["nodes"] = nodes;
    json connections = json::array();
    if (const json* links = r.find(doc, "links")) {
        r.array(*links, "/links");
        for (std::size_t i = 0; i < links->size(); ++i) {
            const std::string path = "/links/" + std::to_string(i);
            const json& l = (*links)[i];
            if (!l.is_array() || l.size() != 4) r.fail(path, "expected [fromNode, fromPort, toNode, toPort]");
            json c = json::object();
            c["from"] = r.string(l[0], path + "/0");
            c["from_port"] = r.string(l[1], path + "/1");
            c["to"] = r.string(l[2], path + "/2");
            c["to_port"] = r.string(l[3], path + "/3");
            connections.push_back(c);
        }
    }
    out["connections"] = connections;
    if (!editorNodes.empty()) out["editor"] = json::object({{"nodes", editorNodes}});
    doc = std::move(out);
}

// ---- Versions 2 to 4 ------------------------------------------------------------------------
// Gives every solver node without parameter `key` the value `old`, the one it ran with before
// the parameter existed (new solver nodes get the declared default instead), and stamps the
// document with `version`.
void addSolverParameter(json& doc, const char* key, const json& old, int version) {
    if (json* nodes = doc.contains("nodes") ? &doc["nodes"] : nullptr; nodes && nodes->is_array()) {
        for (json& n : *nodes) {
            if (!n.is_object() || !n.contains("type") || n["type"] != "solver") continue;
            if (!n.contains("params")) n["params"] = json::object();
            json& params = n["params"];
            if (params.is_object() && !params.contains(key)) params[key] = old;
        }
    }
    doc["version"] = version;
}

// Version 3 added the solver's subgrid model ("subgrid_constant", default 0.3). A version 2
// solver without the key ran without one, so migration writes 0 there: an old file keeps its
// look, and a new solver node gets the model.
void migrateFrom2(json& doc) { addSolverParameter(doc, "subgrid_constant", 0.0, 3); }

// Version 4 added the solver's auto-mollification ("auto_mollify", default 0.5 grid cells). A
// version 3 solver without the key solved with the vortons' own cores: migration writes 0.
void migrateFrom3(json& doc) { addSolverParameter(doc, "auto_mollify", 0.0, 4); }

// Version 5 made Adams-Bashforth 2 the solver's default tracer scheme ("tracer_advection",
// default "adams_bashforth"), once its guard kept it from adding substeps. A version 4 solver
// without the key moved its tracers as the vortons: migration writes "as_vortons".
void migrateFrom4(json& doc) { addSolverParameter(doc, "tracer_advection", "as_vortons", 5); }

}  // namespace

void migratePreset(json& doc, const std::string& file) {
    Reader r(file);
    r.object(doc, "");
    const std::string format = r.string(r.require(doc, "", "format"), "/format");
    if (format != kPresetFormat)
        r.fail("/format", "not a Pyrograph preset (format is '" + format + "', expected '" + kPresetFormat + "')");
    const long long version = r.integer(r.require(doc, "", "version"), "/version");
    if (version > kPresetVersion)
        r.fail("/version", "version " + std::to_string(version) + " is from the future: this build reads versions 1 to " +
                               std::to_string(kPresetVersion) + "; update Pyrograph");
    if (version < 1) r.fail("/version", "version " + std::to_string(version) + " does not exist (versions start at 1)");
    if (version == 1) migrateFrom1(doc, r);
    if (version <= 2) migrateFrom2(doc);
    if (version <= 3) migrateFrom3(doc);
    if (version <= 4) migrateFrom4(doc);
}

Graph graphFromJson(const json& input, const std::string& file) {
    Reader r(file);
    r.object(input, "");
    json doc = input;
    migratePreset(doc, file);
    r.onlyKeys(doc, "", {"format", "version", "name", "description", "nodes", "connections", "editor"});

    Graph g;
    if (const json* n = r.find(doc, "name")) g.name = r.string(*n, "/name");
    if (const json* d = r.find(doc, "description")) g.description = r.string(*d, "/description");

    const json& nodes = r.array(r.require(doc, "", "nodes"), "/nodes");
    if (nodes.size() > kMaxPresetNodes)
        r.fail("/nodes", "too many nodes (" + std::to_string(nodes.size()) + "; the limit is " +
                             std::to_string(kMaxPresetNodes) + ")");
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const std::string path = "/nodes/" + std::to_string(i);
        const json& jn = r.object(nodes[i], path);
        r.onlyKeys(jn, path, {"id", "type", "muted", "params"});
        Node n;
        n.id = r.string(r.require(jn, path, "id"), path + "/id");
        if (n.id.empty()) r.fail(path + "/id", "a node id cannot be empty");
        if (g.findNode(n.id)) r.fail(path + "/id", "duplicate node id '" + n.id + "'");
        n.type = r.string(r.require(jn, path, "type"), path + "/type");
        const NodeDecl* d = findNodeType(n.type);
        if (!d) r.fail(path + "/type", "unknown node type '" + n.type + "'");
        if (const json* m = r.find(jn, "muted")) n.muted = r.boolean(*m, path + "/muted");
        for (const ParamDecl& p : d->params) n.params[p.id] = p.defaultValue;
        if (const json* params = r.find(jn, "params")) {
            r.object(*params, path + "/params");
            for (auto it = params->begin(); it != params->end(); ++it) {
                const std::string ppath = path + "/params" + pointerToken(it.key());
                const ParamDecl* p = d->param(it.key());
                if (!p) r.fail(ppath, "unknown param '" + it.key() + "': the " + d->label + " node has no such parameter");
                n.params[p->id] = readParam(r, *p, it.value(), ppath);
            }
        }
        g.insertNode(n);
    }

    if (const json* cs = r.find(doc, "connections")) {
        r.array(*cs, "/connections");
        if (cs->size() > kMaxPresetConnections)
            r.fail("/connections", "too many connections (" + std::to_string(cs->size()) + "; the limit is " +
                                       std::to_string(kMaxPresetConnections) + ")");
        for (std::size_t i = 0; i < cs->size(); ++i) {
            const std::string path = "/connections/" + std::to_string(i);
            const json& jc = r.object((*cs)[i], path);
            r.onlyKeys(jc, path, {"from", "from_port", "to", "to_port"});
            Connection c;
            c.fromNode = r.string(r.require(jc, path, "from"), path + "/from");
            c.fromPort = r.string(r.require(jc, path, "from_port"), path + "/from_port");
            c.toNode = r.string(r.require(jc, path, "to"), path + "/to");
            c.toPort = r.string(r.require(jc, path, "to_port"), path + "/to_port");
            const Node* from = g.findNode(c.fromNode);
            const Node* to = g.findNode(c.toNode);
            if (!from) r.fail(path + "/from", "dangling connection: no node '" + c.fromNode + "'");
            if (!to) r.fail(path + "/to", "dangling connection: no node '" + c.toNode + "'");
            const NodeDecl& fd = from->decl();
            const NodeDecl& td = to->decl();
            if (!fd.output(c.fromPort) && !fd.input(c.fromPort))
                r.fail(path + "/from_port", "unknown port '" + c.fromPort + "' on a " + fd.label + " node");
            if (!td.output(c.toPort) && !td.input(c.toPort))
                r.fail(path + "/to_port", "unknown port '" + c.toPort + "' on a " + td.label + " node");
            // Direction, type, duplicates, self connections and cycles are graph problems that
            // validate() reports on the nodes, so the editor can show and fix them.
            g.insertConnectionUnchecked(c);
        }
    }

    if (const json* e = r.find(doc, "editor")) {
        r.object(*e, "/editor");
        r.onlyKeys(*e, "/editor", {"nodes", "camera"});
        if (const json* en = r.find(*e, "nodes")) {
            r.object(*en, "/editor/nodes");
            for (auto it = en->begin(); it != en->end(); ++it) {
                const std::string path = "/editor/nodes" + pointerToken(it.key());
                if (!g.findNode(it.key())) r.fail(path, "editor data for unknown node '" + it.key() + "'");
                const json& m = r.object(it.value(), path);
                r.onlyKeys(m, path, {"x", "y", "collapsed"});
                NodeMeta meta;
                if (const json* x = r.find(m, "x")) meta.x = r.number(*x, path + "/x");
                if (const json* y = r.find(m, "y")) meta.y = r.number(*y, path + "/y");
                if (const json* c = r.find(m, "collapsed")) meta.collapsed = r.boolean(*c, path + "/collapsed");
                g.setMeta(it.key(), meta);
            }
        }
        if (const json* cam = r.find(*e, "camera")) {
            const std::string path = "/editor/camera";
            r.object(*cam, path);
            r.onlyKeys(*cam, path, {"target", "yaw", "pitch", "distance"});
            // The viewport holds the camera in floats: a value beyond them would become infinite.
            auto inFloat = [&](double v, const std::string& at) {
                if (!(std::fabs(v) <= double(std::numeric_limits<float>::max())))
                    r.fail(at, "the camera's numbers must fit a float, got " + formatNumber(v));
                return v;
            };
            if (const json* t = r.find(*cam, "target")) {
                auto v = r.triple(*t, path + "/target");
                for (int k = 0; k < 3; ++k) inFloat(v[std::size_t(k)], path + "/target/" + std::to_string(k));
                g.camera.target = {float(v[0]), float(v[1]), float(v[2])};
            }
            if (const json* v = r.find(*cam, "yaw")) g.camera.yaw = inFloat(r.number(*v, path + "/yaw"), path + "/yaw");
            if (const json* v = r.find(*cam, "pitch")) g.camera.pitch = inFloat(r.number(*v, path + "/pitch"), path + "/pitch");
            if (const json* v = r.find(*cam, "distance")) {
                g.camera.distance = inFloat(r.number(*v, path + "/distance"), path + "/distance");
                if (!(g.camera.distance > 0.0))
                    r.fail(path + "/distance", "the camera's distance must be above 0, got " + formatNumber(g.camera.distance));
            }
        }
    }
    return g;
}

Graph graphFromString(const std::string& text, const std::string& file) {
    json doc;
    if (auto problem = parseJsonSafely(text, doc)) throw PresetError(file, problem->pointer, problem->message);
    return graphFromJson(doc, file);
}

json graphToJson(const Graph& g) {
    json doc = json::object();
    doc["format"] = kPresetFormat;
    doc["version"] = kPresetVersion;
    doc["name"] = g.name;
    doc["description"] = g.description;
    json nodes = json::array();
    json editorNodes = json::object();
    for (const Node& n : g.nodes()) {
        json jn = json::object();
        jn["id"] = n.id;
        jn["type"] = n.type;
        jn["muted"] = n.muted;
        json params = json::object();
        if (const NodeDecl* d = findNodeType(n.type)) {
            for (const ParamDecl& p : d->params) {
                auto it = n.params.find(p.id);
                params[p.id] = writeParam(it != n.params.end() ? it->second : p.defaultValue);
            }
        } else {
            for (const auto& [id, v] : n.params) params[id] = writeParam(v);
        }
        jn["params"] = params;
        nodes.push_back(jn);
        editorNodes[n.id] = json::object({{"x", n.meta.x}, {"y", n.meta.y}, {"collapsed", n.meta.collapsed}});
    }
    doc["nodes"] = nodes;
    json cs = json::array();
    for (const Connection& c : g.connections())
        cs.push_back(json::object({{"from", c.fromNode}, {"from_port", c.fromPort}, {"to", c.toNode}, {"to_port", c.toPort}}));
    doc["connections"] = cs;
    json camera = json::object();
    camera["target"] = triple(floatForJson(g.camera.target.x), floatForJson(g.camera.target.y),
                              floatForJson(g.camera.target.z));
    camera["yaw"] = g.camera.yaw;
    camera["pitch"] = g.camera.pitch;
    camera["distance"] = g.camera.distance;
    doc["editor"] = json::object({{"nodes", editorNodes}, {"camera", camera}});
    return doc;
}

std::string graphToString(const Graph& g) {
    return prettyJson(graphToJson(g));
}

Graph loadPresetFile(const std::filesystem::path& path) {
    std::string text;
    if (auto problem = readTextFile(path, text)) throw PresetError(path.string(), "", *problem);
    return graphFromString(text, path.string());
}

void savePresetFile(const Graph& graph, const std::filesystem::path& path) {
    writeFileAtomically(path, graphToString(graph));
}

namespace {

// Writes all of `contents` to fd (retrying short writes and interruptions); false with errno
// set on failure.
bool writeAll(int fd, const std::string& contents) {
    const char* p = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        p += n;
        left -= std::size_t(n);
    }
    return true;
}

// Writes `contents` into the existing file at `path` in place (a device or a pipe, which a
// rename would replace with a regular file).
void writeInPlace(const std::filesystem::path& path, const std::string& contents) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error(path.string() + ": cannot open for writing: " + std::strerror(errno));
    if (!writeAll(fd, contents)) {
        const int err = errno;
        ::close(fd);
        throw std::runtime_error(path.string() + ": write failed: " + std::strerror(err));
    }
    if (::close(fd) != 0) throw std::runtime_error(path.string() + ": close failed: " + std::strerror(errno));
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& requested, const std::string& contents) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path path = requested;
    // A symbolic link stays a link: the file it points at is the one replaced.
    if (fs::is_symlink(fs::symlink_status(requested, ec))) {
        const fs::path target = fs::weakly_canonical(requested, ec);
        if (!ec) path = target;
    }
    // A device or a pipe (/dev/null, /dev/stdout) is written in place: renaming a temporary
    // file over it would replace the device with a regular file.
    const fs::file_status st = fs::status(path, ec);
    if (!ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_directory(st)) {
        writeInPlace(path, contents);
        return;
    }
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const fs::path tmp = temporaryPathFor(path);
    auto failure = [&](const std::string& what) {
        const int err = errno;
        std::error_code ec;
        fs::remove(tmp, ec);
        return std::runtime_error(path.string() + ": cannot save: " + what + ": " + std::strerror(err));
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) throw failure("cannot create a temporary file in " + dir.string());
    if (!writeAll(fd, contents)) {
        auto e = failure("write failed");
        ::close(fd);
        throw e;
    }
    if (::fsync(fd) != 0) {
        auto e = failure("fsync failed");
        ::close(fd);
        throw e;
    }
    if (::close(fd) != 0) throw failure("close failed");
    if (::rename(tmp.c_str(), path.c_str()) != 0) throw failure("rename failed");
    // Make the rename itself durable.
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
    removeStaleTemporaries(path);
}

namespace {
// ".NAME.tmp-": the start of every temporary of the file NAME. A name longer than 230 bytes keeps
// its first 230 there, so that the temporary (with the pid and the counter, at most 24 more
// bytes) stays within the file system's 255 whenever NAME does. Bake frame names (at most about
// 210 bytes) are never cut.
std::string temporaryPrefix(const std::filesystem::path& path) {
    constexpr std::size_t kMaxKept = 230;
    std::string name = path.filename().string();
    if (name.size() > kMaxKept) name.resize(kMaxKept);
    return "." + name + ".tmp-";
}
}  // namespace

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    static std::atomic<unsigned> counter{0};
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    return dir / (temporaryPrefix(path) + std::to_string(::getpid()) + "-" + std::to_string(counter++));
}

std::size_t removeStaleTemporaries(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    // ".NAME.tmp-PID-N": left behind only by a process killed inside a save. A PID that no
    // longer exists cannot finish its rename, so its temporaries are garbage.
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const std::string prefix = temporaryPrefix(path);
    std::size_t removed = 0;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        const std::string rest = name.substr(prefix.size());
        const std::size_t dash = rest.find('-');
        if (dash == 0 || dash == std::string::npos) continue;
        if (rest.find_first_not_of("0123456789") != dash) continue;
        const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
        if (pid <= 0 || pid == long(::getpid())) continue;
        if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
        std::error_code rm;
        if (fs::remove(it->path(), rm)) ++removed;
    }
    return removed;
}

}  // namespace pyro::nodes
