// ui::RecoveryStore: one recovery file per editor instance, locked, written off the GUI
// thread, orphans only when their instance is gone (issue 16). No window, no GL.
#include "core/io/sceneio.h"
#include "ui/editing/recoverystore.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QLockFile>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

namespace {

class Recovery : public testing::Test
{
protected:
    void SetUp() override { qputenv("XDG_DATA_HOME", m_home.path().toUtf8()); }
    QTemporaryDir m_home;
};

core::Scene sceneWithShininess(double s)
{
    core::Scene scene = core::ballScene();
    scene.objects[0].material.shininess = s;
    return scene;
}

TEST_F(Recovery, everyInstanceHasItsOwnLockedFile)
{
    ui::RecoveryStore a, b;
    EXPECT_NE(a.path(), b.path());
    EXPECT_TRUE(a.path().contains(QStringLiteral("recovery-%1-").arg(QCoreApplication::applicationPid())));
    a.save(sceneWithShininess(1.0), QStringLiteral("/scenes/a.json"));
    b.save(sceneWithShininess(2.0), QString());
    a.flush();
    b.flush();
    EXPECT_EQ(core::readSceneFile(a.path().toStdString()).value(), sceneWithShininess(1.0));
    EXPECT_EQ(core::readSceneFile(b.path().toStdString()).value(), sceneWithShininess(2.0));
    QLockFile lock(a.path() + QStringLiteral(".lock"));
    EXPECT_FALSE(lock.tryLock(0));                        // held by its live instance
    EXPECT_TRUE(ui::RecoveryStore::orphans().isEmpty());  // live instances are never offered
}

TEST_F(Recovery, aCleanEndRemovesOnlyItsOwnFile)
{
    ui::RecoveryStore keep;
    keep.save(sceneWithShininess(3.0), QString());
    QString gone;
    {
        ui::RecoveryStore closing;
        closing.save(sceneWithShininess(4.0), QString());
        closing.flush();
        gone = closing.path();
        ASSERT_TRUE(QFile::exists(gone));
    }
    keep.flush();
    EXPECT_FALSE(QFile::exists(gone));
    EXPECT_FALSE(QFile::exists(gone + QStringLiteral(".lock")));
    EXPECT_TRUE(QFile::exists(keep.path()));
}

TEST_F(Recovery, theFileOfAnInstanceThatDiedIsAnOrphanWithItsOrigin)
{
    // A child process takes a store's lock and dies without a clean end (as a crash does).
    const QString dir = ui::RecoveryStore::directory();
    const pid_t child = ::fork();
    if (child == 0) {
        QLockFile lock(dir + QStringLiteral("/recovery-%1-0.json.lock").arg(::getpid()));
        const bool locked = lock.tryLock(0);
        QFile f(dir + QStringLiteral("/recovery-%1-0.json").arg(::getpid()));
        const bool written =
            f.open(QIODevice::WriteOnly) && f.write(core::writeScene(sceneWithShininess(5.0)).c_str()) > 0;
        f.close();
        QFile o(dir + QStringLiteral("/recovery-%1-0.json.origin").arg(::getpid()));
        const bool origin = o.open(QIODevice::WriteOnly) && o.write("/scenes/lost.json") > 0;
        o.close();
        ::_exit(locked && written && origin ? 0 : 1);  // no unlock: the lock stays behind
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_EQ(WEXITSTATUS(status), 0);
    ASSERT_TRUE(QFile::exists(dir + QStringLiteral("/recovery-%1-0.json.lock").arg(child)));
    ui::RecoveryStore alive;  // this instance's own file is not an orphan
    alive.save(sceneWithShininess(6.0), QString());
    alive.flush();
    const auto orphans = ui::RecoveryStore::orphans();
    ASSERT_EQ(orphans.size(), 1);
    EXPECT_EQ(orphans[0].path, dir + QStringLiteral("/recovery-%1-0.json").arg(child));
    EXPECT_EQ(orphans[0].origin, QStringLiteral("/scenes/lost.json"));
    const QString kept = ui::RecoveryStore::keepFailed(orphans[0].path);
    EXPECT_TRUE(QFile::exists(kept));
    EXPECT_TRUE(QFileInfo(kept).fileName().startsWith(QStringLiteral("failed-")));
    EXPECT_TRUE(ui::RecoveryStore::orphans().isEmpty());  // a kept failure is not offered again
}

TEST_F(Recovery, aFailedWriteIsReported)
{
    ui::RecoveryStore store;
    QSignalSpy failed(&store, &ui::RecoveryStore::writeFailed);
    QSignalSpy succeeded(&store, &ui::RecoveryStore::writeSucceeded);
    ASSERT_TRUE(QDir().mkpath(store.path()));  // a folder where the file belongs
    store.save(sceneWithShininess(7.0), QString());
    store.flush();
    ASSERT_TRUE(failed.count() == 1 || failed.wait(5000));
    EXPECT_TRUE(failed.at(0).at(0).toString().contains(store.path()))
        << failed.at(0).at(0).toString().toStdString();
    QDir(store.path()).removeRecursively();
    store.save(sceneWithShininess(7.0), QString());
    store.flush();
    ASSERT_TRUE(succeeded.count() == 1 || succeeded.wait(5000));
}

TEST_F(Recovery, requestsAreDoneInTheOrderAskedSoTheLastOneDecidesWhatIsOnDisk)
{
    ui::RecoveryStore store;
    for (int i = 1; i <= 20; ++i)
        store.save(sceneWithShininess(double(i)), QStringLiteral("/scenes/%1.json").arg(i));
    store.flush();
    EXPECT_EQ(core::readSceneFile(store.path().toStdString()).value(), sceneWithShininess(20.0));
    QFile origin(store.path() + QStringLiteral(".origin"));
    ASSERT_TRUE(origin.open(QIODevice::ReadOnly));
    EXPECT_EQ(origin.readAll(), QByteArray("/scenes/20.json"));
    origin.close();
    // A save, then a removal: no file; a removal, then a save: the file.
    store.save(sceneWithShininess(21.0), QString());
    store.remove();
    store.flush();
    EXPECT_FALSE(QFile::exists(store.path()));
    store.remove();
    store.save(sceneWithShininess(22.0), QString());
    store.flush();
    EXPECT_EQ(core::readSceneFile(store.path().toStdString()).value(), sceneWithShininess(22.0));
}

TEST_F(Recovery, aStoreDestroyedWithAWriteWaitingWaitsForItsWorkerAndLeavesNoFile)
{
    QString path;
    {
        ui::RecoveryStore store;
        path = store.path();
        for (int i = 0; i < 10; ++i)
            store.save(sceneWithShininess(double(i)), QString());
    }  // no flush: the destructor waits for the writer, then removes the file
    QCoreApplication::processEvents();  // the writer's queued signals are dropped with the store
    EXPECT_FALSE(QFile::exists(path));
    EXPECT_FALSE(QFile::exists(path + QStringLiteral(".origin")));
}

}  // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
