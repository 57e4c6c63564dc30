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
// columns*cell.width x rows*cell.height. Frames beyond rows*columns are ignored.
QImage composeSpriteSheet(const std::vector<QImage>& frames, const FlipbookLayout& layout);

}  // namespace pyro::editor
