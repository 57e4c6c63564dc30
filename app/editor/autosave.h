// Autosave and crash recovery. Each running editor owns a session folder
//   <recovery root>/<session>/  session.lock  autosave.json  autosave.meta.json
// holding a QLockFile for as long as it runs. Autosave writes ONLY autosave.json there (never
// the user's file), atomically. A clean exit removes the folder; a folder whose lock is no
// longer held (its process died) with an autosave.json in it is a crash to recover from.
#pragma once

#include <QDateTime>
#include <QLockFile>
#include <QObject>
#include <QString>
#include <QTimer>
#include <memory>
#include <vector>

namespace pyro::editor {

class Document;

struct RecoverableSession {
    QString dir;
    QString graphFile;     // autosave.json
    QString originalPath;  // the file the user was editing ("" if never saved)
    QDateTime savedAt;
};

class Autosave : public QObject {
    Q_OBJECT
public:
    Autosave(Document* doc, const QString& recoveryRoot, QObject* parent = nullptr);
    ~Autosave() override;  // does NOT remove the session: call finishCleanly() on a clean exit

    void setIntervalSeconds(int seconds);
    int intervalSeconds() const { return interval_; }
    void start();
    void stop();

    // Writes the recovery file if the document is dirty and changed since the last write.
    // Returns true when a file was written.
    bool saveNow();
    QString recoveryFile() const;
    QString sessionDir() const { return dir_; }
    QString lastError() const { return error_; }

    // Clean exit: removes this session's folder.
    void finishCleanly();

    // Sessions left behind by processes that are no longer running.
    static std::vector<RecoverableSession> findStale(const QString& recoveryRoot);
    static void discard(const RecoverableSession& s);

Q_SIGNALS:
    void autosaved(const QString& file);
    void autosaveFailed(const QString& message);

private:
    Document* doc_;
    QString root_, dir_;
    std::unique_ptr<QLockFile> lock_;
    QTimer timer_;
    int interval_ = 60;
    quint64 writtenRevision_ = quint64(-1);
    QString error_;
};

}  // namespace pyro::editor
