// Bodies stage: rigid spheres and the fluid, after parts 4, 9 and 10 of the series.
//
// For each sphere, every vorton that has entered it is pushed back out and its vorticity is
// reassigned so that the velocity it induces at the contact point cancels the flow relative to
// the body surface (no-through and no-slip at that point). The collision is inelastic (part 4):
// the parcel (mass rho0 V) takes the body's surface velocity and the body takes its momentum,
// v' = (M v + sum m_p u_p)/(M + sum m_p), solved for all colliding parcels at once (stable at
// any mass ratio); the spin likewise from the parcels' moment sum m_p r x (u_p - v').
// Vortons touching the sphere exchange heat with it through h A (T_b - T_v), solved implicitly
// for the body and all its contact vortons together (energy is conserved and no temperature
// overshoots). A free body feels gravity minus the buoyancy of the fluid it displaces (fluid
// density sampled over the sphere from the fluid grid), quadratic drag relative to the local
// flow, and moves with the added mass of a sphere (half the displaced mass).
#include <algorithm>
#include <cmath>
#include <span>

#include "pyrograph/core/parallel.h"
#include "pyrograph/core/velocity.h"
#include "sim/state.h"

namespace pyro::sim {
namespace {

constexpr float kPi = 3.14159265358979f;

struct Exchange {
    double mass = 0.0;     // kg of colliding fluid parcels
    Vec3d momentum;        // their momentum sum m_p u_p, kg m/s
    Vec3d moment;          // sum m_p r x u_p, kg m^2/s (r from the body centre)
    double spinInertia = 0.0;  // sum 2/3 m_p |r|^2, kg m^2
    Vec3d firstMoment;     // sum m_p r, kg m
    double weight = 0.0;   // sum of w_p (J/K) for the implicit heat exchange
    double weightedT = 0.0;
    Exchange& operator+=(const Exchange& o) {
        mass += o.mass;
        momentum += o.momentum;
        moment += o.moment;
        spinInertia += o.spinInertia;
        firstMoment += o.firstMoment;
        weight += o.weight;
        weightedT += o.weightedT;
        return *this;
    }
};

Vec3d toD(Vec3 a) { return {a.x, a.y, a.z}; }

// Mean fluid density over the sphere (part 9), from the fluid grid; ambient where no grid.
float displacedDensity(const State& s, const BodyState& b) {
    const float rho0 = s.desc.fluid.ambientDensity;
    const UniformGrid<FluidSample>& g = s.fluidGrid;
    if (g.empty()) return rho0;
    const Box box = g.shape().bounds();
    static const Vec3 dirs[] = {{0, 0, 0},  {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0},
                                {0, 0, 1},  {0, 0, -1}, {1, 1, 1},  {-1, 1, 1},  {1, -1, 1},
                                {1, 1, -1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}, {-1, -1, -1}};
    double sum = 0.0;
    for (const Vec3& d : dirs) {
        const Vec3 p = b.position + normalized(d) * (0.6f * b.radius);
        const bool inside = p.x >= box.min.x && p.y >= box.min.y && p.z >= box.min.z && p.x <= box.max.x &&
                            p.y <= box.max.y && p.z <= box.max.z;
        const float rho = inside ? g.sample(p).density : rho0;
        sum += (std::isfinite(rho) && rho > 0.0f) ? rho : rho0;
    }
    return float(sum / double(std::size(dirs)));
}

}  // namespace

void bodiesStage(State& s, float dt) {
    if (s.bodies.empty()) return;
    Vortons& v = s.vortons;
    const std::size_t n = v.size();
    const FluidSettings& fl = s.desc.fluid;
    const KernelKind kind = s.desc.solver.kernel;
    const float rho0 = fl.ambientDensity;
    const Vec3 wind = s.windAt(s.time);
    const bool haveGrid = !s.velocityGrid.empty();
    std::vector<float>& conductance = s.scratchFloat2;  // G_p dt, J/K, 0 when not in contact
    conductance.resize(n);
    bool moved = false;
    for (BodyState& body : s.bodies) {
        const Vec3 c = body.position;
        const float R = body.radius;
        const Vec3 vb = body.velocity, wb = body.angularVelocity;
        const float h = body.heatTransfer;
        const float Tb = std::max(body.temperature, kMinTemperature);
        const Exchange ex = parallelReduce(
            n, Exchange{},
            [&](std::size_t b, std::size_t e) {
                Exchange acc;
                for (std::size_t p = b; p < e; ++p) {
                    conductance[p] = 0.0f;
                    const Vec3 r = v.position[p] - c;
                    const float d2 = lengthSquared(r);
                    const float hp = std::cbrt(std::max(v.volume[p], 1e-30f));
                    if (d2 >= (R + hp) * (R + hp)) continue;
                    const float d = std::sqrt(d2);
                    if (d < R) {
                        const Vec3 nrm = d > 1e-6f * R ? r / d : Vec3{0, 1, 0};
                        const Vec3 P = c + nrm * R;  // contact point
                        const Vec3 alpha = v.vorticity[p] * v.volume[p];
                        const float sigma = std::max(v.radius[p], 1e-6f);
                        // Flow at P relative to the surface, without this vorton's own part.
                        // Evaluated by the solver itself: a grid coarser than the vorton would
                        // hold only a smoothed share of the own part subtracted below.
                        Vec3 u = wind;
                        if (s.solver) {
                            Vec3 at;
                            s.solver->velocityAt(std::span<const Vec3>(&P, 1), std::span<Vec3>(&at, 1));
                            u += at;
                        } else if (haveGrid) {
                            u += s.velocityGrid.sample(P);
                        }
                        u -= kernelVelocity(kind, P - v.position[p], alpha, sigma);
                        u -= vb + cross(wb, P - c);
                        const float um = length(u);
                        Vec3 xNew = P + nrm * (0.5f * sigma);
                        Vec3 alphaNew = alpha;
                        if (um > 1e-6f) {
                            const Vec3 uh = u / um;
                            const Vec3 wh = cross(uh, nrm);
                            if (lengthSquared(wh) > 1e-6f) {
                                const Vec3 bh = normalized(nrm - uh * dot(uh, nrm));
                                xNew = P + bh * sigma;
                                const Vec3 a = normalized(wh);
                                const Vec3 ui = kernelVelocity(kind, P - xNew, a, sigma);
                                const float ui2 = lengthSquared(ui);
                                if (ui2 > 1e-20f) alphaNew = a * (-dot(u, ui) / ui2);
                            }
                        }
                        if (!isFinite(alphaNew) || !isFinite(xNew)) {
                            alphaNew = alpha;
                            xNew = P + nrm * (0.5f * sigma);
                        }
                        // The parcel's momentum goes into the (inelastic) collision with the body.
                        const float mp = rho0 * v.volume[p];
                        const Vec3 r1 = xNew - c;
                        acc.mass += mp;
                        acc.momentum += toD(v.velocity[p] * mp);
                        acc.moment += toD(cross(r1, v.velocity[p]) * mp);
                        acc.spinInertia += (2.0 / 3.0) * mp * lengthSquared(r1);
                        acc.firstMoment += toD(r1 * mp);
                        v.position[p] = xNew;
                        v.vorticity[p] = alphaNew / std::max(v.volume[p], 1e-30f);
                        v.velocity[p] = vb + cross(wb, xNew - c);
                    }
                    if (h > 0.0f) {
                        const float Cp = rho0 * fl.specificHeat * v.volume[p];  // J/K
                        const float G = h * hp * hp * dt;                        // J/K over the step
                        conductance[p] = G;
                        const double w = double(G) * Cp / (double(Cp) + G);
                        acc.weight += w;
                        acc.weightedT += w * v.temperature[p];
                    }
                }
                return acc;
            },
            [](Exchange a, const Exchange& b) { return a += b; });
        moved = true;
        const double Cb = double(body.mass()) * body.heatCapacity;
        // Implicit heat exchange: T_b' = (C_b T_b + sum w T) / (C_b + sum w).
        double TbNew = Tb;
        if (ex.weight > 0.0) TbNew = (Cb * Tb + ex.weightedT) / (Cb + ex.weight);
        if (ex.weight > 0.0) {
            const float tb = float(TbNew);
            parallelFor(n, [&](std::size_t b, std::size_t e) {
                for (std::size_t p = b; p < e; ++p) {
                    const float G = conductance[p];
                    if (G <= 0.0f) continue;
                    const float Cp = rho0 * fl.specificHeat * v.volume[p];
                    v.temperature[p] = std::max((Cp * v.temperature[p] + G * tb) / (Cp + G), kMinTemperature);
                }
            });
        }
        if (std::isfinite(TbNew)) body.temperature = std::max(float(TbNew), kMinTemperature);
        if (body.thermalExpansion && body.free)
            body.density = body.referenceDensity * body.referenceTemperature / body.temperature;
        if (!body.free) continue;
        // Motion of a free sphere.
        const float m = body.mass();
        const float vol = 4.0f / 3.0f * kPi * R * R * R;
        const float rhoF = displacedDensity(s, body);
        const float mDisp = rhoF * vol;
        const float inertia = m + 0.5f * mDisp;
        Vec3 vel = body.velocity;
        vel += fl.gravity * ((m - mDisp) * dt / inertia);
        // Perfectly inelastic collision with the parcels that hit it (momentum conserved):
        // v' = (M v + sum m_p u_p) / (M + sum m_p), the spin likewise with the parcels' moment.
        const Vec3 moment = Vec3{float(ex.moment.x), float(ex.moment.y), float(ex.moment.z)};
        if (ex.mass > 0.0) {
            const Vec3 mom{float(ex.momentum.x), float(ex.momentum.y), float(ex.momentum.z)};
            vel = (vel * inertia + mom) / float(inertia + ex.mass);
        }
        // Quadratic drag (C_d = 0.47) against the local flow, integrated implicitly.
        const Vec3 uf = (haveGrid ? s.velocityGrid.sample(body.position) : Vec3{}) + wind;
        Vec3 rel = vel - uf;
        const float kd = 0.5f * rhoF * 0.47f * kPi * R * R / inertia;
        rel = rel / (1.0f + dt * kd * length(rel));
        vel = uf + rel;
        const float I = 0.4f * m * R * R;
        Vec3 omega = body.angularVelocity;
        if (ex.mass > 0.0) {
            // sum m_p r x (u_p - v'): the parcels' moment relative to the body's new velocity.
            const Vec3 first{float(ex.firstMoment.x), float(ex.firstMoment.y), float(ex.firstMoment.z)};
            omega = (omega * I + moment - cross(first, vel)) / float(I + ex.spinInertia);
        }
        if (isFinite(vel)) body.velocity = vel;
        if (isFinite(omega)) body.angularVelocity = omega;
        body.position += body.velocity * dt;
    }
    if (moved) s.positionsChanged();
}

}  // namespace pyro::sim
