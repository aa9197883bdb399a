#pragma once
// Crash-recovery files, one per editor instance: AppDataLocation/recovery/recovery-PID-N.json
// (PID: the process, N: the instance within it) with the scene's own path in ".origin" beside
// it and a QLockFile ".lock" held for the instance's life. Writes run on a QThreadPool of one
// thread of the store's own (serialising and fsync never block the GUI), in the order asked; a
// failed write is reported by writeFailed().
// At start, only files whose lock is free or stale (the instance is gone) are offered.
#include "core/model/scene.h"

#include <QDateTime>
#include <QList>
#include <QObject>
#include <QString>
#include <QThreadPool>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

class QLockFile;

namespace ui {

class RecoveryStore : public QObject
{
    Q_OBJECT
public:
    /// Takes this instance's lock (a new N for every store in the process).
    explicit RecoveryStore(QObject *parent = nullptr);
    /// Waits for the write in progress, removes this instance's files and releases the lock.
    ~RecoveryStore() override;

    /// AppDataLocation/recovery (created on demand).
    static QString directory();
    /// This instance's recovery file.
    QString path() const { return m_path; }

    /// Writes `scene` (whose own file is `origin`, "" if none) off the GUI thread. A request
    /// made while a write runs replaces any request still waiting: the newest scene wins.
    void save(const core::Scene &scene, const QString &origin);
    /// Removes this instance's recovery file (after the writes asked before).
    void remove();
    /// Blocks until every request made so far is done.
    void flush();

    struct Orphan
    {
        QString path;    ///< the recovery file
        QString origin;  ///< the scene's own file, "" if it had none
        QDateTime when;  ///< last written
    };
    /// Recovery files whose instance is gone, newest first: their lock is free or stale (the
    /// PID is not running), or they have none (the single recovery.json of older versions).
    static QList<Orphan> orphans();
    /// Removes an orphan (the user declined it), with its origin and lock files.
    static void discard(const QString &orphanPath);
    /// Keeps an orphan that failed to load where it is never offered again:
    /// directory()/failed-YYYYMMDD-HHMMSS-NAME; returns that path ("" if it could not move).
    static QString keepFailed(const QString &orphanPath);

signals:
    /// A write failed: the one-line reason (file and cause).
    void writeFailed(const QString &message);
    /// A write succeeded (after a failure, the GUI clears its warning).
    void writeSucceeded();

private:
    struct Request
    {
        bool remove = false;
        core::Scene scene;
        std::string origin;
    };
    /// Makes `request` the waiting one and starts the writer when none is running.
    void post(Request request);
    /// The writer (on m_pool): does the waiting requests until there is none.
    void drain();

    QString m_path;
    std::unique_ptr<QLockFile> m_lock;
    std::mutex m_mutex;
    std::condition_variable m_cv;
    std::optional<Request> m_pending;
    bool m_scheduled = false;  // a drain() is queued or running; it takes m_pending
    QThreadPool m_pool;        // declared last: its destructor waits before the rest goes
};

}  // namespace ui
