// Files as a user meets them in the editor window: save/open round trips, failed saves that
// keep the old file, the unsaved-changes prompt, crash recovery, presets, the classic library
// (one undo step), models on the worker thread (load, bad file, cancel, size cap), image export
// (size, transparency, scene JSON in the PNG) and drag and drop. Needs a display (Xvfb).
// Every box goes through ui::setDialogHook, which answers it and records what it said.
#include "support/gltestsupport.h"

#include "core/cpu/pathtracer.h"
#include "core/io/floatimage.h"
#include "core/io/presetio.h"
#include "core/model/phongshading.h"
#include "core/io/sceneio.h"
#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"
#include "ui/editing/importplacement.h"
#include "ui/editing/modelloader.h"
#include "ui/editing/recoverystore.h"
#include "ui/editing/settings.h"
#include "ui/filecontroller.h"
#include "ui/mainwindow.h"
#include "ui/panels/exportdialog.h"
#include "ui/panels/materialpanel.h"
#include "ui/panels/presetbrowser.h"
#include "ui/widgets/numberslider.h"
#include "ui/widgets/viewport.h"

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDeadlineTimer>
#include <QDir>
#include <QDoubleSpinBox>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QImageReader>
#include <QLineEdit>
#include <QMimeData>
#include <QOpenGLWidget>
#include <QProgressDialog>
#include <QPushButton>
#include <QSaveFile>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QTreeWidget>
#include <QUndoStack>
#include <QUrl>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <memory>

#include <deque>
#include <functional>

namespace {

const QString kBunny = QStringLiteral("/usr/share/glmark2/models/bunny.obj");

// Answers every box: the queued answers first, then `fallback`; keeps what each box said.
struct DialogRecorder
{
    std::vector<ui::DialogRequest> requests;
    std::deque<ui::DialogAnswer> answers;
    ui::DialogAnswer fallback {QMessageBox::Ok, false};

    DialogRecorder()
    {
        ui::setDialogHook([this](const ui::DialogRequest &r) {
            requests.push_back(r);
            if (answers.empty())
                return fallback;
            const ui::DialogAnswer a = answers.front();
            answers.pop_front();
            return a;
        });
    }
    ~DialogRecorder() { ui::setDialogHook({}); }
    int warnings() const
    {
        return int(std::count_if(requests.begin(), requests.end(),
                                 [](const ui::DialogRequest &r) { return r.icon == QMessageBox::Warning; }));
    }
};

QByteArray readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

void writeBytes(const QString &path, const QByteArray &bytes)
{
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(bytes);
}

// Calls `answer` with the next modal widget (a file dialog, the Export dialog) once it is shown.
void whenModal(const std::function<void(QWidget *)> &answer)
{
    auto *poll = new QTimer;
    poll->setInterval(20);
    QObject::connect(poll, &QTimer::timeout, [poll, answer] {
        QWidget *modal = QApplication::activeModalWidget();
        if (!modal || !modal->isVisible())
            return;
        poll->stop();
        poll->deleteLater();
        answer(modal);
    });
    poll->start();
}

QAction *actionNamed(QWidget *root, const QString &text)
{
    for (QAction *a : root->findChildren<QAction *>())
        if (a->text() == text)
            return a;
    return nullptr;
}

// A fresh AppDataLocation and settings for each test (QStandardPaths test mode).
class Files : public ::testing::Test
{
protected:
    void SetUp() override
    {
        QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).removeRecursively();
        ui::editorSettings()->clear();
        ASSERT_TRUE(m_dir.isValid());
    }
    void TearDown() override
    {
        QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).removeRecursively();
        ui::editorSettings()->clear();
    }
    QString path(const QString &name) const { return m_dir.filePath(name); }

    // Waits (bounded) for the loader to finish; true when it reported success.
    static bool waitForLoader(ui::ModelLoader *loader, QSignalSpy &spy)
    {
        const QDeadlineTimer deadline(120000);
        while (loader->busy() && !deadline.hasExpired())
            spy.wait(100);
        return !spy.isEmpty() && spy.last().at(0).toBool();
    }

    static void showAndWaitForGl(ui::MainWindow &window)
    {
        window.resize(window.sizeHint());
        gltest::showAndWaitForGl(window, *window.viewport());
        ASSERT_TRUE(window.viewport()->glReady()) << window.viewport()->glError().toStdString();
    }

    QTemporaryDir m_dir;
};

TEST_F(Files, savedSceneOpensBackEqualAndBecomesTheRecentFileAndTitle)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::FileController *files = window.fileController();
    core::Material m = window.document()->scene().objects[0].material;
    m.shininess = 77.0;
    m.kd = {0.25, 0.5, 0.75};
    ASSERT_TRUE(window.document()->setMaterial(0, m));
    EXPECT_TRUE(files->isModified());
    EXPECT_TRUE(window.isWindowModified());
    const core::Scene edited = window.document()->scene();

    const QString file = path(QStringLiteral("round.json"));
    ASSERT_TRUE(files->saveAs(file));
    EXPECT_FALSE(files->isModified());
    EXPECT_FALSE(window.isWindowModified());
    EXPECT_TRUE(window.windowTitle().startsWith(QStringLiteral("round.json[*]")))
        << window.windowTitle().toStdString();
    ASSERT_TRUE(files->newScene());
    EXPECT_EQ(window.document()->scene(), core::defaultScene());
    ASSERT_TRUE(files->openScene(file));
    EXPECT_EQ(window.document()->scene(), edited);
    EXPECT_EQ(files->currentPath(), QFileInfo(file).absoluteFilePath());
    ASSERT_FALSE(files->recentFiles().isEmpty());
    EXPECT_EQ(files->recentFiles().first(), QFileInfo(file).absoluteFilePath());
    EXPECT_EQ(dialogs.requests.size(), 0u);  // nothing unsaved was ever at stake
}

TEST_F(Files, recentFilesKeepTheEightNewestWithoutDuplicates)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::FileController *files = window.fileController();
    for (int i = 0; i < 10; ++i)
        ASSERT_TRUE(files->saveAs(path(QStringLiteral("s%1.json").arg(i))));
    ASSERT_TRUE(files->saveAs(path(QStringLiteral("s5.json"))));
    const QStringList recent = files->recentFiles();
    ASSERT_EQ(recent.size(), ui::FileController::kMaxRecentFiles);
    EXPECT_EQ(recent[0], QFileInfo(path(QStringLiteral("s5.json"))).absoluteFilePath());
    EXPECT_EQ(recent[1], QFileInfo(path(QStringLiteral("s9.json"))).absoluteFilePath());
    EXPECT_EQ(recent.count(recent[0]), 1);
}

