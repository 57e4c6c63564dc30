#include "harness.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <new>
#include <sstream>
#include <string>

#include "pyrograph/core/errors.h"
#include "pyrograph/core/simulation.h"
#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/preset.h"
#include "pyrograph/nodes/runtime.h"

namespace pyro::fuzz {
namespace {

constexpr const char* kFile = "fuzz-input.json";

bool finite(float v) { return std::isfinite(v); }
bool fraction(float v) { return std::isfinite(v) && v >= -1e-5f && v <= 1.0f + 1e-5f; }

}  // namespace

std::string checkState(const Simulation& sim) {
    std::ostringstream out;
    const Vortons& v = sim.vortons();
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (!isFinite(v.position[i]) || !isFinite(v.vorticity[i]) || !isFinite(v.velocity[i]))
            out << "vorton " << i << " has a non-finite position, vorticity or velocity";
        else if (!finite(v.radius[i]) || !finite(v.volume[i]) || !finite(v.temperature[i]) || !finite(v.age[i]))
            out << "vorton " << i << " has a non-finite radius, volume, temperature or age";
        else if (!(v.temperature[i] > 0.0f))
            out << "vorton " << i << " has a non-positive temperature " << v.temperature[i];
        else if (!fraction(v.fuel[i]) || !fraction(v.flame[i]) || !fraction(v.smoke[i]) || !fraction(v.oxygen[i]))
            out << "vorton " << i << " has a mass fraction outside [0,1]: fuel " << v.fuel[i] << " flame "
                << v.flame[i] << " smoke " << v.smoke[i] << " oxygen " << v.oxygen[i];
        if (!out.str().empty()) return out.str();
    }
    const Tracers& t = sim.tracers();
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (!isFinite(t.position[i]) || !isFinite(t.velocity[i]) || !finite(t.density[i]) ||
            !finite(t.temperature[i]) || !finite(t.age[i]) || !finite(t.radius[i]))
            out << "tracer " << i << " has a non-finite field";
        else if (!fraction(t.fuel[i]) || !fraction(t.flame[i]) || !fraction(t.smoke[i]))
            out << "tracer " << i << " has a mass fraction outside [0,1]";
        if (!out.str().empty()) return out.str();
    }
    for (std::size_t i = 0; i < sim.bodies().size(); ++i) {
        const BodyState& b = sim.bodies()[i];
        if (!isFinite(b.position) || !isFinite(b.velocity) || !isFinite(b.angularVelocity) ||
            !finite(b.temperature) || !finite(b.density))
            out << "body " << i << " has a non-finite field";
        if (!out.str().empty()) return out.str();
    }
    const Diagnostics& d = sim.diagnostics();
    if (d.vortons != v.size() || d.tracers != t.size()) return "diagnostics counts differ from the particle arrays";
    if (v.size() > sim.description().solver.maxVortons) return "vorton count exceeds its cap";
    if (t.size() > sim.description().solver.maxTracers) return "tracer count exceeds its cap";
    if (!std::isfinite(d.totalFuel) || !std::isfinite(d.totalFlame) || !std::isfinite(d.totalSmoke) ||
        !std::isfinite(d.totalHeat) || !std::isfinite(d.maxTemperature))
        return "diagnostics totals are not finite";
    return {};
}

