#include "app_paths.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QStandardPaths>

namespace pyro::editor {

QString factoryPresetsDir() {
    static const QString dir = [] {
        const QString exe = QCoreApplication::applicationDirPath();
        const QStringList candidates = {
            qEnvironmentVariable("PYROGRAPH_PRESETS"),
            exe + "/presets",
            exe + "/../share/pyrograph/presets",
            exe + "/../../../presets",  // build/app/editor/pyrograph -> source/presets
            exe + "/../../presets",
            QStringLiteral(PYROGRAPH_SOURCE_PRESETS),
        };
        for (const QString& c : candidates)
            if (!c.isEmpty() && QFileInfo::exists(c + "/campfire.json")) return QDir(c).canonicalPath();
        for (const QString& c : candidates)
            if (!c.isEmpty() && QFileInfo(c).isDir()) return QDir(c).canonicalPath();
        return QString(PYROGRAPH_SOURCE_PRESETS);
    }();
    return dir;
}

QString userPresetsDir() {
    const QString d = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/presets";
    QDir().mkpath(d);
    return d;
}

QString recoveryRoot() {
    const QString d = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/recovery";
    QDir().mkpath(d);
    return d;
}

QString thumbnailCacheDir() {
    const QString d = QStandardPaths::writableLocation(QStandardPaths::CacheLocation) + "/thumbnails";
    QDir().mkpath(d);
    return d;
}

QString defaultPresetFile() {
    const QString f = factoryPresetsDir() + "/campfire.json";
    return QFileInfo::exists(f) ? f : QString();
}

bool isFactoryPreset(const QString& path) {
    if (path.isEmpty()) return false;
    const QString dir = QFileInfo(factoryPresetsDir()).canonicalFilePath();
    const QString file = QFileInfo(path).canonicalFilePath();
    return !dir.isEmpty() && !file.isEmpty() && file.startsWith(dir + "/");
}

}  // namespace pyro::editor
