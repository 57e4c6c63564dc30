// A uniform grid of values at points (not cells), with trilinear sampling.
// Used for velocity, its gradient and the fused scalar transfer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "pyrograph/core/lanes8.h"
#include "pyrograph/core/parallel.h"
#include "pyrograph/core/vec3.h"

namespace pyro {

struct GridShape {
    Vec3 origin;               // position of point (0,0,0), metres
    Vec3 spacing{1, 1, 1};     // distance between neighbouring points, metres
    int nx = 0, ny = 0, nz = 0;  // number of points per axis

    std::size_t pointCount() const { return std::size_t(nx) * std::size_t(ny) * std::size_t(nz); }
    std::size_t index(int i, int j, int k) const {
        return (std::size_t(k) * std::size_t(ny) + std::size_t(j)) * std::size_t(nx) + std::size_t(i);
    }
    Vec3 position(int i, int j, int k) const {
        return {origin.x + spacing.x * float(i), origin.y + spacing.y * float(j), origin.z + spacing.z * float(k)};
    }
    Box bounds() const {
        Box b;
        b.min = origin;
        b.max = position(nx - 1, ny - 1, nz - 1);
        return b;
    }
    float cellVolume() const { return spacing.x * spacing.y * spacing.z; }

    // Shape spanning `box` with at most `maxPointsPerAxis` points along the longest axis and
    // cubic cells. The box is padded by half a cell so boundary particles sample inside.
    static GridShape spanning(const Box& box, int maxPointsPerAxis) {
        GridShape s;
        maxPointsPerAxis = std::max(maxPointsPerAxis, 2);
        Vec3 ext = box.empty() ? Vec3{1, 1, 1} : box.extent();
        float longest = std::max({ext.x, ext.y, ext.z, 1e-6f});
        float h = longest / float(maxPointsPerAxis - 2);
        Vec3 lo = (box.empty() ? Vec3{} : box.min) - Vec3{h, h, h} * 0.5f;
        s.origin = lo;
        s.spacing = {h, h, h};
        s.nx = std::clamp(int(std::ceil(ext.x / h)) + 2, 2, maxPointsPerAxis);
        s.ny = std::clamp(int(std::ceil(ext.y / h)) + 2, 2, maxPointsPerAxis);
        s.nz = std::clamp(int(std::ceil(ext.z / h)) + 2, 2, maxPointsPerAxis);
        return s;
    }

    // Cell containing p (clamped to the grid) and the fractional position inside it, in [0,1].
    void locate(Vec3 p, int& i, int& j, int& k, Vec3& t) const {
        auto axis = [](float v, float o, float h, int n, int& c, float& f) {
            float u = (v - o) / h;
            if (!(u >= 0.0f)) u = 0.0f;  // also catches NaN
            float maxU = float(n - 1);
            if (u > maxU) u = maxU;
            c = std::min(int(u), n - 2);
            f = u - float(c);
        };
        axis(p.x, origin.x, spacing.x, nx, i, t.x);
        axis(p.y, origin.y, spacing.y, ny, j, t.y);
        axis(p.z, origin.z, spacing.z, nz, k, t.z);
    }
};

template <class T>
class UniformGrid {
public:
    UniformGrid() = default;
    explicit UniformGrid(const GridShape& s, T fill = T{}) { reset(s, fill); }

    void reset(const GridShape& s, T fill = T{}) {
        shape_ = s;
        data_.assign(s.pointCount(), fill);
    }
    // Takes the shape without filling: points keep whatever the buffer held (new ones are
    // value-initialised). For a caller that writes every point next, where reset() would first
    // clear the whole grid on one thread.
    void reshape(const GridShape& s) {
        shape_ = s;
        data_.resize(s.pointCount());
    }
    const GridShape& shape() const { return shape_; }
    bool empty() const { return data_.empty(); }
    std::size_t size() const { return data_.size(); }
    T& at(int i, int j, int k) { return data_[shape_.index(i, j, k)]; }
    const T& at(int i, int j, int k) const { return data_[shape_.index(i, j, k)]; }
    T* data() { return data_.data(); }
    const T* data() const { return data_.data(); }
    std::vector<T>& values() { return data_; }
    const std::vector<T>& values() const { return data_; }

