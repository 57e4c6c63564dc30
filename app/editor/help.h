// The Help menu's windows: the user guide (docs/user-guide.md, rendered), the keyboard
// shortcuts (listed from the window's own actions, so the list cannot fall behind them) and
// About (the version and the libraries this build uses).
#pragma once

#include <QList>
#include <QString>

class QAction;
class QWidget;

namespace pyro::editor {

// Where the user guide is read from (the source tree's docs/, or PYROGRAPH_DOCS when set).
QString userGuidePath();
// A dialog ("helpUserGuide") showing the user guide with its pictures, or saying where it was
// looked for when it is missing. Modal; returns when closed.
void showUserGuide(QWidget* parent);

// HTML table of every action that has a shortcut: its menu text without the '&' and each of
// its shortcuts in the platform's notation, in the order given.
QString shortcutsHtml(const QList<QAction*>& actions);
void showShortcuts(QWidget* parent, const QList<QAction*>& actions);  // dialog "helpShortcuts"

// Version, build and library versions (Qt, oneTBB, OpenVDB when baked in, nlohmann-json).
QString aboutText();
void showAbout(QWidget* parent);  // dialog "helpAbout"

}  // namespace pyro::editor
