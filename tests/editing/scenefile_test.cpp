// ui::SceneFile, the document's file without the window's menus: saving (atomic, relative
// model paths rebased), the modified flag and title, the unsaved-changes prompt, the recent
// files, opening a bad file, and the crash-recovery file. No GL: Qt's offscreen platform, a
// bare QMainWindow, every box answered by the dialog hook.
#include "core/io/sceneio.h"
#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"
#include "ui/editing/modelloader.h"
#include "ui/editing/scenefile.h"
#include "ui/editing/settings.h"

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QMainWindow>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <vector>

namespace {

class SceneFileTest : public testing::Test
{
protected:
    void SetUp() override
    {
        ui::SceneFile::clearRecentFiles();
        ui::setDialogHook([this](const ui::DialogRequest &r) {
            requests.push_back(r);
            return ui::DialogAnswer {answer, false};
        });
    }
    void TearDown() override { ui::setDialogHook({}); }

    QString path(const QString &name) const { return dir.filePath(name); }
    core::Material shinier() const
    {
        core::Material m = document.scene().objects[0].material;
        m.shininess += 10.0;
        return m;
    }

    QTemporaryDir dir;
    std::vector<ui::DialogRequest> requests;
    QMessageBox::StandardButton answer = QMessageBox::Ok;
    QMainWindow window;
    ui::Document document;
    ui::ModelLoader loader {&document, &window};
    ui::SceneFile file {&document, &loader, &window};
};

TEST_F(SceneFileTest, anEditMarksTheSceneModifiedAndSaveAsWritesItAndClearsTheMark)
{
    EXPECT_FALSE(file.isModified());
    EXPECT_EQ(window.windowTitle(), QStringLiteral("Untitled[*] — Phong Editor"));
    ASSERT_TRUE(document.setMaterial(0, shinier()));
    EXPECT_TRUE(file.isModified());
    EXPECT_TRUE(window.isWindowModified());

    ASSERT_TRUE(file.saveAs(path(QStringLiteral("a.json"))));
    EXPECT_FALSE(file.isModified());
    EXPECT_FALSE(window.isWindowModified());
    EXPECT_EQ(file.currentPath(), path(QStringLiteral("a.json")));
    EXPECT_EQ(window.windowTitle(), QStringLiteral("a.json[*] — Phong Editor"));
    const core::Result<core::Scene> back = core::readSceneFile(path(QStringLiteral("a.json")).toStdString());
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_EQ(back.value(), document.scene());
    EXPECT_EQ(file.recentFiles().value(0), path(QStringLiteral("a.json")));
    EXPECT_TRUE(requests.empty());
}

TEST_F(SceneFileTest, saveAsElsewhereRebasesRelativeModelPathsSoTheyNameTheSameFile)
{
    QDir(dir.path()).mkpath(QStringLiteral("old/models"));
    QDir(dir.path()).mkpath(QStringLiteral("new"));
    core::Scene scene = core::ballScene();
    scene.objects[0].geometry.kind = core::GeometryKind::File;
    scene.objects[0].geometry.file = "models/cat.obj";
    document.setScene(scene, path(QStringLiteral("old/scene.json")), {});
    ASSERT_EQ(file.currentPath(), path(QStringLiteral("old/scene.json")));
    const auto savedModelPath = [this](const QString &name) {
        const core::Result<core::Scene> back = core::readSceneFile(path(name).toStdString());
        EXPECT_TRUE(back.ok()) << back.error().message();
        return back.ok() ? back.value().objects[0].geometry.file : std::string();
    };

    // One folder up: still relative, through the old folder.
    ASSERT_TRUE(file.saveAs(path(QStringLiteral("up.json"))));
    EXPECT_EQ(savedModelPath(QStringLiteral("up.json")), "old/models/cat.obj");
    EXPECT_EQ(document.scene().objects[0].geometry.file,
              "old/models/cat.obj");  // the document says what the file says
    // A sibling folder: the model is outside it, so the path becomes absolute.
    ASSERT_TRUE(file.saveAs(path(QStringLiteral("new/scene.json"))));
    EXPECT_EQ(savedModelPath(QStringLiteral("new/scene.json")),
              path(QStringLiteral("old/models/cat.obj")).toStdString());
    EXPECT_FALSE(file.isModified());
}

TEST_F(SceneFileTest, aSaveThatFailsKeepsTheOldFileSaysWhyAndStaysModified)
{
    ASSERT_TRUE(file.saveAs(path(QStringLiteral("keep.json"))));
    QFile f(path(QStringLiteral("keep.json")));
    ASSERT_TRUE(f.open(QIODevice::ReadOnly));
    const QByteArray before = f.readAll();
    f.close();
    ASSERT_TRUE(document.setMaterial(0, shinier()));
    QDir(dir.path()).mkpath(QStringLiteral("folder.json"));  // a folder where the file would go
    EXPECT_FALSE(file.saveAs(path(QStringLiteral("folder.json"))));
    ASSERT_EQ(requests.size(), 1u);
    EXPECT_EQ(requests[0].title, QStringLiteral("Cannot save scene"));
    EXPECT_TRUE(requests[0].text.contains(QStringLiteral("folder.json"))) << requests[0].text.toStdString();
    EXPECT_TRUE(file.isModified());
    EXPECT_EQ(file.currentPath(), path(QStringLiteral("keep.json")));
    ASSERT_TRUE(f.open(QIODevice::ReadOnly));
    EXPECT_EQ(f.readAll(), before);
}

TEST_F(SceneFileTest, openingABadFileKeepsTheSceneAndShowsOneBoxNamingTheFile)
{
    ASSERT_TRUE(document.setMaterial(0, shinier()));
    ASSERT_TRUE(file.saveAs(path(QStringLiteral("good.json"))));
    const core::Scene before = document.scene();
    QFile bad(path(QStringLiteral("bad.json")));
    ASSERT_TRUE(bad.open(QIODevice::WriteOnly));
    bad.write(R"({"format": "phong-scene", "version": 1, "lights": [{"type": "spot", "cutoffDeg": 200}]})");
    bad.close();
    EXPECT_FALSE(file.openScene(path(QStringLiteral("bad.json"))));
    ASSERT_EQ(requests.size(), 1u);
    EXPECT_EQ(requests[0].title, QStringLiteral("Cannot open scene"));
    EXPECT_TRUE(requests[0].text.contains(QStringLiteral("bad.json"))) << requests[0].text.toStdString();
    EXPECT_EQ(document.scene(), before);
    EXPECT_EQ(file.currentPath(), path(QStringLiteral("good.json")));

    EXPECT_TRUE(file.openScene(path(QStringLiteral("good.json"))));  // a good one opens
    EXPECT_EQ(document.scene(), before);
    EXPECT_FALSE(file.isModified());
}

TEST_F(SceneFileTest, cancelOnTheUnsavedChangesPromptKeepsTheEditAndDiscardGoesOn)
{
    ASSERT_TRUE(document.setMaterial(0, shinier()));
    const core::Scene edited = document.scene();
    answer = QMessageBox::Cancel;
    EXPECT_FALSE(file.newSceneFrom(core::defaultScene()));
    ASSERT_EQ(requests.size(), 1u);
    EXPECT_EQ(requests[0].title, QStringLiteral("Unsaved changes"));
    EXPECT_EQ(document.scene(), edited);
    EXPECT_FALSE(file.closing());  // the window stays open

    answer = QMessageBox::Discard;
    EXPECT_TRUE(file.newSceneFrom(core::defaultScene()));
    EXPECT_EQ(document.scene(), core::defaultScene());
    EXPECT_FALSE(file.isModified());
    EXPECT_TRUE(file.currentPath().isEmpty());
}

TEST_F(SceneFileTest, saveOfAnUntitledSceneAsksForAPathAndACancelledPromptSavesNothing)
{
    ASSERT_TRUE(document.setMaterial(0, shinier()));
    EXPECT_FALSE(file.save());  // no prompt set: nothing to ask, nothing written
    int asked = 0;
    file.setSavePathPrompt([&] {
        ++asked;
        return asked == 1 ? QString() : path(QStringLiteral("asked.json"));
    });
    EXPECT_FALSE(file.save());
    EXPECT_TRUE(file.isModified());
    EXPECT_TRUE(file.save());
    EXPECT_EQ(asked, 2);
    EXPECT_EQ(file.currentPath(), path(QStringLiteral("asked.json")));
    EXPECT_TRUE(QFile::exists(path(QStringLiteral("asked.json"))));
}

TEST_F(SceneFileTest, recentFilesKeepTheNewestEightWithoutDuplicates)
{
    for (int i = 0; i < ui::SceneFile::kMaxRecentFiles + 2; ++i)
        ASSERT_TRUE(file.saveAs(path(QStringLiteral("s%1.json").arg(i))));
    ASSERT_TRUE(file.saveAs(path(QStringLiteral("s5.json"))));
    const QStringList recent = file.recentFiles();
    ASSERT_EQ(recent.size(), ui::SceneFile::kMaxRecentFiles);
    EXPECT_EQ(recent[0], path(QStringLiteral("s5.json")));
    EXPECT_EQ(recent[1], path(QStringLiteral("s9.json")));
    EXPECT_EQ(recent.count(path(QStringLiteral("s5.json"))), 1);
    EXPECT_FALSE(recent.contains(path(QStringLiteral("s0.json"))));
}

TEST_F(SceneFileTest, theRecoveryFileHoldsOnlyUnsavedChangesAndGoesOnSave)
{
    EXPECT_FALSE(file.writeRecovery());  // nothing unsaved: no file
    file.flushRecovery();
    EXPECT_FALSE(QFile::exists(file.recoveryPath()));
    ASSERT_TRUE(document.setMaterial(0, shinier()));
    EXPECT_TRUE(file.writeRecovery());
    file.flushRecovery();
    const core::Result<core::Scene> recovered = core::readSceneFile(file.recoveryPath().toStdString());
    ASSERT_TRUE(recovered.ok()) << recovered.error().message();
    EXPECT_EQ(recovered.value(), document.scene());
    ASSERT_TRUE(file.saveAs(path(QStringLiteral("saved.json"))));
    file.flushRecovery();
    EXPECT_FALSE(QFile::exists(file.recoveryPath()));
}

}  // namespace

int main(int argc, char **argv)
{
    // Widgets without a display, and settings and recovery files of this test's own.
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QTemporaryDir home;
    qputenv("XDG_CONFIG_HOME", home.filePath(QStringLiteral("config")).toUtf8());
    qputenv("XDG_DATA_HOME", home.filePath(QStringLiteral("data")).toUtf8());
    QApplication app(argc, argv);
    ui::setEditorSettingsApplication(QStringLiteral("scenefile_test"));
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
