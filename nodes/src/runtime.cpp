// The runtime export: CompiledScene <-> flat JSON. Every field of the scene is listed once,
// in the describe() functions below, which both the writer and the reader walk.
#include "pyrograph/nodes/runtime.h"

#include <algorithm>

#include <climits>
#include <limits>
#include <cmath>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

#include "pyrograph/nodes/json_io.h"
#include "number_format.h"
#include "pyrograph/core/errors.h"

namespace pyro::nodes {

using json = nlohmann::ordered_json;

namespace {

// ---- Enum names ---------------------------------------------------------------------------

template <class E>
using Names = std::vector<std::pair<E, const char*>>;

const Names<VelocityMethod>& names(VelocityMethod*) {
    static const Names<VelocityMethod> n = {{VelocityMethod::Direct, "direct"},
                                            {VelocityMethod::Treecode, "treecode"},
                                            {VelocityMethod::Poisson, "poisson"}};
    return n;
}
const Names<KernelKind>& names(KernelKind*) {
    static const Names<KernelKind> n = {{KernelKind::Gaussian, "gaussian"},
                                        {KernelKind::WinckelmansLeonard, "winckelmans_leonard"},
                                        {KernelKind::TopHat, "top_hat"}};
    return n;
}
const Names<GridSizing>& names(GridSizing*) {
    static const Names<GridSizing> n = {{GridSizing::Fixed, "fixed"}, {GridSizing::PerVorton, "per_vorton"}};
    return n;
}
const Names<AdvectionScheme>& names(AdvectionScheme*) {
    static const Names<AdvectionScheme> n = {{AdvectionScheme::Euler, "euler"}, {AdvectionScheme::Midpoint, "midpoint"}};
    return n;
}
const Names<TracerAdvection>& names(TracerAdvection*) {
    static const Names<TracerAdvection> n = {{TracerAdvection::AsVortons, "as_vortons"},
                                             {TracerAdvection::AdamsBashforth2, "adams_bashforth"}};
    return n;
}
const Names<EmitterShape>& names(EmitterShape*) {
    static const Names<EmitterShape> n = {{EmitterShape::Sphere, "sphere"}, {EmitterShape::Box, "box"},
                                          {EmitterShape::Disc, "disc"}};
    return n;
}
const Names<InitialShapeKind>& names(InitialShapeKind*) {
    static const Names<InitialShapeKind> n = {{InitialShapeKind::VortexRing, "vortex_ring"},
                                              {InitialShapeKind::VortexTube, "vortex_tube"},
                                              {InitialShapeKind::Noise, "noise"},
                                              {InitialShapeKind::HotBall, "hot_ball"},
                                              {InitialShapeKind::HeavyBall, "heavy_ball"}};
    return n;
}
const Names<Species>& names(Species*) {
    static const Names<Species> n = {{Species::Fuel, "fuel"}, {Species::Flame, "flame"}, {Species::Smoke, "smoke"}};
    return n;
}
const Names<BlendMode>& names(BlendMode*) {
    static const Names<BlendMode> n = {{BlendMode::Alpha, "alpha"}, {BlendMode::Additive, "additive"}};
    return n;
}
const Names<ColorMode>& names(ColorMode*) {
    static const Names<ColorMode> n = {{ColorMode::Constant, "constant"},
                                       {ColorMode::TemperatureRamp, "temperature_ramp"}};
    return n;
}

// A key the reader accepts as missing (the field keeps its default): keys added to format 1.
struct Optional {};
inline constexpr Optional kOptional{};

// ---- Field lists ----------------------------------------------------------------------------

template <class V> void describe(V& v, SolverSettings& s) {
    v("velocity_method", s.velocityMethod); v("kernel", s.kernel); v("theta", s.theta);
    v("grid_resolution", s.gridResolution); v("viscosity", s.viscosity); v("time_step", s.timeStep);
    // Added after the first runtime exports: a file without them keeps core's defaults.
    v("grid_sizing", s.gridSizing, kOptional); v("grid_points_per_vorton", s.gridPointsPerVorton, kOptional);
    v("subgrid_constant", s.subgridConstant, kOptional); v("auto_mollify", s.autoMollify, kOptional);
    v("substeps", s.substeps); v("max_substeps", s.maxSubsteps); v("cfl", s.cfl);
    v("max_vortons", s.maxVortons); v("max_tracers", s.maxTracers); v("seed", s.seed);
    v("escape_radius", s.escapeRadius); v("advection", s.advection);
    v("tracer_advection", s.tracerAdvection, kOptional);
}
template <class V> void describe(V& v, FluidSettings& f) {
    v("ambient_temperature", f.ambientTemperature); v("ambient_density", f.ambientDensity);
    v("gravity", f.gravity); v("specific_heat", f.specificHeat); v("thermal_diffusivity", f.thermalDiffusivity);
    v("radiative_cooling", f.radiativeCooling); v("buoyancy_scale", f.buoyancyScale);
}
template <class V> void describe(V& v, CombustionSettings& c) {
    v("enabled", c.enabled); v("rate_factor", c.rateFactor); v("activation_temperature", c.activationTemperature);
    v("heat_release", c.heatRelease); v("oxygen_limited", c.oxygenLimited); v("oxygen_per_fuel", c.oxygenPerFuel);
    v("ambient_oxygen", c.ambientOxygen);
}
template <class V> void describe(V& v, FlameToSmokeSettings& s) {
    v("enabled", s.enabled); v("smoke_temperature", s.smokeTemperature); v("rate_factor", s.rateFactor);
}
template <class V> void describe(V& v, LifetimeSettings& l) {
    v("vorton_max_age", l.vortonMaxAge); v("tracer_max_age", l.tracerMaxAge);
}
template <class V> void describe(V& v, EmitterDesc& e) {
    v("shape", e.shape); v("center", e.center); v("half_extents", e.halfExtents); v("normal", e.normal);
    v("vorton_rate", e.vortonRate); v("tracer_rate", e.tracerRate); v("velocity", e.velocity);
    v("vorticity", e.vorticity); v("temperature", e.temperature); v("fuel", e.fuel); v("flame", e.flame);
    v("smoke", e.smoke); v("jitter", e.jitter); v("vorton_radius", e.vortonRadius);
    v("start_time", e.startTime); v("duration", e.duration);
}
template <class V> void describe(V& v, InitialShapeDesc& s) {
    v("kind", s.kind); v("center", s.center); v("axis", s.axis); v("radius", s.radius);
    v("thickness", s.thickness); v("strength", s.strength); v("temperature", s.temperature);
    v("fuel", s.fuel); v("vortons", s.vortons); v("tracers", s.tracers);
}
template <class V> void describe(V& v, SphereBodyDesc& b) {
    v("center", b.center); v("velocity", b.velocity); v("radius", b.radius); v("density", b.density);
    v("temperature", b.temperature); v("heat_capacity", b.heatCapacity); v("heat_transfer", b.heatTransfer);
    v("free", b.free); v("thermal_expansion", b.thermalExpansion);
}
template <class V> void describe(V& v, WindDesc& w) {
    v("velocity", w.velocity); v("gust", w.gust); v("gust_frequency", w.gustFrequency);
}
template <class V> void describe(V& v, VortexForceDesc& f) {
    v("center", f.center); v("axis", f.axis); v("radius", f.radius); v("height", f.height);
    v("strength", f.strength);
}
template <class V> void describe(V& v, TurbulenceDesc& t) {
    v("center", t.center); v("radius", t.radius); v("amplitude", t.amplitude); v("scale", t.scale);
    v("speed", t.speed); v("seed", t.seed);
}
template <class V> void describe(V& v, SimulationDesc& d) {
    v("name", d.name); v("solver", d.solver); v("fluid", d.fluid); v("combustion", d.combustion);
    v("flame_to_smoke", d.flameToSmoke); v("lifetime", d.lifetime); v("emitters", d.emitters);
    v("initial_shapes", d.initialShapes); v("bodies", d.bodies); v("winds", d.winds);
    // Added after the first runtime exports: a file without them has none.
    v("vortex_forces", d.vortexForces, kOptional); v("turbulences", d.turbulences, kOptional);
    v("stages", d.stages);
}
template <class V> void describe(V& v, RenderLayer& l) {
    v("name", l.name); v("species", l.species); v("blend", l.blend); v("color_mode", l.colorMode);
    v("color", l.color); v("gain", l.gain); v("particle_size", l.particleSize); v("ramp_low", l.rampLow);
    v("ramp_high", l.rampHigh); v("blue_core", l.blueCore);
    v("shadow", l.shadow, kOptional);  // added after the first runtime exports
}
template <class V> void describe(V& v, OutputSettings& o) {
    v("voxel_size", o.voxelSize); v("half_precision", o.halfPrecision); v("compress", o.compress);
    v("bake_start", o.bakeStart); v("bake_end", o.bakeEnd); v("preview_fps", o.previewFps);
    v("flipbook_rows", o.flipbookRows); v("flipbook_columns", o.flipbookColumns);
    v("flipbook_cell_size", o.flipbookCellSize);
    // Added after the first runtime exports: a file without them keeps the defaults.
    v("key_light_direction", o.lighting.keyDirection, kOptional); v("ambient", o.lighting.ambient, kOptional);
    v("key_light_color", o.lighting.keyColor, kOptional); v("sky_color", o.lighting.skyColor, kOptional);
    v("flipbook_frames_per_cell", o.flipbookFramesPerCell, kOptional); v("flipbook_warmup", o.flipbookWarmup, kOptional);
    v("flipbook_loop", o.flipbookLoop, kOptional); v("flipbook_six_way", o.flipbookSixWay, kOptional);
    v("flipbook_transparent", o.flipbookTransparent, kOptional); v("flipbook_motion", o.flipbookMotion, kOptional);
    v("flipbook_motion_green_up", o.flipbookMotionGreenUp, kOptional);
}
template <class V> void describe(V& v, CompiledScene& s) {
    v("simulation", s.simulation); v("layers", s.layers); v("output", s.output);
}

template <class T, class = void> struct IsStruct : std::false_type {};
struct Probe {
    template <class U> void operator()(const char*, U&) {}
    template <class U> void operator()(const char*, U&, Optional) {}
};
template <class T>
struct IsStruct<T, std::void_t<decltype(describe(std::declval<Probe&>(), std::declval<T&>()))>> : std::true_type {};

template <class T, class = void> struct IsEnum : std::false_type {};
template <class T>
struct IsEnum<T, std::void_t<decltype(names(static_cast<T*>(nullptr)))>> : std::true_type {};

// ---- Writer ---------------------------------------------------------------------------------

struct Writer {
    json& j;
    template <class T>
    void operator()(const char* key, T& value) { j[key] = toJson(value); }
    template <class T>
    void operator()(const char* key, T& value, Optional) { j[key] = toJson(value); }

