// The presets browser: factory presets (read-only, from presets/) and the user's presets
// (AppDataLocation/presets), with thumbnails rendered by the viewport and cached on disk.
#pragma once

#include <QImage>
#include <QWidget>

class QListWidget;
class QListWidgetItem;

namespace pyro::editor {

class PresetsBrowser : public QWidget {
    Q_OBJECT
public:
    explicit PresetsBrowser(QWidget* parent = nullptr);

    void refresh();
    // Stores a thumbnail for the preset file in the cache and shows it.
    // Stores the preset's thumbnail; returns why not (empty on success).
    QString setThumbnail(const QString& presetPath, const QImage& image);
    bool hasThumbnail(const QString& presetPath) const;
    static QString thumbnailPath(const QString& presetPath);
    QListWidget* list() const { return list_; }

Q_SIGNALS:
    void openRequested(const QString& path);
    void saveAsUserPresetRequested();
    void refreshThumbnailRequested();

private:
    void addSection(const QString& title, const QString& dir, bool factory);
    QListWidget* list_;
};

}  // namespace pyro::editor