TEST_F(Files, saveUnderARegularFileFailsWithAMessageAndTheOldFileStaysIntact)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::FileController *files = window.fileController();
    const QString good = path(QStringLiteral("good.json"));
    ASSERT_TRUE(files->saveAs(good));
    const QByteArray before = readAll(good);
    ASSERT_FALSE(before.isEmpty());
    writeBytes(path(QStringLiteral("blocker")), "a regular file");

    core::Material m = window.document()->scene().objects[0].material;
    m.shininess = 5.0;
    ASSERT_TRUE(window.document()->setMaterial(0, m));
    EXPECT_FALSE(files->saveAs(path(QStringLiteral("blocker/scene.json"))));
    ASSERT_EQ(dialogs.warnings(), 1);
    EXPECT_TRUE(dialogs.requests.back().text.contains(QStringLiteral("blocker")))
        << dialogs.requests.back().text.toStdString();
    EXPECT_EQ(readAll(good), before);
    EXPECT_EQ(readAll(path(QStringLiteral("blocker"))), QByteArray("a regular file"));
    EXPECT_EQ(files->currentPath(), QFileInfo(good).absoluteFilePath());  // still the good file
    EXPECT_TRUE(files->isModified());                                     // the edit is not saved
}

TEST_F(Files, saveOntoAFolderInTheWayFailsAndLeavesTheFolderAndTheOldFile)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::FileController *files = window.fileController();
    const QString good = path(QStringLiteral("good.json"));
    ASSERT_TRUE(files->saveAs(good));
    const QByteArray before = readAll(good);
    ASSERT_TRUE(QDir().mkpath(path(QStringLiteral("folder.json"))));
    writeBytes(path(QStringLiteral("folder.json/keep.txt")), "kept");

    EXPECT_FALSE(files->saveAs(path(QStringLiteral("folder.json"))));
    EXPECT_EQ(dialogs.warnings(), 1);
    EXPECT_TRUE(QFileInfo(path(QStringLiteral("folder.json"))).isDir());
    EXPECT_EQ(readAll(path(QStringLiteral("folder.json/keep.txt"))), QByteArray("kept"));
    EXPECT_EQ(readAll(good), before);
    // No temporary file is left beside the target.
    EXPECT_EQ(QDir(m_dir.path()).entryList(QDir::Files), QStringList {QStringLiteral("good.json")});
}

TEST_F(Files, interruptedImageWriteKeepsTheOldFile)
{
    // The export path writes through QSaveFile: an interrupted write (cancelWriting, as after a
    // failed encoder) never replaces the old file.
    const QString file = path(QStringLiteral("image.png"));
    core::Image image(8, 8);
    const ui::Outcome<> written = ui::writeImageFile(image, file, {});
    ASSERT_TRUE(written) << written.error().toStdString();
    const QByteArray before = readAll(file);
    QSaveFile partial(file);
    ASSERT_TRUE(partial.open(QIODevice::WriteOnly));
    partial.write("\x89PNG half a file");
    partial.cancelWriting();
    EXPECT_FALSE(partial.commit());
    EXPECT_EQ(readAll(file), before);
    // A write that fails (transparency JPEG cannot hold) leaves the old file too.
    const QString jpeg = path(QStringLiteral("image.jpg"));
    ASSERT_TRUE(ui::writeImageFile(image, jpeg, {}));
    const QByteArray jpegBefore = readAll(jpeg);
    ui::ImageWriteOptions transparent;
    transparent.transparent = true;
    const ui::Outcome<> refused = ui::writeImageFile(image, jpeg, transparent);
    EXPECT_FALSE(refused);
    EXPECT_TRUE(refused.error().contains(QStringLiteral("image.jpg")));
    EXPECT_EQ(readAll(jpeg), jpegBefore);
}

TEST_F(Files, unsavedChangesPromptOnNewCancelKeepsDiscardDropsSaveWrites)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::FileController *files = window.fileController();
    const QString file = path(QStringLiteral("prompt.json"));
    ASSERT_TRUE(files->saveAs(file));
    core::Material m = window.document()->scene().objects[0].material;
    m.shininess = 9.0;
    ASSERT_TRUE(window.document()->setMaterial(0, m));
    const core::Scene edited = window.document()->scene();

    dialogs.answers = {{QMessageBox::Cancel, false}};
    EXPECT_FALSE(files->newScene());
    ASSERT_EQ(dialogs.requests.size(), 1u);
    EXPECT_EQ(dialogs.requests[0].buttons, QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    EXPECT_TRUE(dialogs.requests[0].text.contains(QStringLiteral("prompt.json")));
    EXPECT_EQ(window.document()->scene(), edited);

    // Closing the window asks the same; Cancel keeps it open.
    window.show();
    dialogs.answers = {{QMessageBox::Cancel, false}};
    EXPECT_FALSE(window.close());
    EXPECT_EQ(dialogs.requests.size(), 2u);
    EXPECT_TRUE(window.isVisible());

    dialogs.answers = {{QMessageBox::Save, false}};
    EXPECT_TRUE(files->newScene());
    EXPECT_EQ(window.document()->scene(), core::defaultScene());
    auto back = core::readSceneFile(file.toStdString());
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back.value(), edited);

    ASSERT_TRUE(window.document()->setMaterial(0, m));
    dialogs.answers = {{QMessageBox::Discard, false}};
    EXPECT_TRUE(files->newScene());
    EXPECT_EQ(window.document()->scene(), core::defaultScene());
    EXPECT_EQ(dialogs.requests.size(), 4u);
    EXPECT_EQ(core::readSceneFile(file.toStdString()).value(), edited);  // Discard wrote nothing
}

/// AppDataLocation in a folder of the test's own while it lives: recovery tests plant and
/// look for orphans, and GL tests run in parallel under one HOME.
struct PrivateAppData
{
    QTemporaryDir dir;
    QByteArray saved = qgetenv("XDG_DATA_HOME");
    PrivateAppData() { qputenv("XDG_DATA_HOME", dir.path().toUtf8()); }
    ~PrivateAppData()
    {
        if (saved.isEmpty())
            qunsetenv("XDG_DATA_HOME");
        else
            qputenv("XDG_DATA_HOME", saved);
    }
};

/// A recovery file as an editor that crashed leaves it: named by a PID that is gone, with its
/// origin beside it and no live lock.
QString plantCrashedRecovery(const QByteArray &bytes, const QString &origin = {})
{
    const pid_t dead = ::fork();
    if (dead == 0)
        ::_exit(0);
    ::waitpid(dead, nullptr, 0);
    const QString path = ui::RecoveryStore::directory() + QStringLiteral("/recovery-%1-0.json").arg(dead);
    writeBytes(path, bytes);
    writeBytes(path + QStringLiteral(".origin"), origin.toUtf8());
    return path;
}

