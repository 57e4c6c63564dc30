#include "frame_prep.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>


namespace pyro::app {

using pyro::nodes::BlendMode;

namespace {

float at(const std::vector<float>& v, std::size_t i) { return i < v.size() ? v[i] : 0.0f; }

// Maps a float to an unsigned key with the same order (IEEE-754 trick).
std::uint32_t orderedBits(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

// Blue -> cyan -> green -> yellow -> red, for the debug views.
pyro::Vec3 heatMap(float t) {
    t = std::clamp(t, 0.0f, 1.0f);
    const pyro::Vec3 stops[5] = {{0.1f, 0.2f, 1.0f}, {0.0f, 0.9f, 1.0f}, {0.1f, 1.0f, 0.2f}, {1.0f, 0.95f, 0.1f},
                                 {1.0f, 0.15f, 0.05f}};
    const float x = t * 4.0f;
    const int k = std::min(int(x), 3);
    const float f = x - float(k);
    return stops[k] * (1.0f - f) + stops[k + 1] * f;
}

void buildVelocitySlice(const FrameSnapshot& s, PreparedFrame& out) {
    const auto& g = s.velocity;
    const pyro::GridShape& sh = g.shape();
    if (g.empty() || sh.nx < 2 || sh.ny < 2 || sh.nz < 1) return;
    const int k = sh.nz / 2;
    const int stride = std::max(1, std::max(sh.nx, sh.ny) / 24);
    float maxSpeed = 0.0f;
    for (int j = 0; j < sh.ny; j += stride)
        for (int i = 0; i < sh.nx; i += stride) {
            const float sp = pyro::length(g.at(i, j, k));
            if (std::isfinite(sp)) maxSpeed = std::max(maxSpeed, sp);
        }
    out.maxSliceSpeed = maxSpeed;
    auto vertex = [&](pyro::Vec3 p, pyro::Vec3 c) {
        out.sliceLines.insert(out.sliceLines.end(), {p.x, p.y, p.z, c.x, c.y, c.z});
    };
    // Outline of the slice plane.
    const pyro::Vec3 grey{0.55f, 0.55f, 0.6f};
    const pyro::Vec3 c0 = sh.position(0, 0, k), c1 = sh.position(sh.nx - 1, 0, k);
    const pyro::Vec3 c2 = sh.position(sh.nx - 1, sh.ny - 1, k), c3 = sh.position(0, sh.ny - 1, k);
    vertex(c0, grey); vertex(c1, grey); vertex(c1, grey); vertex(c2, grey);
    vertex(c2, grey); vertex(c3, grey); vertex(c3, grey); vertex(c0, grey);
    if (!(maxSpeed > 0.0f)) return;
    const float cell = std::min(sh.spacing.x, sh.spacing.y) * float(stride);
    const float scale = 0.9f * cell / maxSpeed;  // the fastest arrow spans 90% of an arrow cell
    const pyro::Vec3 planeNormal{0, 0, 1};
    for (int j = 0; j < sh.ny; j += stride)
        for (int i = 0; i < sh.nx; i += stride) {
            const pyro::Vec3 u = g.at(i, j, k);
            const float sp = pyro::length(u);
            if (!std::isfinite(sp) || sp < 1e-4f * maxSpeed) continue;
            const pyro::Vec3 p = sh.position(i, j, k);
            const pyro::Vec3 q = p + u * scale;
            const pyro::Vec3 dir = u / sp;
            pyro::Vec3 side = pyro::cross(dir, planeNormal);
            if (pyro::length(side) < 1e-3f) side = pyro::cross(dir, pyro::Vec3{1, 0, 0});
            side = pyro::normalized(side);
            const float head = 0.3f * sp * scale;
            const pyro::Vec3 c = heatMap(sp / maxSpeed);
            vertex(p, c * 0.6f); vertex(q, c);
            vertex(q, c); vertex(q - dir * head + side * (0.5f * head), c);
            vertex(q, c); vertex(q - dir * head - side * (0.5f * head), c);
        }
}

}  // namespace

std::shared_ptr<PreparedFrame> prepareFrame(std::shared_ptr<const FrameSnapshot> snapshot, const ViewKey& view,
                                            const PrepOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    auto out = std::make_shared<PreparedFrame>();
    out->view = view;
    out->snapshot = snapshot;
    if (!snapshot) return out;
    const FrameSnapshot& s = *snapshot;
    out->layers.assign(s.layers.begin(), s.layers.begin() + std::min<std::size_t>(s.layers.size(), kMaxRenderLayers));

    const std::size_t n = s.tracerPosition.size();
    static_assert(kMaxRenderLayers <= 8, "a tracer's visible layers are the bits of a byte");

    const pyro::nodes::TracerArrays arrays{s.tracerPosition, s.tracerFuel, s.tracerFlame, s.tracerSmoke};
    // Visibility, bounds and the emission-weighted light, in one pass.
    std::vector<std::uint64_t> keys;
    keys.reserve(n);
    std::vector<std::uint8_t> visibleIn(n, 0);  // bit l: the tracer is visible in layer l
    double sumE = 0.0, sx = 0.0, sy = 0.0, sz = 0.0, sxx = 0.0;
    float nearest2 = INFINITY;  // m^2
    for (std::size_t i = 0; i < n; ++i) {
        const pyro::Vec3 p = s.tracerPosition[i];
        if (!pyro::isFinite(p)) continue;
        float emission = 0.0f;
        std::uint8_t mask = 0;
        for (std::size_t l = 0; l < out->layers.size(); ++l) {
            const auto& L = out->layers[l];
            const float v = layerStrength(L, pyro::nodes::speciesFraction(arrays, L.species, i));
            if (v >= kVisibleStrength) mask |= std::uint8_t(1u << l);
            if (L.blend == BlendMode::Additive) emission += v;
        }
        out->bounds.include(p);
        if (mask == 0) continue;
        visibleIn[i] = mask;
        if (emission > 0.0f) {
            sumE += emission;
            sx += double(emission) * p.x;
            sy += double(emission) * p.y;
            sz += double(emission) * p.z;
            sxx += double(emission) * double(pyro::lengthSquared(p));
        }
        nearest2 = std::min(nearest2, pyro::lengthSquared(p - view.eye));
        const float depth = pyro::dot(p - view.eye, view.forward);
        // Farthest first: descending depth is ascending ~bits; ties broken by index.
        keys.push_back((std::uint64_t(~orderedBits(depth)) << 32) | std::uint64_t(i));
    }
    out->culled = n - keys.size();
    out->nearestDistance = std::sqrt(nearest2);
    tbb::parallel_sort(keys.begin(), keys.end());

    const std::vector<float> keyLight = pyro::nodes::tracerKeyLight(out->layers, s.lighting, arrays, kMaxRenderLayers);
    out->selfShadowed = !keyLight.empty();

    // The sorted tracers and their sprites: each tracer's first sprite from a prefix sum of the
    // sprite counts, then both arrays filled in parallel (every element is written once).
    const std::size_t kept = keys.size();
    out->tracers.resize(kept);
    std::vector<std::uint32_t> firstSprite(kept + 1, 0);
    for (std::size_t r = 0; r < kept; ++r)
        firstSprite[r + 1] = firstSprite[r] + std::uint32_t(std::popcount(visibleIn[std::size_t(keys[r] & 0xffffffffu)]));
    out->sprites.resize(firstSprite[kept]);
    const std::uint32_t layerCount = std::uint32_t(out->layers.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, kept, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t r = range.begin(); r < range.end(); ++r) {
            const std::size_t i = std::size_t(keys[r] & 0xffffffffu);
            const pyro::Vec3 p = s.tracerPosition[i];
            const TracerInstance t{p.x, p.y, p.z, at(s.tracerFuel, i), at(s.tracerFlame, i), at(s.tracerSmoke, i),
                                   at(s.tracerTemperature, i), pyro::nodes::spriteSeed(std::uint32_t(i))};
            out->tracers[r] = t;
            const float light = keyLight.empty() ? 1.0f : keyLight[i];
            SpriteInstance* sprite = out->sprites.data() + firstSprite[r];
            for (std::uint32_t l = 0; l < layerCount; ++l)
                if (visibleIn[i] >> l & 1u) *sprite++ = {t, l, light};
        }
    });

