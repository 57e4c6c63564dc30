// Flipbook export: frames laid out left-to-right, top-to-bottom into one sprite sheet with
// alpha, the layout game engines' flipbook materials expect.
#pragma once

#include <QImage>
#include <QSize>
#include <functional>
#include <vector>

namespace pyro::editor {

struct FlipbookLayout {
    int rows = 4, columns = 4;
    QSize cell{256, 256};
    int frames() const { return rows * columns; }
};

// Cell (col, row) of frame i.
inline QPoint flipbookCell(int i, const FlipbookLayout& l) { return {i % l.columns, i / l.columns}; }

// Composes frames (each scaled to the cell size if needed) into a transparent sheet of
// columns*cell.width x rows*cell.height. Frames beyond rows*columns are ignored. The cells are
// copied pixel for pixel: frames with straight (not premultiplied) alpha, as the first one's
// format says, make a straight sheet (Format_ARGB32) whose colour is kept where the alpha is low or
// 0 (six-way lightmaps, motion vectors); others a premultiplied one.
QImage composeSpriteSheet(const std::vector<QImage>& frames, const FlipbookLayout& layout);

}  // namespace pyro::editor
