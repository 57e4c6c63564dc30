// The matrix exponential of the stretch stage's exponential integrator,
//     omega' = exp(dt (grad u)^T) omega,
// by scaling and squaring of the degree-6 Taylor polynomial (exact for the linear ODE with the
// gradient frozen over the substep, up to the polynomial's truncation: at most
// |B|^7 / 7! = 1.6e-6 relative per application of the scaled matrix B, |B| <= 1/2). Inline, so
// the stage's per-vorton loop keeps it in its body; tests/core/sim/test_stretch.cpp checks it
// against closed forms.
#pragma once

#include <algorithm>
#include <cmath>

#include "pyrograph/core/vec3.h"

namespace pyro::sim {

namespace exponential_detail {

// 1/k for the Taylor terms: multiplying by the reciprocal (a division per entry cost more than
// the products, for a difference in the last bit).
constexpr float kInverse[7] = {0.0f, 1.0f, 1.0f / 2.0f, 1.0f / 3.0f, 1.0f / 4.0f, 1.0f / 5.0f, 1.0f / 6.0f};

// The halvings s that bring A's infinity norm to at most 1/2 (at most 40), and B = A 2^-s.
inline int halve(const Mat3& A, Mat3& B) {
    float norm = 0.0f;
    for (int i = 0; i < 3; ++i)
        norm = std::max(norm, std::fabs(A.m[i][0]) + std::fabs(A.m[i][1]) + std::fabs(A.m[i][2]));
    int sq = 0;
    while (norm > 0.5f && sq < 40) {
        norm *= 0.5f;
        ++sq;
    }
    const float scale = std::ldexp(1.0f, -sq);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) B.m[i][j] = A.m[i][j] * scale;
    return sq;
}

}  // namespace exponential_detail

// exp(A), A scaled by 2^-s until its infinity norm is at most 1/2, then the Taylor polynomial
// T6 of the scaled matrix squared s times.
inline Mat3 expm(const Mat3& A) {
    using namespace exponential_detail;
    Mat3 B, E, term;
    const int sq = halve(A, B);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) E.m[i][j] = term.m[i][j] = (i == j) ? 1.0f : 0.0f;
    auto mul = [](const Mat3& a, const Mat3& b) {
        Mat3 c;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) c.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
        return c;
    };
    for (int k = 1; k <= 6; ++k) {  // term_k = term_(k-1) B / k
        term = mul(term, B);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                term.m[i][j] *= kInverse[k];
                E.m[i][j] += term.m[i][j];
            }
    }
    for (int k = 0; k < sq; ++k) E = mul(E, E);
    return E;
}

// exp(A) w, the same approximation (T6(B))^(2^s) w without forming the matrix.
// Horner: T6(B) w = w + B (w + B/2 (w + ... (w + B/6 w))), 6 matrix-vector products, applied
// 2^s times; expm's 6 + s matrix products cost less from s = 3 on (an infinity norm above 2: a
// strain that may grow |omega| by more than e^2 in one substep, which the stage's cap of twice
// |omega| then limits anyway).
inline Vec3 expTimes(const Mat3& A, Vec3 w) {
    using namespace exponential_detail;
    Mat3 B;
    const int sq = halve(A, B);
    if (sq > 2) return expm(A) * w;
    for (int rep = 0; rep < (1 << sq); ++rep) {
        Vec3 acc = w;
        for (int k = 6; k >= 1; --k) acc = w + (B * acc) * kInverse[k];
        w = acc;
    }
    return w;
}

}  // namespace pyro::sim
