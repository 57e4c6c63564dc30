#include "six_way.h"

#include <algorithm>
#include <cmath>

namespace pyro::editor {

using pyro::nodes::BlendMode;

std::array<pyro::Vec3, 6> sixWayLightDirections(pyro::Vec3 right, pyro::Vec3 up, pyro::Vec3 forward) {
    // Behind the smoke is further along the view: the light there shines back towards the camera.
    return {right, up, forward, -right, -up, -forward};
}

std::shared_ptr<app::FrameSnapshot> lightChannelSnapshot(const app::FrameSnapshot& s, pyro::Vec3 toLight) {
    auto out = std::make_shared<app::FrameSnapshot>(s);
    out->layers.clear();
    for (pyro::nodes::RenderLayer layer : s.layers) {
        if (layer.blend != BlendMode::Alpha) continue;
        layer.colorMode = pyro::nodes::ColorMode::Constant;
        layer.color = {1.0f, 1.0f, 1.0f};
        out->layers.push_back(layer);
    }
    out->lighting.keyDirection = toLight;
    out->lighting.ambient = 0.0f;
    out->lighting.keyColor = {1.0f, 1.0f, 1.0f};  // the game colours the light itself
    return out;
}

std::shared_ptr<app::FrameSnapshot> emissionSnapshot(const app::FrameSnapshot& s) {
    auto out = std::make_shared<app::FrameSnapshot>(s);
    for (pyro::nodes::RenderLayer& layer : out->layers)
        if (layer.blend == BlendMode::Alpha) {
            layer.colorMode = pyro::nodes::ColorMode::Constant;
            layer.color = {0.0f, 0.0f, 0.0f};
        }
    return out;
}

SixWayCell packSixWay(const std::array<QImage, 6>& lit, const QImage& emission) {
    const QSize size = emission.size();
    SixWayCell cell{QImage(size, QImage::Format_ARGB32), QImage(size, QImage::Format_ARGB32)};
    std::array<QImage, 6> images;
    for (std::size_t k = 0; k < 6; ++k) images[k] = lit[k].convertToFormat(QImage::Format_RGBA8888_Premultiplied);
    const QImage glow = emission.convertToFormat(QImage::Format_RGBA8888_Premultiplied);
    for (int y = 0; y < size.height(); ++y) {
        std::array<const uchar*, 6> rows;
        for (std::size_t k = 0; k < 6; ++k) rows[k] = images[k].size() == size ? images[k].constScanLine(y) : nullptr;
        const uchar* g = glow.constScanLine(y);
        auto* pos = reinterpret_cast<QRgb*>(cell.positive.scanLine(y));
        auto* neg = reinterpret_cast<QRgb*>(cell.negative.scanLine(y));
        for (int x = 0; x < size.width(); ++x) {
            // The light channels are grey: their red is the light, premultiplied by the opacity,
            // which is the same in every channel's render (the light does not change it).
            const int alpha = rows[0] ? rows[0][4 * x + 3] : 0;
            int light[6];
            for (std::size_t k = 0; k < 6; ++k) {
                const int premultiplied = rows[k] ? rows[k][4 * x] : 0;
                light[k] = alpha > 0 ? std::clamp((premultiplied * 255 + alpha / 2) / alpha, 0, 255) : 0;
            }
            const int glowLevel = std::max({g[4 * x], g[4 * x + 1], g[4 * x + 2]});
            pos[x] = qRgba(light[0], light[1], light[2], alpha);
            neg[x] = qRgba(light[3], light[4], light[5], glowLevel);
        }
    }
    return cell;
}

}  // namespace pyro::editor