TEST_F(Files, recoveryFileHoldsUnsavedWorkAndIsOfferedAfterAnUncleanExit)
{
    PrivateAppData appData;
    DialogRecorder dialogs;
    QByteArray crashed;
    core::Scene edited;
    QString own;
    {
        ui::MainWindow window;
        ui::FileController *files = window.fileController();
        own = files->recoveryPath();
        EXPECT_FALSE(files->writeRecovery());  // nothing unsaved: no file
        files->flushRecovery();
        EXPECT_FALSE(QFile::exists(own));
        core::Material m = window.document()->scene().objects[0].material;
        m.shininess = 42.0;
        ASSERT_TRUE(window.document()->setMaterial(0, m));
        edited = window.document()->scene();
        // The debounced autosave follows the edit by itself.
        const QDeadlineTimer deadline(ui::FileController::kAutosaveDebounceMs + 10000);
        while (!QFile::exists(own) && !deadline.hasExpired())
            QTest::qWait(100);
        files->flushRecovery();
        ASSERT_TRUE(QFile::exists(own));
        auto saved = core::readSceneFile(own.toStdString());
        ASSERT_TRUE(saved.ok()) << saved.error().message();
        EXPECT_EQ(saved.value(), edited);
        crashed = readAll(own);
        // A live instance's autosave is never offered, not even to another window.
        ui::MainWindow second;
        EXPECT_FALSE(second.fileController()->offerRecovery());
        EXPECT_TRUE(dialogs.requests.empty());
    }
    // A clean end removed it; a crash would not have: put it back as a crash leaves it.
    EXPECT_FALSE(QFile::exists(own));
    const QString orphan = plantCrashedRecovery(crashed);

    ui::MainWindow window;
    dialogs.answers = {{QMessageBox::Yes, false}};
    EXPECT_TRUE(window.fileController()->offerRecovery());
    ASSERT_EQ(dialogs.requests.size(), 1u);
    EXPECT_EQ(dialogs.requests[0].icon, QMessageBox::Question);
    EXPECT_EQ(window.document()->scene(), edited);
    EXPECT_TRUE(window.fileController()->isModified());  // restored work is not saved work
    window.fileController()->flushRecovery();
    EXPECT_TRUE(QFile::exists(window.fileController()->recoveryPath()));  // now this instance's
    EXPECT_FALSE(QFile::exists(orphan));

    // Declining deletes the file, and nothing is offered next time.
    const QString another = plantCrashedRecovery(crashed);
    dialogs.answers = {{QMessageBox::No, false}};
    ui::MainWindow other;
    EXPECT_FALSE(other.fileController()->offerRecovery());
    EXPECT_FALSE(QFile::exists(another));
    EXPECT_FALSE(other.fileController()->offerRecovery());
    EXPECT_EQ(dialogs.requests.size(), 2u);
}

TEST_F(Files, closingOneInstanceKeepsTheOtherInstancesAutosave)
{
    PrivateAppData appData;
    DialogRecorder dialogs;
    auto first = std::make_unique<ui::MainWindow>();
    ui::MainWindow second;
    for (ui::MainWindow *w : {first.get(), &second}) {
        core::Material m = w->document()->scene().objects[0].material;
        m.shininess = w == &second ? 7.0 : 9.0;
        ASSERT_TRUE(w->document()->setMaterial(0, m));
        EXPECT_TRUE(w->fileController()->writeRecovery());
        w->fileController()->flushRecovery();
    }
    const QString a = first->fileController()->recoveryPath(), b = second.fileController()->recoveryPath();
    EXPECT_NE(a, b);
    ASSERT_TRUE(QFile::exists(a));
    ASSERT_TRUE(QFile::exists(b));
    first.reset();  // a clean end of the first
    EXPECT_FALSE(QFile::exists(a));
    EXPECT_TRUE(QFile::exists(b));
    EXPECT_EQ(core::readSceneFile(b.toStdString()).value().objects[0].material.shininess, 7.0);
}

TEST_F(Files, aRecoveryThatFailsToLoadIsKeptAndTheUserToldWhere)
{
    PrivateAppData appData;
    DialogRecorder dialogs;
    const QString orphan = plantCrashedRecovery("{\"format\": \"phong-scene\", \"version\": 1, broken");
    ui::MainWindow window;
    dialogs.answers = {{QMessageBox::Yes, false}, {QMessageBox::Ok, false}};
    EXPECT_FALSE(window.fileController()->offerRecovery());
    ASSERT_EQ(dialogs.requests.size(), 2u);
    EXPECT_EQ(dialogs.requests[1].icon, QMessageBox::Warning);
    const QString text = dialogs.requests[1].text;
    ASSERT_TRUE(text.startsWith(QStringLiteral("The unsaved work is kept in "))) << text.toStdString();
    const QString kept = text.mid(28, text.indexOf(QStringLiteral(". "), 28) - 28);
    EXPECT_TRUE(QFile::exists(kept)) << kept.toStdString();
    EXPECT_EQ(readAll(kept), QByteArray("{\"format\": \"phong-scene\", \"version\": 1, broken"));
    EXPECT_FALSE(QFile::exists(orphan));
    // It is not offered again (the next timer tick or start deletes nothing either).
    EXPECT_FALSE(window.fileController()->offerRecovery());
    EXPECT_EQ(dialogs.requests.size(), 2u);
    EXPECT_TRUE(QFile::exists(kept));
}

TEST_F(Files, aFailedAutosaveIsShown)
{
    PrivateAppData appData;
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::FileController *files = window.fileController();
    // A folder where the file belongs: the rename fails, whoever runs the test (root too).
    ASSERT_TRUE(QDir().mkpath(files->recoveryPath()));
    core::Material m = window.document()->scene().objects[0].material;
    m.shininess = 3.0;
    ASSERT_TRUE(window.document()->setMaterial(0, m));
    dialogs.answers = {{QMessageBox::Ok, false}};
    EXPECT_TRUE(files->writeRecovery());
    files->flushRecovery();
    QTest::qWait(50);  // the failure is queued to the GUI thread
    QCoreApplication::processEvents();
    ASSERT_EQ(dialogs.requests.size(), 1u);
    EXPECT_TRUE(dialogs.requests[0].text.startsWith(QStringLiteral("Autosave failed: ")))
        << dialogs.requests[0].text.toStdString();
    EXPECT_TRUE(window.statusBar()->currentMessage().startsWith(QStringLiteral("Autosave failed: ")));
    // Once per streak: a second failure updates the status bar only.
    EXPECT_TRUE(files->writeRecovery());
    files->flushRecovery();
    QTest::qWait(50);
    QCoreApplication::processEvents();
    EXPECT_EQ(dialogs.requests.size(), 1u);
    QDir(files->recoveryPath()).removeRecursively();
}