    // Trilinear interpolation; positions outside the grid are clamped to its boundary.
    T sample(Vec3 p) const {
        int i, j, k;
        Vec3 t;
        shape_.locate(p, i, j, k, t);
        const std::size_t sx = 1, sy = std::size_t(shape_.nx), sz = std::size_t(shape_.nx) * std::size_t(shape_.ny);
        const std::size_t b = shape_.index(i, j, k);
        const T* d = data_.data();
        T c00 = d[b] * (1 - t.x) + d[b + sx] * t.x;
        T c10 = d[b + sy] * (1 - t.x) + d[b + sy + sx] * t.x;
        T c01 = d[b + sz] * (1 - t.x) + d[b + sz + sx] * t.x;
        T c11 = d[b + sz + sy] * (1 - t.x) + d[b + sz + sy + sx] * t.x;
        T c0 = c00 * (1 - t.y) + c10 * t.y;
        T c1 = c01 * (1 - t.y) + c11 * t.y;
        return c0 * (1 - t.z) + c1 * t.z;
    }

private:
    GridShape shape_;
    std::vector<T> data_;
};

// The cell search and trilinear weights of the per-point samplers below, with the grid's
// constants (inverse spacing, strides, clamp limits) computed once. Same clamping as
// UniformGrid::sample; the cell coordinate is found by multiplying with the inverse spacing,
// so results may differ from sample() in the last bit.
//
// The search runs on the three axes at once, as 4-wide vectors (GCC vector extensions; the
// fourth lane is zero): one subtract, multiply, two clamps, a truncation and a conversion back,
// where axis by axis it was a chain of scalar operations per axis. Same operations per lane,
// so the same cells and weights. 1.4x faster per velocity sample in a micro-benchmark (SSE2
// and AVX2 builds alike, 2026-12-17).
struct GridCells {
    typedef float F4 __attribute__((vector_size(16)));
    typedef int I4 __attribute__((vector_size(16)));

    Vec3 o, inv;  // origin (m) and inverse spacing (1/m)
    std::size_t sy = 0, sz = 0;

    GridCells() = default;
    explicit GridCells(const GridShape& s)
        : o(s.origin), inv{1.0f / s.spacing.x, 1.0f / s.spacing.y, 1.0f / s.spacing.z},
          sy(std::size_t(s.nx)), sz(std::size_t(s.nx) * std::size_t(s.ny)), o4{o.x, o.y, o.z, 0.0f},
          inv4{inv.x, inv.y, inv.z, 0.0f}, max4{float(s.nx - 1), float(s.ny - 1), float(s.nz - 1), 0.0f},
          maxCell4{s.nx - 2, s.ny - 2, s.nz - 2, 0} {
        for (int c = 0; c < 3; ++c)
            for (int l = 0; l < kRun; ++l) {
                const int a = (8 * c + l) % 3;
                run_.o[c][l] = o4[a];
                run_.inv[c][l] = inv4[a];
                run_.max[c][l] = max4[a];
                run_.maxCell[c][l] = maxCell4[a];
                run_.stride[c][l] = a == 0 ? 1 : a == 1 ? int(sy) : int(sz);
            }
    }

    // Offset of the first corner (i, j, k) of the cell holding p (clamped to the grid), and p's
    // fractional position in that cell, each in [0, 1]. A NaN coordinate goes to cell 0.
    std::size_t locate(Vec3 p, float& tx, float& ty, float& tz) const {
        F4 t;
        const I4 c = cell(p, t);
        tx = t[0];
        ty = t[1];
        tz = t[2];
        return std::size_t(c[2]) * sz + std::size_t(c[1]) * sy + std::size_t(c[0]);
    }

    // Trilinear interpolation of the point values d (any type with + - and * float).
    template <class E>
    E interpolate(const E* d, Vec3 p) const {
        float tx, ty, tz;
        const std::size_t c = locate(p, tx, ty, tz);
        return interpolateAt(d, c, tx, ty, tz);
    }

