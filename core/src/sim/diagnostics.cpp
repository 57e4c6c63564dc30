// Diagnostics of the current state: ordered reductions over vortons (pyro::parallelReduce).
#include <algorithm>
#include <cmath>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {
namespace {
struct Sums {
    Vec3d vorticity, linear, angular;
    double fuel = 0, flame = 0, smoke = 0, heat = 0;
    float maxT = 0;
};
Vec3d toD(Vec3 a) { return {a.x, a.y, a.z}; }
Vec3d crossD(Vec3d a, Vec3d b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
}  // namespace

void computeDiagnostics(State& s) {
    const Vortons& v = s.vortons;
    const double rhoCp = double(s.desc.fluid.ambientDensity) * s.desc.fluid.specificHeat;
    const double Ta = s.desc.fluid.ambientTemperature;
    const Sums sums = parallelReduce(
        v.size(), Sums{},
        [&](std::size_t b, std::size_t e) {
            Sums a;
            for (std::size_t i = b; i < e; ++i) {
                const double V = v.volume[i];
                const Vec3d x = toD(v.position[i]);
                Vec3d al = toD(v.vorticity[i]);
                al = {al.x * V, al.y * V, al.z * V};
                a.vorticity += al;
                const Vec3d l = crossD(x, al);
                a.linear += Vec3d{0.5 * l.x, 0.5 * l.y, 0.5 * l.z};
                const Vec3d g = crossD(x, l);
                a.angular += Vec3d{g.x / 3.0, g.y / 3.0, g.z / 3.0};
                a.fuel += v.fuel[i] * V;
                a.flame += v.flame[i] * V;
                a.smoke += v.smoke[i] * V;
                a.heat += rhoCp * (double(v.temperature[i]) - Ta) * V;
                a.maxT = std::max(a.maxT, v.temperature[i]);
            }
            return a;
        },
        [](Sums a, const Sums& b) {
            a.vorticity += b.vorticity;
            a.linear += b.linear;
            a.angular += b.angular;
            a.fuel += b.fuel;
            a.flame += b.flame;
            a.smoke += b.smoke;
            a.heat += b.heat;
            a.maxT = std::max(a.maxT, b.maxT);
            return a;
        });
    Diagnostics& d = s.diag;
    d.frame = s.frame;
    d.time = s.time;
    d.vortons = v.size();
    d.tracers = s.tracers.size();
    d.totalVorticity = sums.vorticity;
    d.linearImpulse = sums.linear;
    d.angularImpulse = sums.angular;
    d.totalFuel = sums.fuel;
    d.totalFlame = sums.flame;
    d.totalSmoke = sums.smoke;
    d.totalHeat = sums.heat;
    d.maxTemperature = sums.maxT;
}

}  // namespace pyro::sim
