#include "autosave.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QUuid>
#include <filesystem>

#include "document.h"
#include "pyrograph/nodes/preset.h"

namespace pyro::editor {

namespace {
constexpr const char* kLock = "session.lock";
constexpr const char* kGraph = "autosave.json";
constexpr const char* kMeta = "autosave.meta.json";
}  // namespace

Autosave::Autosave(Document* doc, const QString& recoveryRoot, QObject* parent)
    : QObject(parent), doc_(doc), root_(recoveryRoot) {
    const QString session = QStringLiteral("%1-%2")
                                .arg(QCoreApplication::applicationPid())
                                .arg(QUuid::createUuid().toString(QUuid::Id128).left(12));
    dir_ = QDir(root_).filePath(session);
    QDir().mkpath(dir_);
    lock_ = std::make_unique<QLockFile>(QDir(dir_).filePath(kLock));
    lock_->setStaleLockTime(0);
    if (!lock_->tryLock(0)) error_ = tr("cannot lock the recovery folder %1").arg(dir_);
    connect(&timer_, &QTimer::timeout, this, [this] { saveNow(); });
    // A saved (clean) document needs no recovery copy.
    connect(doc_, &Document::dirtyChanged, this, [this](bool dirty) {
        if (!dirty) {
            QFile::remove(recoveryFile());
            QFile::remove(QDir(dir_).filePath(kMeta));
            writtenRevision_ = quint64(-1);
        }
    });
}

Autosave::~Autosave() = default;

void Autosave::setIntervalSeconds(int seconds) {
    interval_ = std::max(1, seconds);
    if (timer_.isActive()) timer_.start(interval_ * 1000);
}

void Autosave::start() { timer_.start(interval_ * 1000); }
void Autosave::stop() { timer_.stop(); }

QString Autosave::recoveryFile() const { return QDir(dir_).filePath(kGraph); }

bool Autosave::saveNow() {
    if (!doc_->isDirty() || doc_->revision() == writtenRevision_) return false;
    const QString target = recoveryFile();
    // Belt and braces: the recovery file lives in our own folder, never on the user's file.
    if (!doc_->filePath().isEmpty() &&
        QFileInfo(doc_->filePath()).absoluteFilePath() == QFileInfo(target).absoluteFilePath()) {
        error_ = tr("refusing to autosave over the document itself");
        Q_EMIT autosaveFailed(error_);
        return false;
    }
    try {
        QDir().mkpath(dir_);
        nodes::writeFileAtomically(std::filesystem::path(target.toStdString()),
                                   nodes::graphToString(doc_->graph()));
        QJsonObject meta;
        meta["originalPath"] = doc_->filePath();
        meta["savedAt"] = QDateTime::currentDateTimeUtc().toString(Qt::ISODate);
        meta["pid"] = QString::number(QCoreApplication::applicationPid());
        nodes::writeFileAtomically(std::filesystem::path(QDir(dir_).filePath(kMeta).toStdString()),
                                   QJsonDocument(meta).toJson().toStdString());
    } catch (const std::exception& e) {
        error_ = QString::fromStdString(e.what());
        Q_EMIT autosaveFailed(error_);
        return false;
    }
    writtenRevision_ = doc_->revision();
    Q_EMIT autosaved(target);
    return true;
}

void Autosave::finishCleanly() {
    timer_.stop();
    if (lock_) lock_->unlock();
    QDir(dir_).removeRecursively();
}

std::vector<RecoverableSession> Autosave::findStale(const QString& recoveryRoot) {
    std::vector<RecoverableSession> out;
    QDir root(recoveryRoot);
    for (const QFileInfo& fi : root.entryInfoList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Time)) {
        QDir d(fi.absoluteFilePath());
        QLockFile probe(d.filePath(kLock));
        probe.setStaleLockTime(0);
        // tryLock succeeds only if no live process holds the lock (a dead owner's lock is stale).
        if (!probe.tryLock(0)) continue;
        probe.unlock();
        if (!QFileInfo::exists(d.filePath(kGraph))) {
            d.removeRecursively();  // nothing to recover: an old, empty session
            continue;
        }
        RecoverableSession s;
        s.dir = d.absolutePath();
        s.graphFile = d.filePath(kGraph);
        QFile mf(d.filePath(kMeta));
        if (mf.open(QIODevice::ReadOnly)) {
            const QJsonObject meta = QJsonDocument::fromJson(mf.readAll()).object();
            s.originalPath = meta.value("originalPath").toString();
            s.savedAt = QDateTime::fromString(meta.value("savedAt").toString(), Qt::ISODate);
        }
        if (!s.savedAt.isValid()) s.savedAt = QFileInfo(s.graphFile).lastModified();
        out.push_back(s);
    }
    return out;
}

void Autosave::discard(const RecoverableSession& s) { QDir(s.dir).removeRecursively(); }

}  // namespace pyro::editor