    template <class T>
    static json toJson(T& v) {
        if constexpr (std::is_same_v<T, float>) return floatForJson(v);
        else if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string> || std::is_integral_v<T>)
            return json(v);
        else if constexpr (std::is_same_v<T, pyro::Vec3>)
            return json::array({floatForJson(v.x), floatForJson(v.y), floatForJson(v.z)});
        else if constexpr (std::is_same_v<T, Color>)
            return json::array({floatForJson(v.r), floatForJson(v.g), floatForJson(v.b)});
        else if constexpr (std::is_same_v<T, std::vector<StageId>>) {
            json a = json::array();
            for (StageId s : v) a.push_back(stageName(s));
            return a;
        } else if constexpr (IsEnum<T>::value) {
            for (const auto& [e, name] : names(static_cast<T*>(nullptr)))
                if (e == v) return name;
            return "?";
        } else if constexpr (IsStruct<T>::value) {
            json o = json::object();
            Writer w{o};
            describe(w, v);
            return o;
        } else {  // std::vector of structs
            json a = json::array();
            for (auto& x : v) a.push_back(toJson(x));
            return a;
        }
    }
};

// ---- Reader ---------------------------------------------------------------------------------

struct Failure {
    std::string path, message;
};

struct ReaderV {
    const json& j;
    std::string path;
    std::set<std::string> seen;

