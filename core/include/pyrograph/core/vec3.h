// Small value types used across core: 3-vectors, 3x3 matrices and boxes.
#pragma once

#include <algorithm>
#include <cmath>

namespace pyro {

struct Vec3 {
    float x = 0.0f, y = 0.0f, z = 0.0f;

    constexpr Vec3() = default;
    constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}

    constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }

    constexpr Vec3 operator+(Vec3 b) const { return {x + b.x, y + b.y, z + b.z}; }
    constexpr Vec3 operator-(Vec3 b) const { return {x - b.x, y - b.y, z - b.z}; }
    constexpr Vec3 operator-() const { return {-x, -y, -z}; }
    constexpr Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
    constexpr Vec3 operator/(float s) const { return {x / s, y / s, z / s}; }
    Vec3& operator+=(Vec3 b) { x += b.x; y += b.y; z += b.z; return *this; }
    Vec3& operator-=(Vec3 b) { x -= b.x; y -= b.y; z -= b.z; return *this; }
    Vec3& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
    constexpr bool operator==(const Vec3&) const = default;
};

constexpr Vec3 operator*(float s, Vec3 v) { return v * s; }
constexpr float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3 a) { return std::sqrt(dot(a, a)); }
constexpr float lengthSquared(Vec3 a) { return dot(a, a); }
inline Vec3 normalized(Vec3 a) {
    const float l = length(a);
    return l > 0.0f ? a / l : Vec3{};
}
inline Vec3 componentMin(Vec3 a, Vec3 b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3 componentMax(Vec3 a, Vec3 b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
inline bool isFinite(Vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

// Two unit vectors completing `axis` (unit) to a right-handed orthonormal basis (e1 x e2 = axis).
inline void basisAround(Vec3 axis, Vec3& e1, Vec3& e2) {
    const Vec3 helper = std::fabs(axis.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    e1 = normalized(cross(helper, axis));
    e2 = cross(axis, e1);
}

// Double-precision 3-vector for accumulating diagnostics (sums over many particles).
struct Vec3d {
    double x = 0.0, y = 0.0, z = 0.0;
    Vec3d& operator+=(Vec3d b) { x += b.x; y += b.y; z += b.z; return *this; }
    Vec3d& operator+=(Vec3 b) { x += b.x; y += b.y; z += b.z; return *this; }
    friend Vec3d operator+(Vec3d a, Vec3d b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
};

// Row-major 3x3 matrix. m[i][j] = d u_i / d x_j when used as a velocity gradient.
struct Mat3 {
    float m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    Vec3 operator*(Vec3 v) const {
        return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
                m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
    }
    // (transpose * v): used by the transpose form of vortex stretching.
    Vec3 transposeTimes(Vec3 v) const {
        return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
                m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
                m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
    }
    // Element-wise sum, difference and scaling (what UniformGrid<Mat3>::sample needs).
    Mat3 operator+(const Mat3& b) const {
        Mat3 r;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) r.m[i][j] = m[i][j] + b.m[i][j];
        return r;
    }
    Mat3 operator-(const Mat3& b) const {
        Mat3 r;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) r.m[i][j] = m[i][j] - b.m[i][j];
        return r;
    }
    Mat3 operator*(float s) const {
        Mat3 r;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) r.m[i][j] = m[i][j] * s;
        return r;
    }
    Mat3& operator+=(const Mat3& b) { *this = *this + b; return *this; }
    bool operator==(const Mat3& b) const {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                if (m[i][j] != b.m[i][j]) return false;
        return true;
    }
};

inline Mat3 operator*(float s, const Mat3& a) { return a * s; }

// Axis-aligned box, metres.
struct Box {
    Vec3 min{1e30f, 1e30f, 1e30f};
    Vec3 max{-1e30f, -1e30f, -1e30f};
    bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
    void include(Vec3 p) { min = componentMin(min, p); max = componentMax(max, p); }
    void include(const Box& b) { if (!b.empty()) { include(b.min); include(b.max); } }
    void inflate(float r) { min -= Vec3{r, r, r}; max += Vec3{r, r, r}; }
    Vec3 extent() const { return max - min; }
    Vec3 center() const { return (min + max) * 0.5f; }
};

}  // namespace pyro
