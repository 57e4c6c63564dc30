#include "help.h"

#include <QAction>
#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileInfo>
#include <QKeySequence>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTextCursor>
#include <QTextDocument>
#include <QUrl>
#include <QVBoxLayout>
#include <QtGlobal>
#include <functional>

#include <nlohmann/json.hpp>
#include <oneapi/tbb/version.h>

#ifdef PYROGRAPH_HAVE_BAKE
#include "pyrograph/bake/vdb_bake.h"
#endif

namespace pyro::editor {

namespace {

// A modal dialog around a text browser; links open inside it (the guide's own anchors).
void showPage(QWidget* parent, const char* objectName, const QString& title, QSize size,
              const std::function<void(QTextBrowser*)>& fill) {
    QDialog dlg(parent);
    dlg.setObjectName(objectName);
    dlg.setWindowTitle(title);
    auto* layout = new QVBoxLayout(&dlg);
    auto* browser = new QTextBrowser;
    browser->setObjectName("helpText");
    browser->setOpenExternalLinks(false);
    fill(browser);
    layout->addWidget(browser);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    layout->addWidget(buttons);
    dlg.resize(size);
    dlg.exec();
}

}  // namespace

QString userGuidePath() {
    static const QString path = [] {
        const QString exe = QCoreApplication::applicationDirPath();
        const QStringList candidates = {
            qEnvironmentVariable("PYROGRAPH_DOCS"),
            exe + "/docs",
            exe + "/../share/doc/pyrograph",
            exe + "/../../../docs",  // build/app/editor/pyrograph -> source/docs
            QStringLiteral(PYROGRAPH_SOURCE_DOCS),
        };
        for (const QString& c : candidates)
            if (!c.isEmpty() && QFileInfo::exists(c + "/user-guide.md")) return QDir(c).canonicalPath() + "/user-guide.md";
        return QStringLiteral(PYROGRAPH_SOURCE_DOCS) + "/user-guide.md";
    }();
    return path;
}

void showUserGuide(QWidget* parent) {
    showPage(parent, "helpUserGuide", QObject::tr("Pyrograph user guide"), QSize(900, 760), [](QTextBrowser* b) {
        const QString path = userGuidePath();
        if (!QFileInfo(path).isFile()) {
            b->setPlainText(QObject::tr("The user guide was not found at %1.\nSet PYROGRAPH_DOCS to the folder that "
                                        "holds user-guide.md.")
                                .arg(QDir::toNativeSeparators(path)));
            return;
        }
        b->setSearchPaths({QFileInfo(path).absolutePath()});  // its pictures: images/...
        b->setSource(QUrl::fromLocalFile(path), QTextDocument::MarkdownResource);
        // The guide's screenshots are 1600 px wide: shown at the page's width instead.
        for (QTextBlock block = b->document()->begin(); block.isValid(); block = block.next())
            for (auto it = block.begin(); !it.atEnd(); ++it) {
                const QTextFragment f = it.fragment();
                if (!f.charFormat().isImageFormat()) continue;
                QTextImageFormat image = f.charFormat().toImageFormat();
                image.setWidth(820);
                image.clearProperty(QTextFormat::ImageHeight);  // the height follows, keeping the aspect
                QTextCursor c(b->document());
                c.setPosition(f.position());
                c.setPosition(f.position() + f.length(), QTextCursor::KeepAnchor);
                c.setCharFormat(image);
            }
    });
}

QString shortcutsHtml(const QList<QAction*>& actions) {
    QString rows;
    for (const QAction* a : actions) {
        if (!a || a->shortcuts().isEmpty()) continue;
        QStringList keys;
        for (const QKeySequence& k : a->shortcuts()) {
            const QString key = k.toString(QKeySequence::NativeText).toHtmlEscaped();
            if (!keys.contains(key)) keys << key;  // QKeySequence::Redo is Ctrl+Shift+Z here too
        }
        QString text = a->text();
        text.remove('&');
        text.remove(QChar(0x2026));  // "…"
        rows += QStringLiteral("<tr><td>%1</td><td><b>%2</b></td></tr>").arg(text.trimmed().toHtmlEscaped(), keys.join(", "));
    }
    return QStringLiteral("<table cellpadding='4'>%1</table>").arg(rows);
}

void showShortcuts(QWidget* parent, const QList<QAction*>& actions) {
    showPage(parent, "helpShortcuts", QObject::tr("Keyboard shortcuts"), QSize(460, 620), [&](QTextBrowser* b) {
        b->setHtml(QObject::tr("<p>Canvas edits (cut, copy, paste, delete, mute, add, frame) act while the node "
                               "canvas has the focus.</p>") +
                   shortcutsHtml(actions) +
                   QObject::tr("<p>In the viewport: drag to orbit, middle-drag or Shift+drag to pan, wheel or "
                               "right-drag to zoom, Ctrl+drag to turn the key light. On the timeline's slider: arrows, Page Up/Down, Home and End.</p>"));
    });
}

QString aboutText() {
    QString libs = QObject::tr("Qt %1, oneTBB %2.%3, nlohmann-json %4.%5.%6")
                       .arg(QString::fromLatin1(qVersion()))
                       .arg(TBB_VERSION_MAJOR)
                       .arg(TBB_VERSION_MINOR)
                       .arg(NLOHMANN_JSON_VERSION_MAJOR)
                       .arg(NLOHMANN_JSON_VERSION_MINOR)
                       .arg(NLOHMANN_JSON_VERSION_PATCH);
#ifdef PYROGRAPH_HAVE_BAKE
    libs += QObject::tr(", OpenVDB %1").arg(QString::fromStdString(bake::openVdbVersion()));
#else
    libs += QObject::tr(" (no OpenVDB bake in this build)");
#endif
    return QObject::tr("<h3>Pyrograph %1</h3>"
                       "<p>Fire and smoke for games, authored as a node graph and simulated live with vortex "
                       "particles, after Michael Gourlay's <i>Fluid Simulation for Video Games</i>.</p>"
                       "<p>Built with %2.</p>")
        .arg(QStringLiteral(PYROGRAPH_VERSION), libs);
}

void showAbout(QWidget* parent) {
    showPage(parent, "helpAbout", QObject::tr("About Pyrograph"), QSize(460, 260),
             [](QTextBrowser* b) { b->setHtml(aboutText()); });
}

}  // namespace pyro::editor