    // Trilinear interpolation in the cell whose first corner is d[c], at fractions (tx, ty, tz)
    // (from locate() or locateRun()).
    // The corners are read through one pointer per x-pair (c, cy = c + sy, cz, cyz), so each
    // pair's second corner is a constant displacement of the first: with six stride offsets
    // (sy, sy + 1, sz, ...) the compiler ran out of registers in the tracer loops and reloaded
    // them from the stack for every sample.
    template <class E>
    E interpolateAt(const E* d, std::size_t first, float tx, float ty, float tz) const {
        const E* c = d + first;
        const E* cy = c + sy;
        const E* cz = c + sz;
        const E* cyz = cz + sy;
        const E c00 = c[0] + (c[1] - c[0]) * tx;
        const E c10 = cy[0] + (cy[1] - cy[0]) * tx;
        const E c01 = cz[0] + (cz[1] - cz[0]) * tx;
        const E c11 = cyz[0] + (cyz[1] - cyz[0]) * tx;
        const E c0 = c00 + (c10 - c00) * ty;
        const E c1 = c01 + (c11 - c01) * ty;
        return c0 + (c1 - c0) * tz;
    }

    // locate() for a run of kRun consecutive points p[0 .. kRun): t[3l .. 3l + 2] are point l's
    // fractions and scaled[3l + a] its cell index along axis a times that axis' stride, so
    // that its first corner is scaled[3l] + scaled[3l + 1] + scaled[3l + 2], the same cell and
    // fractions as locate() gives.
    // The run's 24 coordinates are read as they lie in memory, x0 y0 z0 x1 ... z7, as three
    // 8-lane vectors, so lane l of vector c always holds axis (8c + l) mod 3 and the constants
    // are laid out in that pattern (finiteBounds reads points the same way). Each coordinate
    // takes exactly cell()'s operations, 8 at a time instead of 3 (of 4 lanes) per point, in
    // 32-bit integers (the simulation's grids hold at most 128^3 points).
    static constexpr int kRun = 8;
    void locateRun(const Vec3* p, int* scaled, float* t) const {
        using lanes8::F8, lanes8::I8, lanes8::load, lanes8::store;
        static_assert(sizeof(Vec3) == 3 * sizeof(float));
        const float* f = &p->x;
        for (int c = 0; c < 3; ++c) {
            F8 u = (load(f + 8 * c) - load(run_.o[c])) * load(run_.inv[c]);
            u = u >= 0.0f ? u : F8{};  // also catches NaN
            const F8 top = load(run_.max[c]);
            u = u <= top ? u : top;
            I8 k = __builtin_convertvector(u, I8);
            const I8 kTop = load(run_.maxCell[c]);
            k = k < kTop ? k : kTop;
            store(t + 8 * c, u - __builtin_convertvector(k, F8));
            store(scaled + 8 * c, k * load(run_.stride[c]));
        }
    }

    // The cell interpolate() reads for p (its corners are (i..i+1, j..j+1, k..k+1)).
    void cellOf(Vec3 p, int& i, int& j, int& k) const {
        F4 t;
        const I4 c = cell(p, t);
        i = c[0];
        j = c[1];
        k = c[2];
    }

private:
    // The cell search of locate() and cellOf(): cell indices and fractional position.
    I4 cell(Vec3 p, F4& t) const {
        const F4 q = {p.x, p.y, p.z, 0.0f};
        F4 u = (q - o4) * inv4;
        u = u >= 0.0f ? u : F4{};  // also catches NaN
        u = u <= max4 ? u : max4;
        I4 c = __builtin_convertvector(u, I4);
        c = c < maxCell4 ? c : maxCell4;
        t = u - __builtin_convertvector(c, F4);
        return c;
    }

