// Helpers shared by the simulation tests.
#pragma once

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

#include "pyrograph/core/simulation.h"

namespace simtest {

// Smaller problems in sanitizer / debug builds unless PYROGRAPH_SLOW_TESTS is set.
inline bool reducedSize() {
    if (std::getenv("PYROGRAPH_SLOW_TESTS")) return false;
#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
    return true;
#else
    return false;
#endif
}

// True when every field of the particle sets a and b (Vortons, Tracers) holds the same bytes.
template <class P>
bool sameBits(const P& a, const P& b) {
    std::vector<std::pair<const void*, std::size_t>> fa, fb;
    a.forEachField([&](const auto& f) { fa.push_back({f.data(), f.size() * sizeof(f[0])}); });
    b.forEachField([&](const auto& f) { fb.push_back({f.data(), f.size() * sizeof(f[0])}); });
    for (std::size_t i = 0; i < fa.size(); ++i)
        if (fa[i].second != fb[i].second || std::memcmp(fa[i].first, fb[i].first, fa[i].second) != 0) return false;
    return true;
}

// A description that runs only the given stages.
inline pyro::SimulationDesc onlyStages(std::vector<pyro::StageId> stages) {
    pyro::SimulationDesc d;
    d.stages = std::move(stages);
    return d;
}

// Appends one vorton with the given state.
inline void addVorton(pyro::Vortons& v, pyro::Vec3 x, float volume, float radius, float temperature,
                      pyro::Vec3 omega = {}, float fuel = 0, float flame = 0, float smoke = 0, float oxygen = 0) {
    v.position.push_back(x);
    v.vorticity.push_back(omega);
    v.velocity.push_back({});
    v.radius.push_back(radius);
    v.volume.push_back(volume);
    v.temperature.push_back(temperature);
    v.fuel.push_back(fuel);
    v.flame.push_back(flame);
    v.smoke.push_back(smoke);
    v.oxygen.push_back(oxygen);
    v.age.push_back(0);
}

}  // namespace simtest
