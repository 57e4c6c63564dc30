// Particle storage: structure of arrays, one std::vector per typed field.
//
// Vortons carry vorticity (the fluid's state); tracers are passive markers that carry
// what is rendered. Every field is listed once in forEachField, which generic code
// (resize, compaction, append) uses so that adding a field touches one place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pyrograph/core/vec3.h"

namespace pyro {

struct Vortons {
    std::vector<Vec3> position;     // m
    std::vector<Vec3> vorticity;    // 1/s (the vorton's strength is vorticity * volume)
    std::vector<Vec3> velocity;     // m/s, sampled from the velocity grid each step
    std::vector<float> radius;      // m, core radius of the regularised kernel
    std::vector<float> volume;      // m^3, volume of fluid the vorton represents
    std::vector<float> temperature; // K
    std::vector<float> fuel;        // mass fraction [0,1]
    std::vector<float> flame;       // mass fraction [0,1]
    std::vector<float> smoke;       // mass fraction [0,1]
    std::vector<float> oxygen;      // mass fraction [0,1] (used when burning is oxygen-limited)
    std::vector<float> age;         // s since emission

    template <class F>
    void forEachField(F&& f) {
        f(position); f(vorticity); f(velocity); f(radius); f(volume); f(temperature);
        f(fuel); f(flame); f(smoke); f(oxygen); f(age);
    }
    template <class F>
    void forEachField(F&& f) const {
        f(position); f(vorticity); f(velocity); f(radius); f(volume); f(temperature);
        f(fuel); f(flame); f(smoke); f(oxygen); f(age);
    }
    std::size_t size() const { return position.size(); }
    void resize(std::size_t n) { forEachField([n](auto& v) { v.resize(n); }); }
    void reserve(std::size_t n) { forEachField([n](auto& v) { v.reserve(n); }); }
    void clear() { resize(0); }
};

struct Tracers {
    std::vector<Vec3> position;     // m
    std::vector<Vec3> velocity;     // m/s
    std::vector<float> density;     // kg/m^3, rho0 T0 / temperature (ideal gas at ambient pressure)
    std::vector<float> temperature; // K, sampled from the fluid
    std::vector<float> fuel;        // mass fraction, sampled
    std::vector<float> flame;       // mass fraction, sampled
    std::vector<float> smoke;       // mass fraction, sampled
    std::vector<float> age;         // s since emission
    std::vector<float> radius;      // m, render size hint

    template <class F>
    void forEachField(F&& f) {
        f(position); f(velocity); f(density); f(temperature); f(fuel); f(flame); f(smoke); f(age); f(radius);
    }
    template <class F>
    void forEachField(F&& f) const {
        f(position); f(velocity); f(density); f(temperature); f(fuel); f(flame); f(smoke); f(age); f(radius);
    }
    std::size_t size() const { return position.size(); }
    void resize(std::size_t n) { forEachField([n](auto& v) { v.resize(n); }); }
    void reserve(std::size_t n) { forEachField([n](auto& v) { v.reserve(n); }); }
    void clear() { resize(0); }
};

// State of a rigid sphere.
struct BodyState {
    Vec3 position;          // m
    Vec3 velocity;          // m/s
    Vec3 angularVelocity;   // rad/s
    float radius = 0.5f;    // m
    float density = 1.2f;   // kg/m^3
    float temperature = 300.0f;  // K
    float heatCapacity = 1000.0f; // J/(kg K)
    bool free = false;
    float heatTransfer = 50.0f;          // h, W/(m^2 K)
    bool thermalExpansion = true;        // density = referenceDensity * referenceTemperature / T
    float referenceDensity = 1.2f;       // kg/m^3 at referenceTemperature
    float referenceTemperature = 300.0f; // K
    float mass() const { return density * 4.18879020f * radius * radius * radius; }
};

}  // namespace pyro