TEST_F(Files, materialAndLightPresetsSaveLoadRenameAndDelete)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::PresetBrowser *presets = window.fileController()->presetBrowser();
    ui::Document *doc = window.document();
    core::Material m = doc->scene().objects[0].material;
    m.ka = {0.01, 0.02, 0.03};
    m.shininess = 64.5;
    ASSERT_TRUE(doc->setMaterial(0, m));
    const auto savedRed = presets->saveCurrentMaterial(QStringLiteral("My Red"));
    ASSERT_TRUE(savedRed) << savedRed.error().toStdString();
    const auto savedStudio = presets->saveCurrentLights(QStringLiteral("Studio"));
    ASSERT_TRUE(savedStudio) << savedStudio.error().toStdString();
    const std::vector<core::Light> rig = doc->scene().lights;

    // A second browser (a new session) reads them from the folder.
    ui::PresetBrowser fresh(doc);
    const ui::PresetBrowser::Preset *red =
        fresh.find(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("My Red"));
    ASSERT_NE(red, nullptr);
    EXPECT_EQ(red->material.ka, m.ka);
    EXPECT_EQ(red->material.shininess, 64.5);
    EXPECT_TRUE(red->path.startsWith(ui::PresetBrowser::presetDirectory()));
    const ui::PresetBrowser::Preset *studio =
        fresh.find(ui::PresetBrowser::Kind::UserLights, QStringLiteral("Studio"));
    ASSERT_NE(studio, nullptr);
    EXPECT_EQ(studio->lights, rig);

    // Applying the rig after removing a light brings the rig back (one undo step).
    ASSERT_TRUE(doc->removeLight(0));
    const int steps = doc->undoStack()->count();
    EXPECT_TRUE(fresh.apply(*studio));
    EXPECT_EQ(doc->scene().lights, rig);
    EXPECT_EQ(doc->undoStack()->count(), steps + 1);

    const auto renamed = presets->renamePreset(ui::PresetBrowser::Kind::UserMaterial,
                                               QStringLiteral("My Red"), QStringLiteral("Crimson"));
    ASSERT_TRUE(renamed) << renamed.error().toStdString();
    EXPECT_EQ(presets->find(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("My Red")), nullptr);
    const ui::PresetBrowser::Preset *crimson =
        presets->find(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("Crimson"));
    ASSERT_NE(crimson, nullptr);
    EXPECT_EQ(crimson->material.shininess, 64.5);
    EXPECT_EQ(crimson->material.name, "Crimson");
    EXPECT_FALSE(QFile::exists(
        ui::PresetBrowser::presetPath(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("My Red"))));
    // A taken name is refused.
    ASSERT_TRUE(presets->saveCurrentMaterial(QStringLiteral("Other")));
    const auto taken = presets->renamePreset(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("Other"),
                                             QStringLiteral("Crimson"));
    EXPECT_FALSE(taken);
    EXPECT_TRUE(taken.error().contains(QStringLiteral("exists"))) << taken.error().toStdString();

    // Export, delete, import back: the same values.
    const QString exported = path(QStringLiteral("crimson.json"));
    ASSERT_TRUE(
        presets->exportPreset(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("Crimson"), exported));
    ASSERT_TRUE(presets->deletePreset(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("Crimson")));
    EXPECT_EQ(presets->find(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("Crimson")), nullptr);
    const auto imported = presets->importPresetFile(exported);
    ASSERT_TRUE(imported) << imported.error().toStdString();
    EXPECT_EQ(imported.value(), QStringLiteral("Crimson"));
    ASSERT_NE(presets->find(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("Crimson")), nullptr);
    EXPECT_EQ(presets->find(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("Crimson"))->material.ka,
              m.ka);

    // A bad preset is refused with the reason and nothing is copied in.
    const QString bad = path(QStringLiteral("bad.json"));
    writeBytes(bad, R"({"format": "phong-material", "version": 1, "material": {"ks": [-1, 0, 0]}})");
    const size_t before = presets->presets().size();
    const auto refused = presets->importPresetFile(bad);
    EXPECT_FALSE(refused);
    EXPECT_TRUE(refused.error().contains(QStringLiteral("bad.json"))) << refused.error().toStdString();
    EXPECT_EQ(presets->presets().size(), before);
}

TEST_F(Files, mtlExportAndImportKeepEveryValue)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::PresetBrowser *presets = window.fileController()->presetBrowser();
    core::Material a;
    a.name = "brass like";
    a.ka = {0.329412, 0.223529, 0.027451};
    a.kd = {0.780392, 0.568627, 0.113725};
    a.ks = {0.992157, 0.941176, 0.807843};
    a.shininess = 27.8974;
    core::Material b;
    b.name = "matte";
    b.ks = {0.0, 0.0, 0.0};
    b.shininess = 1.0 / 3.0;
    const QString file = path(QStringLiteral("mats.mtl"));
    const auto exported = ui::PresetBrowser::exportMtl({a, b}, file);
    ASSERT_TRUE(exported) << exported.error().toStdString();
    const auto imported = presets->importMtl(file);
    ASSERT_TRUE(imported) << imported.error().toStdString();
    EXPECT_EQ(imported.value(), 2);
    const auto *pa = presets->find(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("brass like"));
    const auto *pb = presets->find(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("matte"));
    ASSERT_NE(pa, nullptr);
    ASSERT_NE(pb, nullptr);
    EXPECT_EQ(pa->material, a);
    EXPECT_EQ(pb->material, b);
    // Importing again numbers the names instead of overwriting.
    const auto again = presets->importMtl(file);
    ASSERT_TRUE(again);
    EXPECT_EQ(again.value(), 2);
    EXPECT_NE(presets->find(ui::PresetBrowser::Kind::UserMaterial, QStringLiteral("matte 2")), nullptr);
}

TEST_F(Files, libraryHasTheClassicGroupsAndApplyingOneIsOneUndoStep)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::PresetBrowser *presets = window.fileController()->presetBrowser();
    int library = 0;
    for (const auto &p : presets->presets())
        library += p.kind == ui::PresetBrowser::Kind::Library;
    EXPECT_EQ(library, 29);
    QStringList groups;
    for (int i = 0; i < presets->tree()->topLevelItemCount(); ++i)
        groups << presets->tree()->topLevelItem(i)->text(0);
    EXPECT_EQ(groups.mid(0, 4), QStringList({QStringLiteral("Metals"), QStringLiteral("Gems"),
                                             QStringLiteral("Plastics"), QStringLiteral("Rubbers")}))
        << groups.join(QLatin1Char(',')).toStdString();

    ui::Document *doc = window.document();
    doc->setSelectedObject(0);
    const core::Material before = doc->scene().objects[0].material;
    QUndoStack *stack = doc->undoStack();
    const int steps = stack->count();
    ASSERT_TRUE(presets->applyLibraryMaterial(QStringLiteral("gold")));
    const core::Material gold =
        presets->find(ui::PresetBrowser::Kind::Library, QStringLiteral("gold"))->material;
    EXPECT_EQ(doc->scene().objects[0].material, gold);
    EXPECT_EQ(stack->count(), steps + 1);
    // A second apply right after is its own step, not merged into the first.
    ASSERT_TRUE(presets->applyLibraryMaterial(QStringLiteral("jade")));
    EXPECT_EQ(stack->count(), steps + 2);
    stack->undo();
    EXPECT_EQ(doc->scene().objects[0].material, gold);
    stack->undo();
    EXPECT_EQ(doc->scene().objects[0].material, before);
}

