#include "file_actions.h"

#include <QMessageBox>

#include "document.h"

namespace pyro::editor {

bool openFileReportingErrors(Document& doc, const QString& path, QWidget* parent) {
    QString error;
    if (doc.load(path, &error)) return true;
    QMessageBox box(QMessageBox::Warning, QObject::tr("Cannot open preset"),
                    QObject::tr("The file could not be opened. Your current graph is unchanged."),
                    QMessageBox::Ok, parent);
    box.setObjectName("openErrorBox");
    box.setInformativeText(error);
    box.exec();
    return false;
}

bool saveFileReportingErrors(Document& doc, const QString& path, QWidget* parent) {
    QString error;
    if (doc.save(path, &error)) return true;
    QMessageBox box(QMessageBox::Critical, QObject::tr("Cannot save"),
                    QObject::tr("The file was not saved. The previous version on disk is intact."),
                    QMessageBox::Ok, parent);
    box.setObjectName("saveErrorBox");
    box.setInformativeText(error);
    box.exec();
    return false;
}

}  // namespace pyro::editor
