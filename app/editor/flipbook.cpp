#include "flipbook.h"

#include <QObject>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace pyro::editor {

FlipbookJob FlipbookJob::fromOutput(const nodes::OutputSettings& o, const QString& path) {
    FlipbookJob job;
    job.path = path;
    job.layout = FlipbookLayout{o.flipbookRows, o.flipbookColumns, QSize(o.flipbookCellSize, o.flipbookCellSize)};
    job.framesPerCell = o.flipbookFramesPerCell;
    job.warmup = o.flipbookWarmup;
    job.loop = o.flipbookLoop;
    job.sixWay = o.flipbookSixWay;
    job.transparent = o.flipbookTransparent;
    job.motion = o.flipbookMotion;
    job.greenUp = o.flipbookMotionGreenUp;
    return job;
}

std::vector<std::pair<QString, nodes::ParamValue>> FlipbookJob::outputParams() const {
    auto count = [](int v) { return nodes::ParamValue(static_cast<long long>(v)); };
    return {{"flipbook_rows", count(layout.rows)},
            {"flipbook_columns", count(layout.columns)},
            {"flipbook_cell_size", count(layout.cell.width())},
            {"flipbook_frames_per_cell", count(framesPerCell)},
            {"flipbook_warmup", count(warmup)},
            {"flipbook_loop", count(loop)},
            {"flipbook_lighting", nodes::ParamValue(std::string(sixWay ? "six_way" : "previewed"))},
            {"flipbook_transparent", nodes::ParamValue(transparent)},
            {"flipbook_motion", nodes::ParamValue(motion)},
            {"flipbook_motion_green", nodes::ParamValue(std::string(greenUp ? "up" : "down"))}};
}

QString FlipbookJob::problem() const {
    const QString p = path.trimmed();
    if (p.isEmpty()) return QObject::tr("Choose a file for the sprite sheet.");
    if (!p.endsWith(QLatin1String(".png"), Qt::CaseInsensitive)) return QObject::tr("The sprite sheet is a PNG: name it NAME.png.");
    if (layout.rows < 1 || layout.columns < 1 || layout.cell.width() < 1 || layout.cell.height() < 1 || framesPerCell < 1 ||
        warmup < 0 || loop < 0)
        return QObject::tr("A flipbook needs at least one cell of one pixel, and one frame per cell.");
    const qint64 width = qint64(layout.columns) * layout.cell.width(), height = qint64(layout.rows) * layout.cell.height();
    if (width > kMaxSheetSide || height > kMaxSheetSide)
        return QObject::tr("A sheet of %1 × %2 px is too large; keep each side within %3 px (fewer cells or smaller cells).")
            .arg(width)
            .arg(height)
            .arg(kMaxSheetSide);
    if (loop > layout.frames())
        return QObject::tr("A loop crossfade of %1 cells is longer than the sheet's %2 cells; make it %2 or fewer.")
            .arg(loop)
            .arg(layout.frames());
    return {};
}

QStringList FlipbookJob::paths() const {
    const QString p = path.trimmed();
    const QString stem = p.left(p.size() - 4);
    QStringList out = sixWay ? QStringList{stem + "-right-top-back-alpha.png", stem + "-left-bottom-front-emission.png"}
                             : QStringList{p};
    if (motion) out << stem + "-motion.png";
    return out;
}

QImage composeSpriteSheet(const std::vector<QImage>& frames, const FlipbookLayout& l) {
    const bool straight = !frames.empty() && !frames.front().isNull() && frames.front().hasAlphaChannel() &&
                          !frames.front().pixelFormat().premultiplied();
    const QImage::Format format = straight ? QImage::Format_ARGB32 : QImage::Format_ARGB32_Premultiplied;
    QImage sheet(l.columns * l.cell.width(), l.rows * l.cell.height(), format);
    if (sheet.isNull()) return sheet;
    sheet.fill(Qt::transparent);
    const int n = std::min<int>(int(frames.size()), l.frames());
    for (int i = 0; i < n; ++i) {
        if (frames[i].isNull()) continue;  // a frame that failed: its cell stays clear
        QImage f = frames[i].convertToFormat(format);
        if (f.size() != l.cell) f = f.scaled(l.cell, Qt::IgnoreAspectRatio, Qt::SmoothTransformation).convertToFormat(format);
        if (f.isNull() || f.size() != l.cell) continue;
        const QPoint c = flipbookCell(i, l);
        const int x0 = c.x() * l.cell.width(), y0 = c.y() * l.cell.height();
        for (int y = 0; y < l.cell.height(); ++y)
            std::memcpy(sheet.scanLine(y0 + y) + std::size_t(x0) * 4, f.constScanLine(y), std::size_t(l.cell.width()) * 4);
    }
    return sheet;
}

QImage blendFrames(const QImage& a, const QImage& b, float w) {
    if (a.size() != b.size()) throw std::invalid_argument("blendFrames: the two frames differ in size");
    const float t = std::clamp(std::isfinite(w) ? w : 0.0f, 0.0f, 1.0f);
    // Premultiplied frames blend premultiplied colour; straight ones (six-way lightmaps, whose
    // channels are separate maps) blend each channel on its own.
    const bool straight = a.hasAlphaChannel() && !a.pixelFormat().premultiplied();
    const QImage::Format work = straight ? QImage::Format_RGBA8888 : QImage::Format_RGBA8888_Premultiplied;
    QImage pa = a.convertToFormat(work);
    const QImage pb = b.convertToFormat(work);
    for (int y = 0; y < pa.height(); ++y) {
        uchar* out = pa.scanLine(y);
        const uchar* in = pb.constScanLine(y);
        for (int x = 0; x < 4 * pa.width(); ++x)
            out[x] = uchar(std::lround((1.0f - t) * float(out[x]) + t * float(in[x])));
    }
    return pa.convertToFormat(a.format());
}

std::vector<QImage> loopFrames(const std::vector<QImage>& frames, int cells, int crossfade) {
    if (crossfade < 0 || crossfade > cells || frames.size() != std::size_t(cells) + std::size_t(crossfade))
        throw std::invalid_argument("loopFrames: needs the sheet's cells and the crossfade's frames after them, "
                                    "a crossfade no longer than the sheet");
    std::vector<QImage> out(frames.begin(), frames.begin() + cells);
    for (int i = 0; i < crossfade; ++i)
        out[std::size_t(i)] = blendFrames(frames[std::size_t(cells + i)], frames[std::size_t(i)], float(i) / float(crossfade));
    return out;
}

}  // namespace pyro::editor
