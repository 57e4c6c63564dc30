// Combust and flame-to-smoke stages, integrated exactly over a step at the step's starting
// temperature, so no fraction ever goes negative at any time step.
//
// Fuel -> flame: dY/dt = -k Y with k = A exp(-Ta/T) (times O/O_amb when oxygen-limited).
//   Unlimited: Y' = Y exp(-k dt).
//   Oxygen-limited: dY/dt = -c Y O, dO/dt = s dY/dt, c = A exp(-Ta/T)/O_amb, s = oxygenPerFuel;
//   D = O - s Y is invariant and Y(t) = Y0 / (e^x + s Y0 c t phi(x)), x = c D t,
//   phi(x) = (e^x - 1)/x: the exact solution (it tends to Y0 - O0/s when oxygen runs out).
// Heat: dT = G dY / c_p per unit mass (the seed multiplies by c_p; that is dimensionally wrong).
// Flame -> smoke: dF/dt = -B exp(-(T/Ts)^2) F, F' = F exp(-k dt); smoke gains what flame loses.
#include <algorithm>
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {

// Fuel remaining after dt of oxygen-limited burning (see above).
static double oxygenLimitedFuel(double Y0, double O0, double c, double sPer, double t) {
    const double D = O0 - sPer * Y0;
    const double x = c * D * t;
    const double phi = std::fabs(x) < 1e-8 ? 1.0 + 0.5 * x : std::expm1(x) / x;
    const double denom = std::exp(x) + sPer * Y0 * c * t * phi;
    if (!(denom > 0.0) || !std::isfinite(denom)) return std::isinf(denom) ? 0.0 : Y0;
    return std::clamp(Y0 / denom, 0.0, Y0);
}

void combustStage(State& s, float dt) {
    const CombustionSettings& c = s.desc.combustion;
    if (!c.enabled) return;
    Vortons& v = s.vortons;
    const float heatPerFuel = c.heatRelease / s.desc.fluid.specificHeat;  // K per unit mass fraction
    parallelFor(v.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const float Y = v.fuel[p];
            if (!(Y > 0.0f)) continue;
            const float T = std::max(v.temperature[p], kMinTemperature);
            const double arrhenius = double(c.rateFactor) * std::exp(-double(c.activationTemperature) / T);
            double burned;
            if (c.oxygenLimited) {
                const double O = std::max(0.0f, v.oxygen[p]);
                const double rest = oxygenLimitedFuel(Y, O, arrhenius / c.ambientOxygen, c.oxygenPerFuel, dt);
                burned = std::clamp(double(Y) - rest, 0.0, double(Y));
                if (c.oxygenPerFuel > 0.0f) burned = std::min(burned, O / c.oxygenPerFuel);
                v.oxygen[p] = float(std::max(0.0, O - c.oxygenPerFuel * burned));
            } else {
                burned = -double(Y) * std::expm1(-arrhenius * dt);  // Y (1 - e^{-k dt})
            }
            const float dY = std::clamp(float(burned), 0.0f, Y);
            v.fuel[p] = Y - dY;
            v.flame[p] = std::min(v.flame[p] + dY, 1.0f);
            v.temperature[p] = std::max(T + heatPerFuel * dY, kMinTemperature);
        }
    }, kVortonGrain);
}

void flameToSmokeStage(State& s, float dt) {
    const FlameToSmokeSettings& f = s.desc.flameToSmoke;
    if (!f.enabled) return;
    Vortons& v = s.vortons;
    parallelFor(v.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const float F = v.flame[p];
            if (!(F > 0.0f)) continue;
            const double a = double(std::max(v.temperature[p], kMinTemperature)) / f.smokeTemperature;
            const double k = double(f.rateFactor) * std::exp(-a * a);
            const float dF = std::clamp(float(-double(F) * std::expm1(-k * dt)), 0.0f, F);
            v.flame[p] = F - dF;
            v.smoke[p] = std::min(v.smoke[p] + dF, 1.0f - v.fuel[p] - v.flame[p]);
        }
    }, kVortonGrain);
}

}  // namespace pyro::sim