    F4 o4{}, inv4{}, max4{};  // the constants as 4-wide vectors (fourth lane zero)
    I4 maxCell4{};            // largest cell index per axis
    // The constants in locateRun()'s pattern: entry [c][l] is axis (8c + l) mod 3's.
    struct RunConstants {
        float o[3][kRun]{}, inv[3][kRun]{}, max[3][kRun]{};
        int maxCell[3][kRun]{}, stride[3][kRun]{};
    } run_;
};

// Trilinear sampling of one grid, for loops over many points.
template <class T>
class GridSampler {
public:
    explicit GridSampler(const UniformGrid<T>& g) : d_(g.data()), cells_(g.shape()) {}
    T operator()(Vec3 p) const { return cells_.interpolate(d_, p); }

private:
    const T* d_;
    GridCells cells_;
};

// Trilinear sampling of a grid of small float structs (a Vec3, the fluid scalars) from a copy
// padded to `Lanes` floats per point, for the per-particle loops: with 8 lanes each corner is
// one aligned load and each interpolation one 8-wide operation; with 4 (a Vec3) a cell's two
// corners along x are one 8-float load and the interpolation runs on such pairs (View's
// interpolated()). GCC vector extensions: AVX for 8 floats in the x86-64-v3 build, two SSE
// operations otherwise. Same
// cells as GridSampler; results agree with it to rounding. Loops take a View (a pointer and the
// constants, copied into registers) so stores to particle arrays cannot make the compiler
// reload the constants.
template <class T, int Lanes>
class PaddedSampler {
    static_assert(std::is_trivially_copyable_v<T> && sizeof(T) <= Lanes * sizeof(float) && sizeof(T) % sizeof(float) == 0,
                  "T must be a struct of at most Lanes floats");

public:
    typedef float Lane __attribute__((vector_size(Lanes * sizeof(float))));
    // One padded point (a struct, so that std::vector keeps the vector type and its alignment).
    struct Point {
        Lane v;
    };

    struct View {
        const Lane* d = nullptr;
        GridCells cells;

        T operator()(Vec3 p) const {
            float tx, ty, tz;
            const std::size_t c = cells.locate(p, tx, ty, tz);
            return unpad(interpolated(c, tx, ty, tz));
        }

        // use(l, (*this)(p[l])) for l in [0, count), in order, count a multiple of
        // GridCells::kRun: the cells are found a run at a time (GridCells::locateRun), the
        // same values with fewer instructions.
        template <class Use>
        void sampleRuns(const Vec3* p, std::size_t count, Use&& use) const {
            sampleRunsPadded(p, count, [&](std::size_t l, const Lane& v) { use(l, unpad(v)); });
        }
        // The same, giving each sample padded (its Lanes floats, the padding zero).
        template <class Use>
        void sampleRunsPadded(const Vec3* p, std::size_t count, Use&& use) const {
            forEachLocatedGroup(p, count, [&](std::size_t r0, std::size_t n, const int* scaled, const float* t) {
                // Unrolled by 4, the loop's pointers step once per 4 points: the advection 1.03x
                // faster (one pinned thread, 178-183 -> 172-177 us; by 8 the same).
#pragma GCC unroll 4
                for (std::size_t l = 0; l < n; ++l) use(r0 + l, interpolatedAt(scaled + 3 * l, t + 3 * l));
            });
        }
        // Points whose cells are found together before any of them is sampled (a group of runs,
        // below): loops that sample in batches take batches of this size.
        static constexpr std::size_t kGroup = 4 * GridCells::kRun;

        // The same a run at a time: use(r, s) with s[l] the padded sample of p[r + l].
        template <class UseRun>
        void sampleRunsPaddedByRun(const Vec3* p, std::size_t count, UseRun&& use) const {
            forEachLocatedGroup(p, count, [&](std::size_t r0, std::size_t n, const int* scaled, const float* t) {
                for (std::size_t r = 0; r < n; r += GridCells::kRun) {
                    Lane s[GridCells::kRun];
                    for (std::size_t l = 0; l < GridCells::kRun; ++l) s[l] = interpolatedAt(scaled + 3 * (r + l), t + 3 * (r + l));
                    use(r0 + r, s);
                }
            });
        }