TEST_F(Files, exportMtlWritesTheSelectedObjectsMaterialNotALibraryRowLeftSelectedAndSaysWhere)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::PresetBrowser *presets = window.fileController()->presetBrowser();
    window.document()->setSelectedObject(0);
    ASSERT_TRUE(presets->applyLibraryMaterial(QStringLiteral("gold")));
    // A library row still selected, scrolled out of view.
    const auto rows = presets->tree()->findItems(QStringLiteral("red plastic"), Qt::MatchRecursive);
    ASSERT_FALSE(rows.isEmpty());
    rows.first()->setSelected(true);
    const QString file = path(QStringLiteral("out.mtl"));
    QString suggested;
    whenModal([&](QWidget *modal) {
        auto *picker = qobject_cast<QFileDialog *>(modal);
        ASSERT_NE(picker, nullptr);
        suggested = picker->selectedFiles().value(0);
        // Typed into the name box, as a user does: QFileDialog::selectFile leaves that box
        // alone once it has the focus, which happens sooner or later after the dialog shows.
        auto *name = picker->findChild<QLineEdit *>(QStringLiteral("fileNameEdit"));
        ASSERT_NE(name, nullptr);
        name->setText(file);
        static_cast<QDialog *>(picker)->accept();  // QFileDialog::accept, as the Save button
    });
    QAction *exportMtl = actionNamed(presets, QStringLiteral("Export MTL…"));
    ASSERT_NE(exportMtl, nullptr);
    exportMtl->trigger();
    EXPECT_TRUE(suggested.endsWith(QStringLiteral("gold.mtl"))) << suggested.toStdString();
    const QByteArray written = readAll(file);
    EXPECT_TRUE(written.contains("newmtl gold")) << written.toStdString();
    EXPECT_FALSE(written.contains("red plastic")) << written.toStdString();
    const QString said = window.statusBar()->currentMessage();
    EXPECT_TRUE(said.contains(QStringLiteral("gold")) && said.contains(file)) << said.toStdString();
    EXPECT_EQ(dialogs.warnings(), 0);
}

TEST_F(Files, anEditedLibraryMaterialBecomesTheObjectsOwnUnderANameThatSaysSo)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    window.show();
    ui::Document *doc = window.document();
    doc->setSelectedObject(0);
    // The default ball is "red plastic", a library name: recoloured, it is no longer that.
    auto *material = window.findChild<ui::MaterialPanel *>();
    ASSERT_NE(material, nullptr);
    QDoubleSpinBox *kd = material->strengthControl(1)->spinBox();
    kd->setFocus();
    kd->selectAll();
    QTest::keyClicks(kd, QStringLiteral("0.3"));
    QTest::keyClick(kd, Qt::Key_Return);
    EXPECT_EQ(doc->scene().objects[0].material.name, "red plastic (edited)");
    EXPECT_EQ(material->nameControl()->text(), QStringLiteral("red plastic (edited)"));
    // A second edit keeps the name; applying gold and editing it gives "gold (edited)".
    kd->selectAll();
    QTest::keyClicks(kd, QStringLiteral("0.4"));
    QTest::keyClick(kd, Qt::Key_Return);
    EXPECT_EQ(doc->scene().objects[0].material.name, "red plastic (edited)");
    ASSERT_TRUE(window.fileController()->presetBrowser()->applyLibraryMaterial(QStringLiteral("gold")));
    core::Material m = doc->scene().objects[0].material;
    m.km = core::Color(0.5);
    ASSERT_TRUE(doc->setMaterial(0, m));
    EXPECT_EQ(doc->scene().objects[0].material.name, "gold (edited)");
    // Undo gives back the library material under its own name; a name the user gives stays.
    doc->undoStack()->undo();
    EXPECT_EQ(doc->scene().objects[0].material.name, "gold");
    m.name = "my gold";
    ASSERT_TRUE(doc->setMaterial(0, m));
    EXPECT_EQ(doc->scene().objects[0].material.name, "my gold");
}

TEST_F(Files, exportImageRemembersItsSettingsAndSaysWhereItSaved)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    showAndWaitForGl(window);
    QAction *exportAction = actionNamed(&window, QStringLiteral("&Export Image…"));
    ASSERT_NE(exportAction, nullptr);
    const QString file = path(QStringLiteral("remembered.png"));
    const auto fill = [&](QWidget *modal, bool global) {
        auto *dialog = qobject_cast<ui::ExportDialog *>(modal);
        ASSERT_NE(dialog, nullptr);
        dialog->findChildren<QLineEdit *>(Qt::FindDirectChildrenOnly).value(0)->setText(file);
        const auto spins = dialog->findChildren<QSpinBox *>(Qt::FindDirectChildrenOnly);
        ASSERT_GE(spins.size(), 3);
        spins[0]->setValue(123);  // width
        spins[1]->setValue(77);   // height
        spins[2]->setValue(4);    // paths per pixel
        auto *illumination = dialog->illuminationControl();
        illumination->setCurrentIndex(global ? 1 : 0);
        for (QComboBox *box : dialog->findChildren<QComboBox *>(Qt::FindDirectChildrenOnly))
            if (box != illumination && box->findData(2) >= 0)
                box->setCurrentIndex(box->findData(2));  // 2× multisampling
        dialog->accept();
    };
    whenModal([&](QWidget *modal) { fill(modal, false); });
    exportAction->trigger();
    EXPECT_EQ(QImageReader(file).size(), QSize(123, 77));
    QString said = window.statusBar()->currentMessage();
    EXPECT_TRUE(said.contains(QStringLiteral("Saved 123×77")) && said.contains(file)) << said.toStdString();
    // The next time it opens with those settings (the settings store, so a new editor too).
    ui::ExportSettings seen;
    whenModal([&](QWidget *modal) {
        auto *dialog = qobject_cast<ui::ExportDialog *>(modal);
        ASSERT_NE(dialog, nullptr);
        seen = dialog->settings();
        dialog->reject();
    });
    exportAction->trigger();
    EXPECT_EQ(seen.path, file);
    EXPECT_EQ(seen.width, 123);
    EXPECT_EQ(seen.height, 77);
    EXPECT_EQ(seen.samples, 2);
    EXPECT_FALSE(seen.global);
    // Global illumination (path traced) from the same dialog, and the line says so.
    QFile::remove(file);
    whenModal([&](QWidget *modal) { fill(modal, true); });
    exportAction->trigger();
    EXPECT_EQ(QImageReader(file).size(), QSize(123, 77));
    said = window.statusBar()->currentMessage();
    EXPECT_TRUE(said.contains(QStringLiteral("global illumination, 4 paths per pixel"))) << said.toStdString();
    EXPECT_TRUE(ui::loadExportSettings({}).global);
    EXPECT_EQ(dialogs.warnings(), 0);
}

