#include "motion_vectors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "frame_prep.h"
#include "pyrograph/core/parallel.h"
#include "pyrograph/nodes/render.h"

namespace pyro::editor {

namespace {

// One sprite as it lands on the cell: centre and radius (pixels), peak weight, motion (cells).
struct Splat {
    float x = 0, y = 0, radius = 0, weight = 0, dx = 0, dy = 0;
};

constexpr int kBandRows = 8;  // rows a task fills; each band reads the splats that touch it, in order

// floor(v) (or ceil) as an int within [lo, hi]: clamped as a float first, so that a sprite far
// off the cell or of a huge radius converts without overflow.
int floorWithin(float v, int lo, int hi) { return int(std::clamp(std::floor(v), float(lo), float(hi))); }
int ceilWithin(float v, int lo, int hi) { return int(std::clamp(std::ceil(v), float(lo), float(hi))); }

}  // namespace

MotionField motionField(const app::FrameSnapshot& s, const CellProjection& project, pyro::Vec3 cameraRight, QSize cell,
                        float intervalSeconds) {
    MotionField f;
    f.size = cell.isValid() ? cell : QSize();
    const std::size_t pixels = std::size_t(std::max(0, f.size.width())) * std::size_t(std::max(0, f.size.height()));
    f.dx.assign(pixels, 0.0f);
    f.dy.assign(pixels, 0.0f);
    f.coverage.assign(pixels, 0.0f);
    if (pixels == 0 || !project) return f;
    const float w = float(f.size.width()), h = float(f.size.height());
    const float interval = std::isfinite(intervalSeconds) ? intervalSeconds : 0.0f;

    const nodes::TracerArrays tracers{s.tracerPosition, s.tracerFuel, s.tracerFlame, s.tracerSmoke};
    const std::size_t layerCount = std::min<std::size_t>(s.layers.size(), app::kMaxRenderLayers);
    std::vector<Splat> splats;
    for (std::size_t i = 0; i < s.tracerPosition.size(); ++i) {
        const pyro::Vec3 x = s.tracerPosition[i];
        if (!pyro::isFinite(x)) continue;
        const QPointF at = project(x);
        if (!std::isfinite(at.x()) || !std::isfinite(at.y())) continue;  // behind the camera
        const pyro::Vec3 v = i < s.tracerVelocity.size() && pyro::isFinite(s.tracerVelocity[i]) ? s.tracerVelocity[i]
                                                                                              : pyro::Vec3{};
        const QPointF moved = project(x + v * interval);
        const bool moves = std::isfinite(moved.x()) && std::isfinite(moved.y());
        const float seed = nodes::spriteSeed(std::uint32_t(i));
        for (std::size_t k = 0; k < layerCount; ++k) {
            const nodes::RenderLayer& layer = s.layers[k];
            const float strength = nodes::layerStrength(layer, nodes::speciesFraction(tracers, layer.species, i));
            if (!(strength >= nodes::kVisibleStrength)) continue;
            const float size = nodes::spriteSize(layer, seed);
            const QPointF rim = project(x + cameraRight * (0.5f * size));
            const float radius = float(std::hypot(rim.x() - at.x(), rim.y() - at.y()));
            if (!(radius > 0.0f) || !std::isfinite(radius)) continue;
            Splat sp;
            sp.x = float(at.x());
            sp.y = float(at.y());
            sp.radius = radius;
            sp.weight = std::min(strength, 1.0f);
            if (moves) {
                sp.dx = float(moved.x() - at.x()) / w;
                sp.dy = -float(moved.y() - at.y()) / h;  // up
            }
            if (sp.x + radius < 0.0f || sp.x - radius > w || sp.y + radius < 0.0f || sp.y - radius > h) continue;
            splats.push_back(sp);
        }
    }

    // Each band of rows lists the splats over it, in splat order, then fills its rows alone: the
    // sums run in one fixed order whatever the threads.
    const int bands = (f.size.height() + kBandRows - 1) / kBandRows;
    std::vector<std::vector<std::uint32_t>> inBand(static_cast<std::size_t>(bands));
    for (std::size_t k = 0; k < splats.size(); ++k) {
        const Splat& sp = splats[k];
        const int first = floorWithin(sp.y - sp.radius, 0, f.size.height() - 1) / kBandRows;
        const int last = floorWithin(sp.y + sp.radius, 0, f.size.height() - 1) / kBandRows;
        for (int b = first; b <= last; ++b) inBand[std::size_t(b)].push_back(std::uint32_t(k));
    }
    const int width = f.size.width(), height = f.size.height();
    pyro::parallelFor(
        std::size_t(bands),
        [&](std::size_t b0, std::size_t b1) {
            std::vector<float> sumW, transmit;
            for (std::size_t b = b0; b < b1; ++b) {
                const int row0 = int(b) * kBandRows, row1 = std::min(height, row0 + kBandRows);
                const std::size_t n = std::size_t(row1 - row0) * std::size_t(width);
                sumW.assign(n, 0.0f);
                transmit.assign(n, 1.0f);
                float* dx = f.dx.data() + std::size_t(row0) * std::size_t(width);
                float* dy = f.dy.data() + std::size_t(row0) * std::size_t(width);
                for (const std::uint32_t k : inBand[b]) {
                    const Splat& sp = splats[k];
                    const int y0 = floorWithin(sp.y - sp.radius, row0, row1 - 1);
                    const int y1 = ceilWithin(sp.y + sp.radius, row0, row1 - 1);
                    const int x0 = floorWithin(sp.x - sp.radius, 0, width - 1);
                    const int x1 = ceilWithin(sp.x + sp.radius, 0, width - 1);
                    const float inv = 1.0f / (sp.radius * sp.radius);
                    for (int y = y0; y <= y1; ++y) {
                        const float ry = (float(y) + 0.5f - sp.y);
                        for (int x = x0; x <= x1; ++x) {
                            const float rx = (float(x) + 0.5f - sp.x);
                            const float r2 = (rx * rx + ry * ry) * inv;
                            if (r2 >= 1.0f) continue;
                            const float m = (1.0f - r2) * (1.0f - r2);
                            const float a = sp.weight * m;
                            const std::size_t p = std::size_t(y - row0) * std::size_t(width) + std::size_t(x);
                            sumW[p] += a;
                            dx[p] += a * sp.dx;
                            dy[p] += a * sp.dy;
                            transmit[p] *= 1.0f - a;
                        }
                    }
                }
                float* cover = f.coverage.data() + std::size_t(row0) * std::size_t(width);
                for (std::size_t p = 0; p < n; ++p) {
                    if (sumW[p] > 0.0f) {
                        dx[p] /= sumW[p];
                        dy[p] /= sumW[p];
                    }
                    cover[p] = std::clamp(1.0f - transmit[p], 0.0f, 1.0f);
                }
            }
        },
        1);
    return f;
}

float motionScale(const std::vector<MotionField>& fields) {
    std::vector<float> moves;
    for (const MotionField& f : fields)
        for (std::size_t p = 0; p < f.coverage.size(); ++p)
            if (f.coverage[p] >= 1.0f / 255.0f) moves.push_back(std::max(std::fabs(f.dx[p]), std::fabs(f.dy[p])));
    if (moves.empty()) return 0.0f;
    // The kMotionScalePercentile-th percentile (nearest rank): a few pixels of a fast spark
    // saturate rather than squeeze the rest of the motion into a few levels around 0.5.
    const auto nearest = std::size_t(std::ceil(kMotionScalePercentile / 100.0 * double(moves.size())));
    const std::size_t rank = std::clamp<std::size_t>(nearest, 1, moves.size()) - 1;
    std::nth_element(moves.begin(), moves.begin() + std::ptrdiff_t(rank), moves.end());
    return moves[rank];
}

MotionField blendMotion(const MotionField& a, const MotionField& b, float w) {
    if (a.size != b.size || a.coverage.size() != b.coverage.size() || a.dx.size() != a.coverage.size() ||
        b.dx.size() != b.coverage.size() || a.dy.size() != a.coverage.size() || b.dy.size() != b.coverage.size())
        throw std::invalid_argument("blendMotion: the two fields differ in size");
    const float t = std::clamp(std::isfinite(w) ? w : 0.0f, 0.0f, 1.0f);
    MotionField f = a;
    for (std::size_t p = 0; p < f.coverage.size(); ++p) {
        const float wa = (1.0f - t) * a.coverage[p], wb = t * b.coverage[p];
        f.coverage[p] = wa + wb;
        if (wa + wb > 0.0f) {
            f.dx[p] = (wa * a.dx[p] + wb * b.dx[p]) / (wa + wb);
            f.dy[p] = (wa * a.dy[p] + wb * b.dy[p]) / (wa + wb);
        }
    }
    return f;
}

QImage encodeMotion(const MotionField& f, float scale, GreenAxis green) {
    QImage img(f.size, QImage::Format_RGBA8888);
    if (img.isNull()) return img;
    const float inv = scale > 0.0f && std::isfinite(scale) ? 1.0f / scale : 0.0f;
    const float sign = green == GreenAxis::Up ? 1.0f : -1.0f;
    auto byte = [](float v) { return uchar(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    for (int y = 0; y < f.size.height(); ++y) {
        uchar* row = img.scanLine(y);
        for (int x = 0; x < f.size.width(); ++x) {
            const std::size_t p = std::size_t(y) * std::size_t(f.size.width()) + std::size_t(x);
            row[4 * x + 0] = byte(0.5f + 0.5f * f.dx[p] * inv);
            row[4 * x + 1] = byte(0.5f + 0.5f * sign * f.dy[p] * inv);
            row[4 * x + 2] = 0;
            row[4 * x + 3] = byte(f.coverage[p]);
        }
    }
    return img;
}

}  // namespace pyro::editor
