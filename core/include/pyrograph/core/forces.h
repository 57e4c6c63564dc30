// Body forces as fields, for the forces stage and for anyone who wants the same force on their
// own particles: each field gives the force per unit mass f(x, t) (m/s^2) and its curl (1/s^2),
// in closed form. An incompressible fluid feels only the curl: the stage adds dt * curl f to each
// vorton's vorticity, and the gradient part of f would be balanced by pressure.
#pragma once

#include <array>

#include "pyrograph/core/description.h"
#include "pyrograph/core/vec3.h"

namespace pyro {

class VortexForceField {
public:
    explicit VortexForceField(const VortexForceDesc& desc);
    Vec3 force(Vec3 x) const;  // m/s^2
    Vec3 curl(Vec3 x) const;   // 1/s^2
private:
    // g(z) and dg/dz of the height envelope.
    void envelope(float z, float& g, float& dg) const;
    Vec3 center_, axis_;
    float radius_, halfHeight_, strength_;
};

class TurbulenceField {
public:
    // `salt` tells apart turbulences with the same seed (the solver's seed and the index).
    TurbulenceField(const TurbulenceDesc& desc, std::uint64_t salt);
    Vec3 force(Vec3 x, double t) const;  // m/s^2
    Vec3 curl(Vec3 x, double t) const;   // 1/s^2
private:
    struct Mode {
        Vec3 k;        // wave vector, rad/m
        Vec3 a;        // unit, perpendicular to k
        Vec3 kxa;      // k x a
        float phase;   // rad
        float rate;    // its frequency, in units of the speed (0.5 .. 1.5)
    };
    void envelope(Vec3 x, float& g, Vec3& grad) const;
    float phaseAt(const Mode& m, double t) const;
    std::array<Mode, kTurbulenceModes> modes_{};
    Vec3 center_;
    float radius_, gain_, speed_;
};

}  // namespace pyro