TEST_F(Files, theViewportKeepsItsObjectsWhileTheExportDialogIsOpen)
{
    DialogRecorder dialogs;
    ui::MainWindow window(nullptr, ui::ViewportHost::Widget);
    showAndWaitForGl(window);
    auto *surface = window.viewport()->findChild<QOpenGLWidget *>();
    ASSERT_NE(surface, nullptr);
    // The default scene's soft shadow accumulates over many frames: compare once it is in.
    ASSERT_NO_FATAL_FAILURE(gltest::settle(*window.viewport()));
    const QImage before = surface->grabFramebuffer();
    const auto differing = [&](const QImage &a) {
        int n = 0;
        for (int y = 0; y < a.height(); y += 2)
            for (int x = 0; x < a.width(); x += 2) {
                const QColor p = a.pixelColor(x, y), q = before.pixelColor(x, y);
                n += std::abs(p.red() - q.red()) + std::abs(p.green() - q.green()) + std::abs(p.blue() - q.blue()) > 6;
            }
        return n;
    };
    int changed = -1;
    whenModal([&](QWidget *modal) {
        QTest::qWait(300);  // a frame or two with the dialog up
        changed = differing(surface->grabFramebuffer());
        modal->close();
    });
    QAction *exportAction = actionNamed(&window, QStringLiteral("&Export Image…"));
    ASSERT_NE(exportAction, nullptr);
    exportAction->trigger();
    EXPECT_EQ(changed, 0) << "the viewport drew another picture while the dialog was open";
}

TEST_F(Files, aSoftShadowExportReportsEachPassAndTheSamePicture)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    showAndWaitForGl(window);
    core::Scene scene = window.document()->scene();
    for (core::Light &l : scene.lights)
        if (l.type == core::LightType::Point) {
            l.shadows = true;
            l.radius = 0.4;
        }
    window.document()->setScene(scene);
    const ui::Outcome<core::Image> plain = window.viewport()->renderToImage(64, 48, 1);
    ASSERT_TRUE(plain) << plain.error().toStdString();
    int calls = 0, last = 0, total = 0;
    const ui::Outcome<core::Image> watched = window.viewport()->renderToImage(64, 48, 1, [&](int done, int all) {
        ++calls;
        last = done;
        total = all;
    });
    ASSERT_TRUE(watched) << watched.error().toStdString();
    EXPECT_GT(total, 1);
    EXPECT_EQ(calls, total);
    EXPECT_EQ(last, total);
    EXPECT_TRUE(plain.value().rgba == watched.value().rgba);
}

TEST_F(Files, thumbnailsAreRenderedSpheresAndCachedPerMaterial)
{
    core::Material red;
    red.ka = {0.0, 0.0, 0.0};
    red.kd = {0.9, 0.0, 0.0};
    red.ks = {0.0, 0.0, 0.0};
    const QImage image = ui::PresetBrowser::renderThumbnail(red, 64);
    ASSERT_EQ(image.size(), QSize(64, 64));
    const QColor centre = image.pixelColor(32, 32);
    EXPECT_GT(centre.red(), 40);
    EXPECT_EQ(centre.green(), 0);
    EXPECT_EQ(centre.alpha(), 255);
    EXPECT_EQ(image.pixelColor(0, 0).alpha(), 0);  // background outside the sphere

    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::PresetBrowser *presets = window.fileController()->presetBrowser();
    const QDeadlineTimer deadline(120000);
    while (presets->pendingThumbnails() > 0 && !deadline.hasExpired())
        QTest::qWait(50);
    EXPECT_EQ(presets->pendingThumbnails(), 0);
    const core::Material gold =
        presets->find(ui::PresetBrowser::Kind::Library, QStringLiteral("gold"))->material;
    const QImage cached = presets->thumbnail(gold);
    ASSERT_FALSE(cached.isNull());
    EXPECT_EQ(cached, ui::PresetBrowser::renderThumbnail(gold, 64));
    EXPECT_FALSE(presets->tree()->topLevelItem(0)->child(0)->icon(0).isNull());
}

TEST_F(Files, bunnyLoadsOnTheWorkerAddsAFileObjectAndTheCameraFramesIt)
{
    ASSERT_TRUE(QFile::exists(kBunny)) << "glmark2-data is needed";
    // The model as the file has it, framed alone (the normalise step is off; importplacement
    // has its own test in viewing_test).
    ui::editorSettings()->setValue(QLatin1String(ui::kNormaliseImportsKey), false);
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::ModelLoader *loader = window.fileController()->modelLoader();
    const size_t objectsBefore = window.document()->scene().objects.size();
    QSignalSpy spy(loader, &ui::ModelLoader::finished);
    ASSERT_TRUE(loader->importModel(kBunny));
    EXPECT_TRUE(loader->busy());
    EXPECT_FALSE(loader->importModel(kBunny));  // one load at a time, and it says so
    EXPECT_EQ(dialogs.warnings(), 1);
    ASSERT_TRUE(waitForLoader(loader, spy))
        << (spy.isEmpty() ? "" : spy.last().at(1).toString().toStdString());
    EXPECT_EQ(dialogs.warnings(), 1);

    const core::Scene &scene = window.document()->scene();
    ASSERT_EQ(scene.objects.size(), objectsBefore + 1);
    const core::Object &bunny = scene.objects.back();
    EXPECT_EQ(bunny.geometry.kind, core::GeometryKind::File);
    EXPECT_EQ(bunny.geometry.file, kBunny.toStdString());  // absolute: the scene is untitled
    ASSERT_EQ(window.document()->objectMeshes().size(), scene.objects.size());
    ASSERT_NE(window.document()->objectMeshes().back(), nullptr);
    const core::Mesh &mesh = *window.document()->objectMeshes().back();
    ASSERT_FALSE(mesh.positions.empty());
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto &p : mesh.positions) {
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
    }
    const glm::dvec3 centre = 0.5 * (lo + hi);
    EXPECT_NEAR(glm::length(scene.camera.target - centre), 0.0, 1e-6 * glm::length(hi - lo));
    // Every corner of the bounds is in front of the camera and inside the field of view.
    const glm::dmat4 vp =
        core::projectionMatrix(scene.camera, 1.0, 1e-3, 1e6) * core::viewMatrix(scene.camera);
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 c((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
        const glm::dvec4 clip = vp * glm::dvec4(c, 1.0);
        ASSERT_GT(clip.w, 0.0);
        EXPECT_LE(std::abs(clip.y / clip.w), 1.0);
        EXPECT_LE(std::abs(clip.x / clip.w), 1.0);
    }
}

TEST_F(Files, garbageModelShowsTheFileAndReasonAndKeepsThePreviousScene)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::ModelLoader *loader = window.fileController()->modelLoader();
    const QString bad = path(QStringLiteral("garbage.obj"));
    QByteArray bytes;
    for (int i = 0; i < 4096; ++i)
        bytes.append(char((i * 7919 + 13) & 0xff));
    writeBytes(bad, bytes);
    const core::Scene before = window.document()->scene();
    QSignalSpy spy(loader, &ui::ModelLoader::finished);
    ASSERT_TRUE(loader->importModel(bad));
    EXPECT_FALSE(waitForLoader(loader, spy));
    ASSERT_EQ(spy.size(), 1);
    EXPECT_EQ(dialogs.warnings(), 1);
    EXPECT_TRUE(dialogs.requests.back().text.contains(QStringLiteral("garbage.obj")))
        << dialogs.requests.back().text.toStdString();
    EXPECT_EQ(window.document()->scene(), before);

    // A scene naming the bad model does not open; the scene before stays.
    core::Scene withModel = core::ballScene();
    withModel.objects[0].geometry.kind = core::GeometryKind::File;
    withModel.objects[0].geometry.file = "garbage.obj";
    const QString sceneFile = path(QStringLiteral("withmodel.json"));
    ASSERT_TRUE(core::saveSceneFile(withModel, sceneFile.toStdString()).ok());
    ASSERT_TRUE(window.fileController()->openScene(sceneFile));
    EXPECT_FALSE(waitForLoader(loader, spy));
    EXPECT_EQ(dialogs.warnings(), 2);
    EXPECT_EQ(window.document()->scene(), before);
    EXPECT_NE(window.fileController()->currentPath(), QFileInfo(sceneFile).absoluteFilePath());
}