    template <class T>
    void operator()(const char* key, T& value) {
        seen.insert(key);
        const std::string p = path + pointerToken(key);
        auto it = j.find(key);
        if (it == j.end()) throw Failure{path, std::string("missing key '") + key + "'"};
        fromJson(*it, p, value);
    }
    template <class T>
    void operator()(const char* key, T& value, Optional) {
        if (j.contains(key)) (*this)(key, value);
    }

    static void finish(const ReaderV& r) {
        for (auto it = r.j.begin(); it != r.j.end(); ++it)
            if (!r.seen.count(it.key()))
                throw Failure{r.path + pointerToken(it.key()), "unknown key '" + it.key() + "'"};
    }

    static float number(const json& j, const std::string& p) {
        if (!j.is_number()) throw Failure{p, "expected a number"};
        const double d = j.get<double>();
        if (!std::isfinite(d)) throw Failure{p, "number is not finite"};
        return static_cast<float>(d);
    }

    template <class T>
    static void integer(const json& j, const std::string& p, T& out) {
        long double v;
        if (j.is_number_unsigned()) v = static_cast<long double>(j.get<unsigned long long>());
        else if (j.is_number_integer()) v = static_cast<long double>(j.get<long long>());
        else throw Failure{p, "expected an integer"};
        if (v < static_cast<long double>(std::numeric_limits<T>::min()) ||
            v > static_cast<long double>(std::numeric_limits<T>::max()))
            throw Failure{p, "integer out of range: must lie in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                                 std::to_string(std::numeric_limits<T>::max()) + "], got " +
                                 (j.is_number_unsigned() ? std::to_string(j.get<unsigned long long>())
                                                         : std::to_string(j.get<long long>()))};
        out = j.is_number_unsigned() ? static_cast<T>(j.get<unsigned long long>()) : static_cast<T>(j.get<long long>());
    }

