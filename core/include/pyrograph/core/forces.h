// Body forces as fields, for the forces stage and for anyone who wants the same force on their
// own particles: each field gives the force per unit mass f(x, t) (m/s^2) and its curl (1/s^2),
// in closed form. An incompressible fluid feels only the curl: the stage adds dt * curl f to each
// vorton's vorticity, and the gradient part of f would be balanced by pressure.
#pragma once

#include <cstdint>

#include "pyrograph/core/description.h"
#include "pyrograph/core/lanes8.h"
#include "pyrograph/core/vec3.h"

namespace pyro {

class VortexForceField {
public:
    explicit VortexForceField(const VortexForceDesc& desc);
    Vec3 force(Vec3 x) const;  // m/s^2
    Vec3 curl(Vec3 x) const;   // 1/s^2
private:
    struct Local {
        Vec3 r;                // offset across the axis, m
        float falloff = 1.0f;  // 1 in the core, radius^2 / rho^2 outside
        float g = 1.0f, dg = 0.0f;  // the height envelope and its slope along the axis, 1/m
        bool core = true;
    };
    Local local(Vec3 x) const;
    // g(z) and dg/dz of the height envelope.
    void envelope(float z, float& g, float& dg) const;
    Vec3 center_, axis_;
    float radius_, halfHeight_, strength_;
};

class TurbulenceField {
    static_assert(kTurbulenceModes == 8, "the waves are the eight lanes of one lanes8 vector");

public:
    // `salt` tells apart turbulences with the same seed (the solver's seed and the index).
    TurbulenceField(const TurbulenceDesc& desc, std::uint64_t salt);

    // The field at one instant: the waves' phases at that time worked out once, for many points
    // (the forces stage takes one a substep). Holds a pointer to its field.
    class Instant {
    public:
        Vec3 force(Vec3 x) const;  // m/s^2
        Vec3 curl(Vec3 x) const;   // 1/s^2
    private:
        friend class TurbulenceField;
        const TurbulenceField* field_ = nullptr;
        alignas(32) float phase_[kTurbulenceModes] = {};  // phi_m - 2 pi s_m speed t, reduced, rad
    };
    Instant at(double t) const;

    Vec3 force(Vec3 x, double t) const { return at(t).force(x); }  // m/s^2
    Vec3 curl(Vec3 x, double t) const { return at(t).curl(x); }    // 1/s^2

private:
    void envelope(Vec3 x, float& g, Vec3& grad) const;
    static void waves(const TurbulenceField& F, const float* phase, Vec3 d, lanes8::F8& sine, lanes8::F8& cosine);
    // The waves, one array a component (eight lanes): wave vector k (rad/m), unit amplitude
    // direction a across it, k x a, phase (rad) and frequency factor s_m.
    alignas(32) float kx_[kTurbulenceModes] = {}, ky_[kTurbulenceModes] = {}, kz_[kTurbulenceModes] = {};
    alignas(32) float ax_[kTurbulenceModes] = {}, ay_[kTurbulenceModes] = {}, az_[kTurbulenceModes] = {};
    alignas(32) float cx_[kTurbulenceModes] = {}, cy_[kTurbulenceModes] = {}, cz_[kTurbulenceModes] = {};
    float phase_[kTurbulenceModes] = {}, rate_[kTurbulenceModes] = {};
    Vec3 center_;
    float radius_, gain_, speed_;
};

}  // namespace pyro
