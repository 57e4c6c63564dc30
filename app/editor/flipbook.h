// Flipbook export: frames laid out left-to-right, top-to-bottom into one sprite sheet with
// alpha, the layout game engines' flipbook materials expect.
#pragma once

#include <QImage>
#include <QStringList>
#include <QSize>
#include <functional>
#include <utility>
#include <vector>

#include "pyrograph/nodes/scene.h"

namespace pyro::editor {

struct FlipbookLayout {
    int rows = 4, columns = 4;
    QSize cell{256, 256};
    int frames() const { return rows * columns; }
};

// One flipbook export: the sheet's file and the Output node's Flipbook settings
// (nodes::OutputSettings), as the Export Flipbook dialog or `pyrograph --flipbook` sets them.
struct FlipbookJob {
    QString path;  // the sheet, ".png"; six-way sheets and motion vectors go beside it
    FlipbookLayout layout;
    int framesPerCell = 2, warmup = 30;
    int loop = 0;  // cells of loop crossfade (flipbook.h, loopFrames)
    bool sixWay = false, transparent = true, motion = false, greenUp = true;

    // What the scene's Output node says, to `path`.
    static FlipbookJob fromOutput(const nodes::OutputSettings& output, const QString& path);
    // The other way: the Output node's Flipbook parameters (their ids) that hold these settings.
    std::vector<std::pair<QString, nodes::ParamValue>> outputParams() const;
    // Why it cannot be rendered (no file, a sheet side above kMaxSheetSide, a loop longer than the
    // sheet, counts out of range), or an empty string.
    QString problem() const;
    // The files it writes, in order: the sheet (six-way: "-right-top-back-alpha.png" and
    // "-left-bottom-front-emission.png" beside it, for "fire.png"), then "-motion.png".
    QStringList paths() const;
    // The simulation frames it steps: the warm-up, then framesPerCell per cell and loop frame.
    int progressTotal() const { return warmup + (layout.frames() + loop) * framesPerCell; }
};
inline constexpr int kMaxSheetSide = 16384;  // px: what QImage and PNG viewers handle comfortably

// Cell (col, row) of frame i.
inline QPoint flipbookCell(int i, const FlipbookLayout& l) { return {i % l.columns, i / l.columns}; }

// Composes frames (each scaled to the cell size if needed) into a transparent sheet of
// columns*cell.width x rows*cell.height. Frames beyond rows*columns are ignored. The cells are
// copied pixel for pixel: frames with straight (not premultiplied) alpha, as the first one's
// format says, make a straight sheet (Format_ARGB32) whose colour is kept where the alpha is low or
// 0 (six-way lightmaps, motion vectors); others a premultiplied one. A frame of another size is
// scaled first, smoothly and so through premultiplied colour: its clear pixels lose their colour
// (the export renders every cell at its size). A null frame leaves its cell clear.
QImage composeSpriteSheet(const std::vector<QImage>& frames, const FlipbookLayout& layout);

// A looping flipbook: `frames` holds the sheet's `cells` frames and the `crossfade` that follow
// them, rendered in sequence. The first `crossfade` cells become blends from what follows the
// sheet's last cell into the sheet's own first frames,
//     cell i = (1 - i/crossfade) · frames[cells + i] + (i/crossfade) · frames[i],   i < crossfade,
// so the cell after the last is frames[cells], the frame that really follows it, and by cell
// `crossfade` the sheet is its own frames again. The other cells are kept. Each result has its
// frame's format; the blend is blendFrames'. Returns `frames` unchanged when
// crossfade is 0; throws std::invalid_argument unless frames.size() == cells + crossfade and
// 0 <= crossfade <= cells.
std::vector<QImage> loopFrames(const std::vector<QImage>& frames, int cells, int crossfade);

// The blend of two images of one size, (1 - w)·a + w·b, in a's format: of premultiplied colour
// when a is premultiplied (or opaque), else channel by channel (six-way lightmaps: each channel is
// a map of its own, and the negative sheet's alpha is the emission, not a coverage).
QImage blendFrames(const QImage& a, const QImage& b, float w);

}  // namespace pyro::editor
