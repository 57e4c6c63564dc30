// Where the editor finds and keeps its files.
#pragma once

#include <QString>

namespace pyro::editor {

// presets/ of the source tree or the install, searched relative to the executable first.
QString factoryPresetsDir();
// <AppDataLocation>/presets (created on demand).
QString userPresetsDir();
// <AppDataLocation>/recovery
QString recoveryRoot();
// <CacheLocation>/thumbnails
QString thumbnailCacheDir();
// The default file opened at start-up: presets/campfire.json when it exists.
QString defaultPresetFile();
// True for files inside the factory presets folder (read-only in the editor).
bool isFactoryPreset(const QString& path);

}  // namespace pyro::editor