TEST_F(Files, cancelledLoadChangesNothingAndSaysNothing)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    ui::ModelLoader *loader = window.fileController()->modelLoader();
    const core::Scene before = window.document()->scene();
    QSignalSpy spy(loader, &ui::ModelLoader::finished);
    ASSERT_TRUE(loader->importModel(kBunny));
    ASSERT_NE(loader->progressDialog(), nullptr);
    const QList<QPushButton *> buttons = loader->progressDialog()->findChildren<QPushButton *>();
    ASSERT_EQ(buttons.size(), 1);
    buttons.front()->click();  // the dialog's Cancel button, as the user presses it
    EXPECT_FALSE(waitForLoader(loader, spy));
    ASSERT_EQ(spy.size(), 1);
    EXPECT_EQ(spy.last().at(1).toString(), QStringLiteral("cancelled"));
    EXPECT_EQ(window.document()->scene(), before);
    EXPECT_EQ(dialogs.requests.size(), 0u);
    EXPECT_EQ(loader->progressDialog(), nullptr);
}

TEST_F(Files, modelAboveTheSizeCapIsRefusedUnlessLoadAnywayIsTicked)
{
    DialogRecorder dialogs;
    ui::editorSettings()->setValue(QString::fromLatin1(ui::kMaxModelBytesKey), 1000);
    ui::MainWindow window;
    ui::ModelLoader *loader = window.fileController()->modelLoader();
    const size_t before = window.document()->scene().objects.size();
    QSignalSpy spy(loader, &ui::ModelLoader::finished);
    dialogs.answers = {{QMessageBox::Ok, false}};
    ASSERT_TRUE(loader->importModel(kBunny));
    EXPECT_FALSE(waitForLoader(loader, spy));
    ASSERT_EQ(dialogs.requests.size(), 1u);
    EXPECT_FALSE(dialogs.requests[0].checkBoxText.isEmpty());
    EXPECT_TRUE(dialogs.requests[0].text.contains(QStringLiteral("bunny.obj")));
    EXPECT_EQ(window.document()->scene().objects.size(), before);

    dialogs.answers = {{QMessageBox::Ok, true}};  // "Load anyway" ticked
    ASSERT_TRUE(loader->importModel(kBunny));
    EXPECT_TRUE(waitForLoader(loader, spy));
    EXPECT_EQ(window.document()->scene().objects.size(), before + 1);
}

TEST_F(Files, exportAt4096x4096HasThatSize)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    showAndWaitForGl(window);
    ui::ExportSettings s;
    s.path = path(QStringLiteral("big.png"));
    s.width = 4096;
    s.height = 4096;
    ui::Outcome<> exported = ui::exportImage(window.viewport(), *window.document(), s);
    ASSERT_TRUE(exported) << exported.error().toStdString();
    EXPECT_EQ(QImageReader(s.path).size(), QSize(4096, 4096));
    s.width = ui::kMaxExportSide + 1;
    EXPECT_FALSE(ui::exportImage(window.viewport(), *window.document(), s));
}

TEST_F(Files, transparentExportHasAlphaZeroOffTheObjectAnd255OnIt)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    showAndWaitForGl(window);
    core::Scene scene = core::ballScene();
    scene.objects.resize(1);
    scene.objects[0].geometry.kind = core::GeometryKind::Sphere;
    scene.objects[0].transform = core::Transform {};
    scene.camera = core::Camera {};  // sphere of radius 1 at the origin, seen from z = 4
    window.document()->setScene(scene);
    ui::ExportSettings s;
    s.path = path(QStringLiteral("alpha.png"));
    s.width = 96;
    s.height = 64;
    s.samples = 4;
    s.transparent = true;
    ui::Outcome<> exported = ui::exportImage(window.viewport(), *window.document(), s);
    ASSERT_TRUE(exported) << exported.error().toStdString();
    const QImage image(s.path);
    ASSERT_EQ(image.size(), QSize(96, 64));
    ASSERT_TRUE(image.hasAlphaChannel());
    EXPECT_EQ(qAlpha(image.pixel(0, 0)), 0);
    EXPECT_EQ(qAlpha(image.pixel(95, 63)), 0);
    EXPECT_EQ(qAlpha(image.pixel(48, 32)), 255);
    // The same export without transparency is opaque everywhere.
    s.transparent = false;
    ASSERT_TRUE(ui::exportImage(window.viewport(), *window.document(), s));
    EXPECT_EQ(qAlpha(QImage(s.path).pixel(0, 0)), 255);
}

/// CONTRACT §3 from File → Export Image: a .pfm holds the pixel means before the clamp and the
/// encoding, so where nothing clips its encoding is the .png of the same export, and an
/// overexposed surface keeps its value above 1 (the .png's 255).
TEST_F(Files, aPfmExportHoldsTheUnclampedMeansWhichThePngEncodesWhereNothingClips)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    showAndWaitForGl(window);
    core::Scene scene = core::ballScene();
    scene.encoding = core::Encoding::Srgb;
    window.document()->setScene(scene);
    ui::ExportSettings s;
    s.width = 96;
    s.height = 64;
    s.samples = 4;
    for (const double ka : {0.0, 20.0}) {  // 20: the ball's ambient term alone is far above 1
        core::Scene lit = scene;
        lit.objects[0].material.ka = core::Color(ka);
        window.document()->setScene(lit);
        s.path = path(QStringLiteral("means.pfm"));
        ui::Outcome<> exported = ui::exportImage(window.viewport(), *window.document(), s);
        ASSERT_TRUE(exported) << exported.error().toStdString();
        s.path = path(QStringLiteral("means.png"));
        exported = ui::exportImage(window.viewport(), *window.document(), s);
        ASSERT_TRUE(exported) << exported.error().toStdString();
        const core::Result<core::FloatImage> pfm = core::readPfmFile(path(QStringLiteral("means.pfm")).toStdString());
        ASSERT_TRUE(pfm.ok()) << pfm.error().message();
        const QImage png = QImage(s.path).convertToFormat(QImage::Format_RGB888);
        ASSERT_EQ(pfm.value().width, 96);
        ASSERT_EQ(png.size(), QSize(96, 64));
        size_t over = 0, unclipped = 0;
        for (int j = 0; j < 64; ++j)
            for (int i = 0; i < 96; ++i)
                for (int c = 0; c < 3; ++c) {
                    const double v = pfm.value().data[(size_t(j) * 96 + size_t(i)) * 3 + size_t(c)];
                    const int byte = png.constScanLine(j)[i * 3 + c];
                    over += v > 1.5 ? 1 : 0;
                    if (v > 1.0) {
                        EXPECT_EQ(byte, 255) << "pixel " << i << ", " << j;
                        continue;
                    }
                    ++unclipped;
                    EXPECT_NEAR(255.0 * core::encodeChannel(v, scene.encoding), double(byte), 1.0)
                        << "ka " << ka << ", pixel " << i << ", " << j;
                }
        EXPECT_GT(unclipped, size_t(1000));
        if (ka > 0.0) {
            EXPECT_GT(over, size_t(300)) << "the overexposed ball keeps its linear value";
        }
    }
}

