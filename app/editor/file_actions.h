// File operations that talk to the user through dialogs (kept out of MainWindow so the GUI
// tests can drive them without an OpenGL viewport).
#pragma once

#include <QString>

class QWidget;

namespace pyro::editor {

class Document;

// Loads `path` into the document. A bad file shows a QMessageBox with the PresetError text
// (file, JSON path, problem) and leaves the current graph as it was. Returns success.
bool openFileReportingErrors(Document& doc, const QString& path, QWidget* parent);
// Saves atomically; on failure shows the error and keeps the document dirty.
bool saveFileReportingErrors(Document& doc, const QString& path, QWidget* parent);

}  // namespace pyro::editor
