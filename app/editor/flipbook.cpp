#include "flipbook.h"

#include <cstring>


namespace pyro::editor {

QImage composeSpriteSheet(const std::vector<QImage>& frames, const FlipbookLayout& l) {
    const bool straight = !frames.empty() && !frames.front().isNull() && frames.front().hasAlphaChannel() &&
                          !frames.front().pixelFormat().premultiplied();
    const QImage::Format format = straight ? QImage::Format_ARGB32 : QImage::Format_ARGB32_Premultiplied;
    QImage sheet(l.columns * l.cell.width(), l.rows * l.cell.height(), format);
    if (sheet.isNull()) return sheet;
    sheet.fill(Qt::transparent);
    const int n = std::min<int>(int(frames.size()), l.frames());
    for (int i = 0; i < n; ++i) {
        QImage f = frames[i].convertToFormat(format);
        if (f.size() != l.cell) f = f.scaled(l.cell, Qt::IgnoreAspectRatio, Qt::SmoothTransformation).convertToFormat(format);
        const QPoint c = flipbookCell(i, l);
        const int x0 = c.x() * l.cell.width(), y0 = c.y() * l.cell.height();
        for (int y = 0; y < l.cell.height(); ++y)
            std::memcpy(sheet.scanLine(y0 + y) + std::size_t(x0) * 4, f.constScanLine(y), std::size_t(l.cell.width()) * 4);
    }
    return sheet;
}

}  // namespace pyro::editor