/// The global export's .pfm: PathTracer::meanRadiance of the same render, unclamped.
TEST_F(Files, aGlobalPfmExportHoldsThePathTracersUnclampedMeans)
{
    core::Scene scene = core::ballScene();
    scene.objects[0].material.ka = core::Color(20.0);
    ui::Document document;
    document.setScene(scene);
    ui::ExportSettings s;
    s.path = path(QStringLiteral("global.pfm"));
    s.width = 32;
    s.height = 24;
    s.global = true;
    s.paths = 4;
    const ui::Outcome<QString> exported = ui::exportGlobalImage(document, s, nullptr);
    ASSERT_TRUE(exported) << exported.error().toStdString();
    const core::Result<core::FloatImage> pfm = core::readPfmFile(s.path.toStdString());
    ASSERT_TRUE(pfm.ok()) << pfm.error().message();
    core::Scene global = scene;
    global.illumination.model = core::IlluminationModel::Global;
    core::PathTraceOptions po;
    po.width = 32;
    po.height = 24;
    po.samples = 4;
    core::PathTracer tracer(global, po);
    for (int k = 0; k < 4; ++k)
        ASSERT_TRUE(tracer.pass());
    const std::vector<double> &mean = tracer.meanRadiance();
    ASSERT_EQ(pfm.value().data.size(), mean.size());
    size_t over = 0;
    for (size_t k = 0; k < mean.size(); ++k) {
        EXPECT_EQ(pfm.value().data[k], float(mean[k])) << "value " << k;
        over += mean[k] > 1.5 ? 1 : 0;
    }
    EXPECT_GT(over, size_t(30));
}

TEST_F(Files, pngMetadataHoldsTheSceneJsonWhichParsesBack)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    showAndWaitForGl(window);
    core::Material m = window.document()->scene().objects[0].material;
    m.shininess = 123.0;
    ASSERT_TRUE(window.document()->setMaterial(0, m));
    ui::ExportSettings s;
    s.path = path(QStringLiteral("meta.png"));
    s.width = 40;
    s.height = 30;
    ui::Outcome<> exported = ui::exportImage(window.viewport(), *window.document(), s);
    ASSERT_TRUE(exported) << exported.error().toStdString();
    QImageReader reader(s.path);
    const QString json = reader.text(QString::fromLatin1(ui::kSceneTextKey));
    ASSERT_FALSE(json.isEmpty());
    const auto parsed = core::parseScene(json.toStdString(), "meta.png");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message();
    EXPECT_EQ(parsed.value(), window.document()->scene());
}

TEST_F(Files, everyWritableFormatExportsAndTransparencyNeedsAnAlphaFormat)
{
    core::Image image(6, 4);
    const QList<QByteArray> formats = ui::writableImageFormats();
    ASSERT_TRUE(formats.contains("png"));
    ASSERT_TRUE(formats.contains("jpeg"));
    for (const QByteArray &f : formats) {
        const QString file = path(QStringLiteral("out.") + QString::fromLatin1(f));
        ui::ImageWriteOptions o;
        o.format = f;
        const ui::Outcome<> written = ui::writeImageFile(image, file, o);
        EXPECT_TRUE(written) << f.toStdString() << ": " << written.error().toStdString();
        o.transparent = true;
        EXPECT_EQ(ui::writeImageFile(image, file, o).ok(), ui::formatSupportsAlpha(f)) << f.toStdString();
    }
}

TEST_F(Files, droppedSceneOpensAndDroppedMaterialPresetIsImportedAndApplied)
{
    DialogRecorder dialogs;
    ui::MainWindow window;
    core::Scene scene = core::ballScene();
    scene.background = {0.3, 0.2, 0.1};
    const QString sceneFile = path(QStringLiteral("dropped.json"));
    ASSERT_TRUE(core::saveSceneFile(scene, sceneFile.toStdString()).ok());
    const auto drop = [&](const QString &file) {
        QMimeData mime;
        mime.setUrls({QUrl::fromLocalFile(file)});
        QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
        enter.ignore();  // only the window's handler may accept it
        QApplication::sendEvent(&window, &enter);
        EXPECT_TRUE(enter.isAccepted());
        QDropEvent dropEvent(QPointF(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(&window, &dropEvent);
    };
    drop(sceneFile);
    EXPECT_EQ(window.document()->scene(), scene);
    EXPECT_EQ(window.fileController()->currentPath(), QFileInfo(sceneFile).absoluteFilePath());

    core::Material m;
    m.name = "dropped red";
    m.kd = {0.8, 0.1, 0.1};
    const QString presetFile = path(QStringLiteral("red.json"));
    ASSERT_TRUE(core::saveMaterialPresetFile(m, presetFile.toStdString()).ok());
    window.document()->setSelectedObject(0);
    drop(presetFile);
    EXPECT_EQ(window.document()->scene().objects[0].material, m);
    EXPECT_NE(window.fileController()->presetBrowser()->find(ui::PresetBrowser::Kind::UserMaterial,
                                                             QStringLiteral("dropped red")),
              nullptr);

    const QString unknown = path(QStringLiteral("notes.txt"));
    writeBytes(unknown, "hello");
    drop(unknown);
    EXPECT_EQ(dialogs.warnings(), 1);
    EXPECT_TRUE(dialogs.requests.back().text.contains(QStringLiteral("notes.txt")));
}

}  // namespace

int main(int argc, char **argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    if (::testing::GTEST_FLAG(list_tests))
        return RUN_ALL_TESTS();                // test discovery needs no display
    QStandardPaths::setTestModeEnabled(true);  // presets, recovery and settings in a test location
    QSurfaceFormat::setDefaultFormat(ui::Viewport::requestedFormat());
    QApplication app(argc, argv);
    // One name per process: ctest may run these tests in parallel, each in its own process,
    // and they must not share presets, recovery file or settings.
    QCoreApplication::setApplicationName(
        QStringLiteral("phong-files-test-%1").arg(QCoreApplication::applicationPid()));
    ui::setEditorSettingsApplication(QCoreApplication::applicationName());
    const int status = RUN_ALL_TESTS();
    QFile::remove(ui::editorSettings()->fileName());
    return status;
}