    if (sumE > 0.0) {
        const pyro::Vec3 c{float(sx / sumE), float(sy / sumE), float(sz / sumE)};
        out->lightPosition = c;
        const double meanSq = sxx / sumE - double(pyro::lengthSquared(c));
        out->flameSpread = float(std::sqrt(std::max(0.0, meanSq)));
        // Saturating: a few dozen fully bright sprites already light the scene noticeably.
        out->lightStrength = float(1.0 - std::exp(-sumE / 64.0));
    }

    for (const auto& b : s.bodies) {
        pyro::Box bb;
        bb.include(b.position);
        bb.inflate(b.radius);
        out->bounds.include(bb);
    }
    for (const auto& p : s.vortonPosition)
        if (pyro::isFinite(p)) out->bounds.include(p);
    if (options.vortons) {
        const std::size_t nv = s.vortonPosition.size();
        out->vortonPoints.reserve(nv * 4);
        for (std::size_t i = 0; i < nv; ++i) {
            const pyro::Vec3 p = s.vortonPosition[i];
            const float w = i < s.vortonVorticity.size() ? pyro::length(s.vortonVorticity[i]) : 0.0f;
            if (!pyro::isFinite(p) || !std::isfinite(w)) continue;
            out->vortonPoints.insert(out->vortonPoints.end(), {p.x, p.y, p.z, w});
            out->maxVorticity = std::max(out->maxVorticity, w);
        }
    }
    if (options.velocitySlice) buildVelocitySlice(s, *out);
    out->prepMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

// ---- FramePreparer ----------------------------------------------------------------------

FramePreparer::FramePreparer(std::function<void()> onReady) : onReady_(std::move(onReady)) {
    thread_ = std::thread([this] { run(); });
}

FramePreparer::~FramePreparer() {
    {
        std::lock_guard lk(m_);
        quit_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void FramePreparer::request(std::shared_ptr<const FrameSnapshot> snapshot, const ViewKey& view,
                            const PrepOptions& options) {
    {
        std::lock_guard lk(m_);
        reqSnapshot_ = std::move(snapshot);
        reqView_ = view;
        reqOptions_ = options;
        hasRequest_ = true;
    }
    wake_.notify_all();
}

std::shared_ptr<const PreparedFrame> FramePreparer::take() {
    std::lock_guard lk(m_);
    return std::exchange(done_, nullptr);
}

bool FramePreparer::busy() const {
    std::lock_guard lk(m_);
    return working_ || hasRequest_;
}

void FramePreparer::run() {
    for (;;) {
        std::shared_ptr<const FrameSnapshot> snap;
        ViewKey view;
        PrepOptions options;
        {
            std::unique_lock lk(m_);
            wake_.wait(lk, [&] { return quit_ || hasRequest_; });
            if (quit_) return;
            snap = std::move(reqSnapshot_);
            reqSnapshot_.reset();
            view = reqView_;
            options = reqOptions_;
            hasRequest_ = false;
            working_ = true;
        }
        std::shared_ptr<const PreparedFrame> result;
        try {
            result = prepareFrame(std::move(snap), view, options);
        } catch (const std::exception&) {
            result.reset();  // out of memory: keep drawing the previous frame
        }
        {
            std::lock_guard lk(m_);
            if (result) done_ = std::move(result);
            working_ = false;
        }
        if (onReady_) onReady_();
    }
}

}  // namespace pyro::app
