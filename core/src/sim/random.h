// Counter-based random numbers: the k-th number of particle `serial` is a pure function of
// (seed, serial, k), so emission is identical whatever runs in parallel and in what order.
#pragma once

#include <cmath>
#include <cstdint>

#include "pyrograph/core/vec3.h"

namespace pyro::sim {

inline std::uint64_t mix64(std::uint64_t z) {  // SplitMix64 finaliser
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

class CounterRng {
public:
    CounterRng(std::uint64_t seed, std::uint64_t serial, std::uint64_t stream = 0)
        : key_(mix64(seed ^ mix64(serial ^ mix64(stream + 0x5851F42D4C957F2Dull)))) {}
    float uniform() {  // [0, 1)
        return float(mix64(key_ + 0xD1B54A32D192ED03ull * ++n_) >> 40) * (1.0f / 16777216.0f);
    }
    float symmetric() { return 2.0f * uniform() - 1.0f; }  // [-1, 1)
    Vec3 unitVector() {
        const float z = symmetric();
        const float phi = 6.28318530718f * uniform();
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        return {r * std::cos(phi), r * std::sin(phi), z};
    }
    Vec3 inBall(float radius) { return unitVector() * (radius * std::cbrt(uniform())); }

private:
    std::uint64_t key_;
    std::uint64_t n_ = 0;
};

}  // namespace pyro::sim