namespace {

// Makes the scene cheap enough for a fuzzer while keeping it valid.
void capScene(SimulationDesc& s, const HarnessLimits& lim) {
    s.solver.maxVortons = std::min(s.solver.maxVortons, lim.maxVortons);
    s.solver.maxTracers = std::min(s.solver.maxTracers, lim.maxTracers);
    s.solver.gridResolution = std::min(s.solver.gridResolution, lim.maxGridResolution);
    s.solver.maxSubsteps = std::min(s.solver.maxSubsteps, lim.maxSubsteps);
    s.solver.substeps = std::min(s.solver.substeps, s.solver.maxSubsteps);
    for (auto& shape : s.initialShapes) {
        shape.vortons = std::min(shape.vortons, lim.maxVortons);
        shape.tracers = std::min(shape.tracers, lim.maxTracers);
    }
    const auto trim = [&](auto& list) {
        if (list.size() > lim.maxSceneItems) list.resize(lim.maxSceneItems);
    };
    trim(s.emitters);
    trim(s.initialShapes);
    trim(s.bodies);
    trim(s.winds);
}

std::string runSimulation(const nodes::CompiledScene& scene, const HarnessLimits& lim, RunResult& result) {
    SimulationDesc desc = scene.simulation;
    capScene(desc, lim);
    try {
        validateDescription(desc);
    } catch (const InvalidDescriptionError&) {
        result.outcome = Outcome::SimulationSkipped;  // the caps themselves left core's ranges
        return {};
    }
    try {
        Simulation sim(desc);
        if (std::string bad = checkState(sim); !bad.empty()) return "after construction: " + bad;
        for (int f = 1; f <= lim.steps; ++f) {
            sim.step();
            if (std::string bad = checkState(sim); !bad.empty())
                return "after frame " + std::to_string(f) + ": " + bad;
        }
    } catch (const std::exception& e) {
        return std::string("simulating a compiled scene threw: ") + e.what();
    }
    result.outcome = Outcome::Simulated;
    return {};
}

std::string checkRuntimeText(const std::string& text) {
    nodes::RuntimeLoadResult r = nodes::loadRuntime(text, kFile);  // noexcept: a throw aborts here
    if (!r.ok) {
        if (r.error.empty()) return "loadRuntime refused without a message";
        return {};
    }
    try {
        validateDescription(r.scene.simulation);
    } catch (const std::exception& e) {
        return std::string("loadRuntime returned ok for a scene core rejects: ") + e.what();
    }
    return {};
}

std::string runPreset(const std::string& text, const HarnessLimits& lim, RunResult& result) {
    nodes::Graph graph;
    try {
        graph = nodes::graphFromString(text, kFile);
    } catch (const nodes::PresetError& e) {
        result.outcome = Outcome::RefusedAtLoad;
        const std::string what = e.what();
        if (e.problem().empty()) return "PresetError without a problem";
        if (e.file() != kFile || what.find(kFile) == std::string::npos)
            return "PresetError does not name the file: " + what;
        return {};
    } catch (const std::bad_alloc&) {
        return "graphFromString ran out of memory";
    } catch (const std::exception& e) {
        return std::string("graphFromString threw something other than PresetError: ") + e.what();
    }

    std::vector<nodes::Issue> issues;
    nodes::CompileResult compiled;
    try {
        issues = nodes::validate(graph);
        compiled = nodes::compile(graph);
    } catch (const std::exception& e) {
        return std::string("validate/compile threw: ") + e.what();
    }
    // compile() validates first, then may find more (e.g. fractions above 1): its errors are a
    // superset, and it yields a scene exactly when it has none.
    const bool errors = nodes::hasErrors(compiled.issues);
    if (nodes::hasErrors(issues) && !errors) return "compile lost an error that validate reported";
    if (errors == compiled.scene.has_value()) return "compile produced a scene exactly when there were errors";
    for (const auto& issue : compiled.issues)
        if (issue.message.empty()) return "an issue has no message";
    if (errors) {
        result.outcome = Outcome::RefusedByValidation;
        return {};
    }

    // Save -> load -> save is byte-identical, and the reloaded graph is equal.
    try {
        const std::string saved = nodes::graphToString(graph);
        const nodes::Graph again = nodes::graphFromString(saved, kFile);
        if (!(again == graph)) return "a valid graph reloads unequal after saving";
        if (nodes::graphToString(again) != saved) return "save -> load -> save is not byte-identical";
    } catch (const std::exception& e) {
        return std::string("a valid graph does not reload after saving: ") + e.what();
    }

    const nodes::CompiledScene& scene = *compiled.scene;
    try {
        validateDescription(scene.simulation);
    } catch (const std::exception& e) {
        return std::string("compile produced a description core rejects: ") + e.what();
    }
    try {
        const std::string exported = nodes::exportRuntime(scene);
        const nodes::RuntimeLoadResult back = nodes::loadRuntime(exported, kFile);
        if (!back.ok) return "the runtime export of a compiled scene does not load: " + back.error;
        if (nodes::exportRuntime(back.scene) != exported) return "runtime export -> load -> export differs";
    } catch (const std::exception& e) {
        return std::string("exportRuntime threw: ") + e.what();
    }
    return runSimulation(scene, lim, result);
}

}  // namespace

RunResult runOne(const std::uint8_t* data, std::size_t size, const HarnessLimits& limits) {
    RunResult result;
    const std::string text(reinterpret_cast<const char*>(data), size);
    result.violation = runPreset(text, limits, result);
    if (result.violation.empty()) result.violation = checkRuntimeText(text);
    return result;
}

}  // namespace pyro::fuzz