    template <class T>
    static void fromJson(const json& j, const std::string& p, T& out) {
        if constexpr (std::is_same_v<T, float>) {
            out = number(j, p);
        } else if constexpr (std::is_same_v<T, bool>) {
            if (!j.is_boolean()) throw Failure{p, "expected true or false"};
            out = j.get<bool>();
        } else if constexpr (std::is_same_v<T, std::string>) {
            if (!j.is_string()) throw Failure{p, "expected a string"};
            out = j.get<std::string>();
        } else if constexpr (std::is_integral_v<T>) {
            integer(j, p, out);
        } else if constexpr (std::is_same_v<T, pyro::Vec3> || std::is_same_v<T, Color>) {
            if (!j.is_array() || j.size() != 3) throw Failure{p, "expected an array of 3 numbers"};
            float c[3];
            for (int i = 0; i < 3; ++i) c[i] = number(j[std::size_t(i)], p + "/" + std::to_string(i));
            out = T{c[0], c[1], c[2]};
        } else if constexpr (std::is_same_v<T, std::vector<StageId>>) {
            if (!j.is_array()) throw Failure{p, "expected an array of stage names"};
            out.clear();
            for (std::size_t i = 0; i < j.size(); ++i) {
                const std::string ip = p + "/" + std::to_string(i);
                if (!j[i].is_string()) throw Failure{ip, "expected a stage name"};
                const std::string name = j[i].get<std::string>();
                bool found = false;
                for (int s = 0; s < kStageCount && !found; ++s)
                    if (name == stageName(StageId(s))) { out.push_back(StageId(s)); found = true; }
                if (!found) throw Failure{ip, "unknown stage '" + name + "'"};
            }
        } else if constexpr (IsEnum<T>::value) {
            if (!j.is_string()) throw Failure{p, "expected a string"};
            const std::string s = j.get<std::string>();
            for (const auto& [e, name] : names(static_cast<T*>(nullptr)))
                if (s == name) { out = e; return; }
            throw Failure{p, "unknown value '" + s + "'"};
        } else if constexpr (IsStruct<T>::value) {
            if (!j.is_object()) throw Failure{p, "expected an object"};
            ReaderV r{j, p, {}};
            describe(r, out);
            finish(r);
        } else {  // std::vector of structs
            if (!j.is_array()) throw Failure{p, "expected an array"};
            out.clear();
            out.resize(j.size());
            for (std::size_t i = 0; i < j.size(); ++i) fromJson(j[i], p + "/" + std::to_string(i), out[i]);
        }
    }
};