    private:
        // Groups of up to kGroup points: each group's cells are all found first, into arrays in
        // memory, then f(r0, n, scaled, t) interpolates its n points from there. The sampler
        // then reads each point's three offsets with a load and two adds where it extracted them
        // from vectors (three extracts, two adds), and its fractions with one broadcast load each
        // where it shuffled each out of a vector twice; and no point's sample waits on its cell
        // search, done a group earlier. (A cell search and samples run by run, or from memory run
        // by run, were slower: the loads then waited on stores just made.) Tracers, one pinned
        // thread, 1,000 / 50,000: advection 202-204 -> 179-181 us, transfer 138 -> 102-104
        // (docs/performance-history.md, twentieth pass); groups of 2 runs gave 191-195 and 137-138.
        template <class F>
        void forEachLocatedGroup(const Vec3* p, std::size_t count, F&& f) const {
            for (std::size_t r0 = 0; r0 < count; r0 += kGroup) {
                const std::size_t n = std::min(kGroup, count - r0);
                int scaled[3 * kGroup];
                float t[3 * kGroup];
                for (std::size_t r = 0; r < n; r += GridCells::kRun) cells.locateRun(p + r0 + r, scaled + 3 * r, t + 3 * r);
                asm("" : "+m"(scaled), "+m"(t));  // keep both in memory: the loops below load from them
                f(r0, n, scaled, t);
            }
        }
        // The sample of the point whose three offsets and fractions these are.
        Lane interpolatedAt(const int* scaled, const float* t) const {
            return interpolated(std::uint32_t(scaled[0] + scaled[1] + scaled[2]), t[0], t[1], t[2]);
        }

        // The trilinear interpolation in the cell whose first corner is point `first`.
        // Points of 4 floats (a padded Vec3): a cell's two corners along x are adjacent, 32
        // bytes, so each x-pair is one 8-float vector and the four pairs are four loads (eight
        // with one corner per load). The interpolation runs along y, then z on the pairs, 8
        // floats at a time, and last along x between the pair's halves: 9 vector operations
        // where corner by corner it takes 14 (GridCells::interpolateAt, x first, whose order
        // the wider points keep).
        Lane interpolated(std::size_t first, float tx, float ty, float tz) const {
            if constexpr (Lanes == 4) {
                using lanes8::F8;  // one x-pair: two padded points
                typedef F8 Pair __attribute__((aligned(4 * sizeof(float)), may_alias));  // see lanes8::detail::F8u
                const Lane* c = d + first;
                const Lane* cy = c + cells.sy;
                const Lane* cz = c + cells.sz;
                const Lane* cyz = cz + cells.sy;
                const F8 p00 = *reinterpret_cast<const Pair*>(c), p10 = *reinterpret_cast<const Pair*>(cy);
                const F8 p01 = *reinterpret_cast<const Pair*>(cz), p11 = *reinterpret_cast<const Pair*>(cyz);
                const F8 p0 = p00 + (p10 - p00) * ty;
                const F8 p1 = p01 + (p11 - p01) * ty;
                const F8 q = p0 + (p1 - p0) * tz;
                const Lane lo = __builtin_shufflevector(q, q, 0, 1, 2, 3), hi = __builtin_shufflevector(q, q, 4, 5, 6, 7);
                return lo + (hi - lo) * tx;
            } else {
                return cells.interpolateAt(d, first, tx, ty, tz);
            }
        }
        static T unpad(const Lane& r) {
            T out;
            std::memcpy(static_cast<void*>(&out), &r, sizeof(T));
            return out;
        }
    };

    PaddedSampler() = default;
    explicit PaddedSampler(const UniformGrid<T>& g) { assign(g); }
    // Copies the grid (reusing the buffer; in parallel, as every sampling loop that follows
    // is) and takes its constants.
    void assign(const UniformGrid<T>& g) {
        assign(g, [](const T& x) { return x; });
    }
    // The same for a grid of S, whose point x is sampled as project(x) (a T: e.g. some of x's
    // fields).
    template <class S, class Project>
    void assign(const UniformGrid<S>& g, Project&& project) {
        data_.resize(g.values().size());
        const S* src = g.data();
        Point* dst = data_.data();
        parallelFor(data_.size(), [src, dst, &project](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                const T x = project(src[i]);
                Lane l = {};
                std::memcpy(&l, static_cast<const void*>(&x), sizeof(T));
                dst[i].v = l;
            }
        }, 1024);
        view_.d = reinterpret_cast<const Lane*>(data_.data());  // Point is its Lane (standard layout)
        view_.cells = GridCells(g.shape());
    }
    bool empty() const { return data_.empty(); }
    View view() const { return view_; }
    T operator()(Vec3 p) const { return view_(p); }

private:
    std::vector<Point> data_;  // std::allocator honours the vector type's alignment (C++17)
    View view_;
};

using PaddedVec3Sampler = PaddedSampler<Vec3, 4>;

}  // namespace pyro
