// Heat stage: thermal diffusion dT/dt = kappa lap T by PSE (pse.h; conserves sum V T, hence
// total heat rho0 c_p sum V (T - T_amb)), then radiative cooling dT/dt = -k (T^4 - T_amb^4)
// integrated by backward Euler, solved by safeguarded Newton iteration: the new temperature
// always lies between the old one and ambient, at any k and dt.
#include <algorithm>
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "sim/pse.h"

namespace pyro::sim {

// One backward-Euler step of dT/dt = -k (T^4 - Ta^4): solve T' + dt k (T'^4 - Ta^4) = T.
float radiate(float T, float Ta, float kdt) {
    if (!(kdt > 0.0f) || T == Ta) return T;
    double lo = std::min(T, Ta), hi = std::max(T, Ta);
    const double ta4 = double(Ta) * Ta * Ta * Ta;
    double x = T;  // f(x) = x + kdt (x^4 - Ta^4) - T is increasing and convex
    for (int it = 0; it < 40; ++it) {
        const double x3 = x * x * x;
        const double f = x + kdt * (x3 * x - ta4) - T;
        if (f > 0) hi = x; else lo = x;
        const double fp = 1.0 + 4.0 * kdt * x3;
        double nx = x - f / fp;
        if (!(nx > lo && nx < hi)) nx = 0.5 * (lo + hi);  // keep the bracket
        if (std::fabs(nx - x) <= 1e-7 * std::fabs(x)) { x = nx; break; }
        x = nx;
    }
    return float(std::clamp(x, double(std::min(T, Ta)), double(std::max(T, Ta))));
}

void heatStage(State& s, float dt) {
    Vortons& v = s.vortons;
    pseDiffuse(s, v.temperature, s.scratchFloat, s.desc.fluid.thermalDiffusivity, dt, "thermalDiffusivity");
    const float k = s.desc.fluid.radiativeCooling;
    const float Ta = s.desc.fluid.ambientTemperature;
    parallelFor(v.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            float T = std::max(v.temperature[p], kMinTemperature);
            if (k > 0.0f) T = radiate(T, Ta, k * dt);
            v.temperature[p] = std::isfinite(T) ? T : Ta;
        }
    }, kVortonGrain);
}

}  // namespace pyro::sim