// The JSON pointer of a field the core names ("emitters[0].halfExtents" ->
// "/simulation/emitters/0/half_extents"): the export's keys are the core's field names in
// snake case. Falls back to "/simulation" when the pointer does not name a value of `doc`.
std::string simulationPointer(const json& doc, const std::string& field) {
    std::string p = "/simulation/";
    for (const char c : field) {
        if (c == '.' || c == '[') p += '/';
        else if (c == ']') continue;
        else if (c >= 'A' && c <= 'Z') p += std::string("_") + char(c - 'A' + 'a');
        else p += c;
    }
    try {
        if (doc.contains(json::json_pointer(p))) return p;
    } catch (const json::exception&) {
    }
    return "/simulation";
}

// The numbers of `obj` (at JSON pointer `at`) against the ranges the node type `type` declares
// for the parameters of the same ids, so a runtime export is held to the ranges a preset is.
void checkDeclaredRanges(const json& obj, const std::string& at, const char* type) {
    const NodeDecl* decl = findNodeType(type);
    if (!decl || !obj.is_object()) return;
    for (const ParamDecl& p : decl->params) {
        const auto it = obj.find(p.id);
        if (it == obj.end()) continue;
        auto check = [&](const json& value, const std::string& path) {
            if (!value.is_number()) return;
            const double v = value.get<double>();
            if (!(v >= p.min && v <= p.max))
                throw Failure{path, "must lie in " + declaredRangeText(p) + ", got " + formatNumber(v)};
        };
        if (p.type == ParamType::Float || p.type == ParamType::Int) {
            check(*it, at + "/" + p.id);
        } else if ((p.type == ParamType::Vec3 || p.type == ParamType::Color) && it->is_array()) {
            for (std::size_t k = 0; k < it->size(); ++k) check((*it)[k], at + "/" + p.id + "/" + std::to_string(k));
        }
    }
}

// What loadRuntime checks beyond the field types and the core's ranges: the Output and Render
// Layer settings against their nodes' declared ranges, the bake range's order, and that
// something is simulated, as a preset's validation does.
void checkScene(const json& doc, const CompiledScene& scene) {
    if (const auto out = doc.find("output"); out != doc.end()) checkDeclaredRanges(*out, "/output", "output");
    if (const auto layers = doc.find("layers"); layers != doc.end() && layers->is_array())
        for (std::size_t i = 0; i < layers->size(); ++i)
            checkDeclaredRanges((*layers)[i], "/layers/" + std::to_string(i), "render_layer");
    if (!pyro::usableDirection(scene.output.lighting.keyDirection))
        throw Failure{"/output/key_light_direction", "the key light needs a direction: this one is too short to give one"};
    if (scene.output.bakeEnd < scene.output.bakeStart)
        throw Failure{"/output/bake_end", "bake end (" + std::to_string(scene.output.bakeEnd) +
                                              ") is before bake start (" + std::to_string(scene.output.bakeStart) + ")"};
    if (scene.simulation.emitters.empty() && scene.simulation.initialShapes.empty())
        throw Failure{"/simulation/emitters", "no emitter or initial shape: nothing to simulate"};
    // A list whose stage is not run would be silently inert; a preset's compile never writes one.
    const auto& stages = scene.simulation.stages;
    auto requireStage = [&](std::size_t count, const char* list, pyro::StageId stage) {
        if (count == 0 || std::find(stages.begin(), stages.end(), stage) != stages.end()) return;
        throw Failure{std::string("/simulation/") + list,
                      std::to_string(count) + (count == 1 ? " entry" : " entries") + " but /simulation/stages lacks '" +
                          pyro::stageName(stage) + "', which applies them: add the stage or empty the list"};
    };
    requireStage(scene.simulation.emitters.size(), "emitters", pyro::StageId::Emit);
    requireStage(scene.simulation.bodies.size(), "bodies", pyro::StageId::Bodies);
    requireStage(scene.simulation.vortexForces.size(), "vortex_forces", pyro::StageId::Forces);
    requireStage(scene.simulation.turbulences.size(), "turbulences", pyro::StageId::Forces);
}

}  // namespace

