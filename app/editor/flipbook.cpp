#include "flipbook.h"

#include <QPainter>

namespace pyro::editor {

QImage composeSpriteSheet(const std::vector<QImage>& frames, const FlipbookLayout& l) {
    QImage sheet(l.columns * l.cell.width(), l.rows * l.cell.height(), QImage::Format_ARGB32_Premultiplied);
    sheet.fill(Qt::transparent);
    QPainter p(&sheet);
    p.setCompositionMode(QPainter::CompositionMode_Source);  // keep each frame's alpha as is
    const int n = std::min<int>(int(frames.size()), l.frames());
    for (int i = 0; i < n; ++i) {
        QImage f = frames[i];
        if (f.size() != l.cell) f = f.scaled(l.cell, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
        const QPoint c = flipbookCell(i, l);
        p.drawImage(QPoint(c.x() * l.cell.width(), c.y() * l.cell.height()), f);
    }
    p.end();
    return sheet;
}

}  // namespace pyro::editor
