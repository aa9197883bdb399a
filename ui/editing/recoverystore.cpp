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
    m_pool.setMaxThreadCount(1);  // one writer: requests are done in the order they were made
}

RecoveryStore::~RecoveryStore()
{
    post(Request {true, {}, {}});  // a waiting write is pointless now: the file goes
    m_pool.waitForDone();          // the write in progress, then the removal
    QFile::remove(originPath(m_path));
    m_lock->unlock();
}

void RecoveryStore::save(const core::Scene &scene, const QString &origin)
{
    post(Request {false, scene, origin.toStdString()});
}

void RecoveryStore::remove()
{
    post(Request {true, {}, {}});
}

void RecoveryStore::post(Request request)
{
    bool start = false;
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_pending = std::move(request);  // replaces a request still waiting: the newest wins
        start = !m_scheduled;
        m_scheduled = true;
    }
    if (start)
        m_pool.start([this] { drain(); });
}

void RecoveryStore::flush()
{
    std::unique_lock<std::mutex> lock(m_mutex);
    m_cv.wait(lock, [this] { return !m_scheduled; });
}

void RecoveryStore::drain()
{
    const std::string path = m_path.toStdString();
    for (;;) {
        Request r;
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            if (!m_pending) {
                m_scheduled = false;
                m_cv.notify_all();
                return;
            }
            r = std::move(*m_pending);
            m_pending.reset();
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