std::string exportRuntime(const CompiledScene& scene) {
    CompiledScene copy = scene;  // the field lists take non-const references
    json doc = json::object();
    doc["format"] = kRuntimeFormat;
    doc["version"] = kRuntimeVersion;
    Writer w{doc};
    describe(w, copy);
    return prettyJson(doc);
}

RuntimeLoadResult loadRuntime(const std::string& text, const std::string& file) noexcept {
    RuntimeLoadResult result;
    auto fail = [&](const std::string& path, const std::string& message) {
        result.ok = false;
        result.scene = CompiledScene{};
        try {
            result.error = file + (path.empty() ? "" : ": " + path) + ": " + message;
        } catch (...) {
        }
        return std::move(result);
    };
    try {
        if (text.size() > kMaxJsonFileBytes) return fail("", "document too large (limit 16 MiB)");
        json doc;
        if (auto problem = parseJsonSafely(text, doc)) return fail(problem->pointer, problem->message);
        if (!doc.is_object()) return fail("", "expected a JSON object at the root");
        auto fmt = doc.find("format");
        if (fmt == doc.end() || !fmt->is_string() || fmt->get<std::string>() != kRuntimeFormat)
            return fail("/format", std::string("not a Pyrograph runtime export (expected format '") + kRuntimeFormat + "')");
        auto ver = doc.find("version");
        if (ver == doc.end() || !ver->is_number_integer()) return fail("/version", "expected an integer version");
        if (ver->get<long long>() != kRuntimeVersion)
            return fail("/version", "version " + std::to_string(ver->get<long long>()) +
                                        " is not supported (this build reads version " +
                                        std::to_string(kRuntimeVersion) + ")");
        CompiledScene scene;
        ReaderV r{doc, "", {"format", "version"}};
        describe(r, scene);
        ReaderV::finish(r);
        try {
            pyro::validateDescription(scene.simulation);
        } catch (const pyro::InvalidDescriptionError& e) {
            return fail(simulationPointer(doc, e.field()), std::string(e.what()).substr(e.field().size() + 2));
        }
        checkScene(doc, scene);
        result.ok = true;
        result.scene = std::move(scene);
        result.error.clear();
        return result;
    } catch (const Failure& f) {
        return fail(f.path, f.message);
    } catch (const pyro::InvalidDescriptionError& e) {
        return fail("/simulation", std::string("invalid simulation: ") + e.what());
    } catch (const std::exception& e) {
        return fail("", e.what());
    } catch (...) {
        return fail("", "unknown error");
    }
}

RuntimeLoadResult loadRuntimeFile(const std::filesystem::path& path) noexcept {
    try {
        std::string text;
        if (auto problem = readTextFile(path, text)) {
            RuntimeLoadResult r;
            r.error = path.string() + ": " + *problem;
            return r;
        }
        return loadRuntime(text, path.string());
    } catch (...) {
        RuntimeLoadResult r;
        r.error = "cannot read the runtime export";
        return r;
    }
}

}  // namespace pyro::nodes
