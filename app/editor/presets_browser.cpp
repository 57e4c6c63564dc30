#include "presets_browser.h"

#include <QCryptographicHash>
#include <QDir>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QImage>
#include <QImageReader>
#include <QListWidget>
#include <QPainter>
#include <QPixmap>
#include <QPushButton>
#include <QVBoxLayout>

#include "app_paths.h"

namespace pyro::editor {

namespace {
constexpr int kPathRole = Qt::UserRole + 1;
const QSize kThumb(96, 96);

QIcon placeholderIcon(const QString& name) {
    QImage img(kThumb, QImage::Format_ARGB32_Premultiplied);
    img.fill(QColor(0x26, 0x27, 0x2c));
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(QColor(0x70, 0x70, 0x78));
    QFont f = p.font();
    f.setPixelSize(34);
    f.setBold(true);
    p.setFont(f);
    p.drawText(img.rect(), Qt::AlignCenter, name.left(1).toUpper());
    f.setPixelSize(10);
    f.setBold(false);
    p.setFont(f);
    p.drawText(img.rect().adjusted(0, 0, 0, -6), Qt::AlignBottom | Qt::AlignHCenter, QObject::tr("no preview yet"));
    return QIcon(QPixmap::fromImage(img));
}
}  // namespace

PresetsBrowser::PresetsBrowser(QWidget* parent) : QWidget(parent) {
    setObjectName("presetsBrowser");
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(2, 2, 2, 2);
    list_ = new QListWidget(this);
    list_->setViewMode(QListView::IconMode);
    list_->setIconSize(kThumb);
    list_->setGridSize(QSize(kThumb.width() + 24, kThumb.height() + 34));
    list_->setResizeMode(QListView::Adjust);
    list_->setMovement(QListView::Static);
    list_->setWordWrap(true);
    lay->addWidget(list_, 1);
    auto* row = new QHBoxLayout;
    auto* save = new QPushButton(tr("Save as user preset…"), this);
    auto* thumb = new QPushButton(tr("Update thumbnail"), this);
    thumb->setToolTip(tr("Use the viewport's current frame as the thumbnail of the open preset"));
    auto* reload = new QPushButton(tr("Refresh"), this);
    row->addWidget(save);
    row->addWidget(thumb);
    row->addWidget(reload);
    lay->addLayout(row);
    connect(save, &QPushButton::clicked, this, &PresetsBrowser::saveAsUserPresetRequested);
    connect(thumb, &QPushButton::clicked, this, &PresetsBrowser::refreshThumbnailRequested);
    connect(reload, &QPushButton::clicked, this, &PresetsBrowser::refresh);
    connect(list_, &QListWidget::itemActivated, this, [this](QListWidgetItem* it) {
        const QString p = it->data(kPathRole).toString();
        if (!p.isEmpty()) Q_EMIT openRequested(p);
    });
    refresh();
}

QString PresetsBrowser::thumbnailPath(const QString& presetPath) {
    // Keyed by the file's path and modification time, so an edited preset gets a new one.
    const QFileInfo fi(presetPath);
    const QByteArray key = (fi.absoluteFilePath() + "|" + QString::number(fi.lastModified().toSecsSinceEpoch())).toUtf8();
    const QString hash = QString::fromLatin1(QCryptographicHash::hash(key, QCryptographicHash::Sha1).toHex().left(16));
    // The name keeps at most 64 characters: with the hash and ".png" a long preset name would
    // pass the file system's 255 bytes.
    return thumbnailCacheDir() + "/" + fi.completeBaseName().left(64) + "-" + hash + ".png";
}

bool PresetsBrowser::hasThumbnail(const QString& presetPath) const {
    const QString file = thumbnailPath(presetPath);
    return QFileInfo(file).isFile() && QImageReader(file).canRead();  // a damaged one is none
}

QString PresetsBrowser::setThumbnail(const QString& presetPath, const QImage& image) {
    if (image.isNull() || presetPath.isEmpty()) return tr("no picture");
    const QString file = thumbnailPath(presetPath);
    if (QFileInfo(file).isDir() && !QDir(file).removeRecursively())
        return tr("a folder is in the way at %1").arg(QDir::toNativeSeparators(file));
    if (!image.scaled(kThumb * 2, Qt::KeepAspectRatio, Qt::SmoothTransformation).save(file))
        return tr("cannot write %1").arg(QDir::toNativeSeparators(file));
    refresh();
    return {};
}

void PresetsBrowser::addSection(const QString& title, const QString& dir, bool factory) {
    auto* header = new QListWidgetItem(title, list_);
    header->setFlags(Qt::NoItemFlags);
    QFont f = header->font();
    f.setBold(true);
    header->setFont(f);
    const QFileInfoList files = QDir(dir).entryInfoList({"*.json"}, QDir::Files, QDir::Name);
    for (const QFileInfo& fi : files) {
        auto* it = new QListWidgetItem(fi.completeBaseName(), list_);
        it->setData(kPathRole, fi.absoluteFilePath());
        const QString thumb = thumbnailPath(fi.absoluteFilePath());
        // A thumbnail that does not load (damaged, not a file) shows as the placeholder.
        const QImage picture = QFileInfo(thumb).isFile() ? QImage(thumb) : QImage();
        it->setIcon(picture.isNull() ? placeholderIcon(fi.completeBaseName()) : QIcon(QPixmap::fromImage(picture)));
        it->setToolTip(QStringLiteral("%1\n%2").arg(fi.absoluteFilePath(),
                                                   factory ? tr("Factory preset (read-only: Save As makes a copy)")
                                                           : tr("User preset")));
    }
    if (files.isEmpty()) {
        auto* none = new QListWidgetItem(tr("(none)"), list_);
        none->setFlags(Qt::NoItemFlags);
    }
}

void PresetsBrowser::refresh() {
    list_->clear();
    addSection(tr("Factory"), factoryPresetsDir(), true);
    addSection(tr("User"), userPresetsDir(), false);
}

}  // namespace pyro::editor
