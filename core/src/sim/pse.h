// Particle strength exchange (Degond & Mas-Gallic) over the vortons, for any per-vorton
// quantity f (vorticity or temperature):
//   df_p/dt = D / eps^2 * sum_q V_q (f_q - f_p) eta_eps(x_p - x_q),
//   eta_eps(r) = C / eps^3 exp(-|r|^2 / eps^2),  eps = eps_pq = (h_p + h_q) / 2,  h = V^(1/3),
// with C normalising the truncated kernel's second moment to 2, so the operator is D lap f at
// any particle spacing. The pair terms are antisymmetric, so sum_p V_p f_p is conserved.
// Explicit steps are split so that dt D * 4 / eps_min^2 <= 1/2 (stability, no overshoot).
// With per-vorton diffusivities added (an eddy viscosity), a pair exchanges at D + (e_p + e_q)/2,
// which keeps the pair terms antisymmetric; the split then uses D + max e.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pyrograph/core/parallel.h"
#include "sim/state.h"

namespace pyro::sim {

inline constexpr int kMaxPseIterations = 64;

template <class T>
void pseDiffuse(State& s, std::vector<T>& field, std::vector<T>& delta, float diffusivity, float dt,
                const char* what, const std::vector<float>* perVorton = nullptr) {
    Vortons& v = s.vortons;
    const std::size_t n = v.size();
    const float eMax = perVorton ? parallelReduce(
                                       n, 0.0f,
                                       [&](std::size_t b, std::size_t e) {
                                           float m = 0.0f;
                                           for (std::size_t i = b; i < e; ++i) m = std::max(m, (*perVorton)[i]);
                                           return m;
                                       },
                                       [](float a, float b) { return std::max(a, b); })
                                 : 0.0f;
    if (n < 2 || !(diffusivity + eMax > 0.0f) || !(dt > 0.0f)) return;
    s.ensureCells();
    const float hMin = parallelReduce(
        n, 1e30f,
        [&](std::size_t b, std::size_t e) {
            float m = 1e30f;
            for (std::size_t i = b; i < e; ++i) m = std::min(m, s.spacing[i]);
            return m;
        },
        [](float a, float b) { return std::min(a, b); });
    const double rate = 4.0 * (double(diffusivity) + double(eMax)) / (double(hMin) * double(hMin));
    int iters = int(std::ceil(rate * dt / 0.5));
    iters = std::max(iters, 1);
    // Both the constant and the per-vorton part are scaled down together when the limit acts.
    float D = diffusivity, eScale = 1.0f;
    if (iters > kMaxPseIterations) {
        iters = kMaxPseIterations;
        const double allowed = 0.5 * kMaxPseIterations / (4.0 * dt) * double(hMin) * double(hMin);
        eScale = float(allowed / (double(diffusivity) + double(eMax)));
        D = diffusivity * eScale;
        // A fixed text (the limit itself follows the spacing every substep), so it is reported once.
        s.warn(std::string(what) + ": diffusion limited for stability (more than " +
               std::to_string(kMaxPseIterations) + " PSE iterations per substep needed)");
    }
    const float h = dt / float(iters);
    s.ensurePseWeights();
    const std::size_t rows = s.pseRows();  // n, or 0 (no neighbours: nothing to exchange)
    if (rows == 0) return;
    delta.resize(n);
    const std::uint32_t* index = s.pseIndex.data();
    const float* weight = s.pseWeight.data();
    const float* ev = perVorton ? perVorton->data() : nullptr;
    const float halfE = 0.5f * eScale;
    for (int it = 0; it < iters; ++it) {
        parallelFor(rows, [&](std::size_t b, std::size_t e) {
            s.forEachPseRow(b, e, [&](std::uint32_t p, std::uint32_t k0, std::uint32_t k1) {
                const T fp = field[p];
                T acc{};
                if (ev) {
                    const float ep = ev[p];
                    for (std::uint32_t k = k0; k < k1; ++k)
                        acc += (field[index[k]] - fp) * (weight[k] * (D + halfE * (ep + ev[index[k]])));
                    delta[p] = acc * h;
                } else {
                    for (std::uint32_t k = k0; k < k1; ++k) acc += (field[index[k]] - fp) * weight[k];
                    delta[p] = acc * (D * h);
                }
            });
        }, kVortonGrain);
        parallelFor(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t p = b; p < e; ++p) field[p] += delta[p];
        });
    }
}

}  // namespace pyro::sim
