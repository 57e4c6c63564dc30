// Vorton configurations shared by the velocity tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "pyrograph/core/velocity.h"

namespace pyrotest {

// Owns vorton arrays and exposes them as a pyro::VortonSource.
struct VortonSet {
    std::vector<pyro::Vec3> position, vorticity;
    std::vector<float> radius, volume;
    void add(pyro::Vec3 p, pyro::Vec3 w, float sigma, float vol) {
        position.push_back(p);
        vorticity.push_back(w);
        radius.push_back(sigma);
        volume.push_back(vol);
    }
    pyro::VortonSource source() const { return {position, vorticity, radius, volume}; }
    std::size_t size() const { return position.size(); }
};

// Small counter-based generator (splitmix64) so sets are identical on every run.
struct Rng {
    std::uint64_t state;
    explicit Rng(std::uint64_t seed) : state(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    float uniform() { return float(next() >> 40) / float(1ULL << 24); }  // [0,1)
    float symmetric() { return 2.0f * uniform() - 1.0f; }                 // [-1,1)
};

// A thin ring of n vortons of circulation gamma (m^2/s), radius R, core sigma, in the
// z = 0 plane, vorticity along +theta: it moves along +z.
inline VortonSet ring(int n, float R, float sigma, float gamma) {
    VortonSet s;
    const double ds = 2.0 * M_PI * R / n;
    for (int i = 0; i < n; ++i) {
        const double phi = 2.0 * M_PI * i / n;
        const pyro::Vec3 p{float(R * std::cos(phi)), float(R * std::sin(phi)), 0.0f};
        const pyro::Vec3 t{float(-std::sin(phi)), float(std::cos(phi)), 0.0f};
        s.add(p, t * float(gamma * ds), sigma, 1.0f);  // alpha = Gamma ds, volume 1 m^3
    }
    return s;
}

// n vortons scattered in a ball of radius 1 m around `centre` (denser towards the middle),
// with random vorticity directions and magnitudes: the hard case for a treecode, because
// strengths cancel.
// sigmaJitter spreads core radii uniformly over sigma * [1 - j, 1 + j].
inline VortonSet randomBlob(int n, std::uint64_t seed, pyro::Vec3 centre = {}, float sigma = 0.08f,
                            float sigmaJitter = 0.0f) {
    VortonSet s;
    Rng rng(seed);
    while (int(s.size()) < n) {
        pyro::Vec3 p{rng.symmetric(), rng.symmetric(), rng.symmetric()};
        const float r2 = pyro::lengthSquared(p);
        if (r2 > 1.0f) continue;
        p = p * std::sqrt(r2);  // concentrate towards the centre
        const pyro::Vec3 w{rng.symmetric(), rng.symmetric(), rng.symmetric()};
        s.add(centre + p, w * 10.0f, sigma * (1.0f + sigmaJitter * rng.symmetric()), 1e-3f);
    }
    return s;
}

// n vortons in the same ball, carrying a smooth, solenoidal random vorticity field (a sum of
// eight Fourier modes of wavelength 0.5-1 m, omega = sum (k x a) cos(k.x + phase)): the kind
// of coherent field a simulation produces.
inline VortonSet smoothBlob(int n, std::uint64_t seed, float sigma = 0.08f) {
    VortonSet s = randomBlob(n, seed, {}, sigma, 0.0f);
    Rng rng(seed ^ 0x5bd1e995ULL);
    struct Mode { pyro::Vec3 k, a; float phase; };
    std::vector<Mode> modes;
    for (int m = 0; m < 8; ++m) {
        const pyro::Vec3 dir = pyro::normalized(pyro::Vec3{rng.symmetric(), rng.symmetric(), rng.symmetric()});
        const float kmag = float(2.0 * M_PI) * (1.0f + rng.uniform());
        modes.push_back({dir * kmag, pyro::Vec3{rng.symmetric(), rng.symmetric(), rng.symmetric()},
                         float(2.0 * M_PI) * rng.uniform()});
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
        pyro::Vec3 w{};
        for (const Mode& m : modes) w += pyro::cross(m.k, m.a) * std::cos(pyro::dot(m.k, s.position[i]) + m.phase);
        s.vorticity[i] = w;
    }
    return s;
}

inline double relativeL2(const std::vector<pyro::Vec3>& a, const std::vector<pyro::Vec3>& ref) {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const pyro::Vec3 d = a[i] - ref[i];
        num += double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z;
        den += double(ref[i].x) * ref[i].x + double(ref[i].y) * ref[i].y + double(ref[i].z) * ref[i].z;
    }
    return std::sqrt(num / den);
}

// True when tests should use small sizes (sanitizer builds, unless PYROGRAPH_SLOW_TESTS is set).
inline bool smallSizes() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    return std::getenv("PYROGRAPH_SLOW_TESTS") == nullptr;
#else
    return false;
#endif
}

}  // namespace pyrotest
