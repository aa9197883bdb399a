#include "ui/editing/recoverystore.h"

#include "core/io/sceneio.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLockFile>
#include <QMetaObject>
#include <QStandardPaths>

#include <algorithm>
#include <atomic>

namespace ui {

namespace {

std::atomic<int> g_instance {0};

QString originPath(const QString &path)
{
    return path + QStringLiteral(".origin");
}
QString lockPath(const QString &path)
{
    return path + QStringLiteral(".lock");
}

}  // namespace

QString RecoveryStore::directory()
{
    const QString dir =
        QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/recovery");
    QDir().mkpath(dir);
    return dir;
}

RecoveryStore::RecoveryStore(QObject *parent) : QObject(parent)
{
    m_path = directory() +
             QStringLiteral("/recovery-%1-%2.json").arg(QCoreApplication::applicationPid()).arg(g_instance++);
    m_lock = std::make_unique<QLockFile>(lockPath(m_path));
    m_lock->setStaleLockTime(0);  // stale only when its process is gone, never by age
    (void)m_lock->tryLock(0);     // a fresh name: free unless a dead namesake left one (then stale)
    m_thread = std::thread([this] { run(); });
}

RecoveryStore::~RecoveryStore()
{
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_pending = Request {true, {}, {}};  // a waiting write is pointless now
        m_quit = true;
    }
    m_cv.notify_all();
    m_thread.join();
    QFile::remove(originPath(m_path));
    m_lock->unlock();
}

void RecoveryStore::save(const core::Scene &scene, const QString &origin)
{
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_pending = Request {false, scene, origin.toStdString()};
    }
    m_cv.notify_all();
}

void RecoveryStore::remove()
{
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_pending = Request {true, {}, {}};
    }
    m_cv.notify_all();
}

void RecoveryStore::flush()
{
    std::unique_lock<std::mutex> lock(m_mutex);
    m_cv.wait(lock, [this] { return !m_pending && !m_busy; });
}

void RecoveryStore::run()
{
    const std::string path = m_path.toStdString();
    for (;;) {
        Request r;
        {
            std::unique_lock<std::mutex> lock(m_mutex);
            m_cv.wait(lock, [this] { return m_pending || m_quit; });
            if (!m_pending)
                return;
            r = std::move(*m_pending);
            m_pending.reset();
            m_busy = true;
        }
        std::optional<std::string> failure;
        if (r.remove) {
            std::remove(path.c_str());
            std::remove((path + ".origin").c_str());
        } else {
            // The origin first: a recovery file is never without the name of its scene.
            core::Result<void> ok = core::writeFileAtomically(path + ".origin", r.origin);
            if (ok)
                ok = core::saveSceneFile(r.scene, path);
            if (!ok)
                failure = ok.error().message();
        }
        bool quit = false;
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            m_busy = false;
            quit = m_quit && !m_pending;
        }
        m_cv.notify_all();
        if (!r.remove) {
            // Queued to the GUI thread; dropped by Qt if this object is gone by then.
            if (failure)
                QMetaObject::invokeMethod(
                    this, [this, msg = QString::fromStdString(*failure)] { emit writeFailed(msg); },
                    Qt::QueuedConnection);
            else
                QMetaObject::invokeMethod(
                    this, [this] { emit writeSucceeded(); }, Qt::QueuedConnection);
        }
        if (quit)
            return;
    }
}

QList<RecoveryStore::Orphan> RecoveryStore::orphans()
{
    QList<Orphan> out;
    QStringList candidates;
    const QDir dir(directory());
    for (const QString &name : dir.entryList({QStringLiteral("recovery-*.json")}, QDir::Files))
        candidates << dir.filePath(name);
    // Older versions kept one shared file beside the folder, with no lock.
    const QString legacy =
        QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/recovery.json");
    if (QFileInfo::exists(legacy))
        candidates << legacy;
    for (const QString &path : candidates) {
        QLockFile lock(lockPath(path));
        lock.setStaleLockTime(0);
        if (!lock.tryLock(0))
            continue;  // its instance is alive (in this process or another)
        lock.unlock();
        Orphan o;
        o.path = path;
        QFile origin(originPath(path));
        if (origin.open(QIODevice::ReadOnly))
            o.origin = QString::fromUtf8(origin.readAll());
        o.when = QFileInfo(path).lastModified();
        out << o;
    }
    std::sort(out.begin(), out.end(), [](const Orphan &a, const Orphan &b) { return a.when > b.when; });
    return out;
}

void RecoveryStore::discard(const QString &orphanPath)
{
    QFile::remove(orphanPath);
    QFile::remove(originPath(orphanPath));
    QFile::remove(lockPath(orphanPath));
}

QString RecoveryStore::keepFailed(const QString &orphanPath)
{
    const QString kept = directory() + QStringLiteral("/failed-") +
                         QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss-")) +
                         QFileInfo(orphanPath).fileName();
    if (!QFile::rename(orphanPath, kept))
        return QString();
    QFile::remove(lockPath(orphanPath));
    QFile::rename(originPath(orphanPath), originPath(kept));
    return kept;
}

}  // namespace ui
