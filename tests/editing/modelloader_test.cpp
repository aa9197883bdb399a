// The editor's model loader against an import that never ends (issue 16): Cancel ends the
// load and leaves the document as it was, and quitting (destroying the loader) does not wait
// for the import. PHONG_TEST_IMPORT_STALL=1 makes every import child hang (core/io/isolatedimport).
#include "ui/editing/document.h"
#include "ui/editing/modelloader.h"

#include <QApplication>
#include <QSignalSpy>
#include <QTest>
#include <QWidget>

#include <gtest/gtest.h>

namespace {

const QString kModel = QStringLiteral(PHONG_TEST_DATA_DIR "/models/tetra.obj");

TEST(ModelLoaderCancel, aHangingImportIsCancelledAndTheDocumentKept)
{
    qputenv("PHONG_TEST_IMPORT_STALL", "1");
    ui::Document doc;
    const size_t objectsBefore = doc.scene().objects.size();
    QWidget parent;
    ui::ModelLoader loader(&doc, &parent);
    QSignalSpy spy(&loader, &ui::ModelLoader::finished);
    ASSERT_TRUE(loader.importModel(kModel));
    QTest::qWait(500);  // the same import of a 4-triangle OBJ ends in milliseconds when it can
    EXPECT_TRUE(loader.busy());
    EXPECT_EQ(spy.count(), 0);
    loader.cancel();
    ASSERT_TRUE(spy.count() == 1 || spy.wait(10000));
    EXPECT_FALSE(spy.at(0).at(0).toBool());
    EXPECT_EQ(spy.at(0).at(1).toString(), QStringLiteral("cancelled"));
    EXPECT_FALSE(loader.busy());
    EXPECT_EQ(doc.scene().objects.size(), objectsBefore);
    qunsetenv("PHONG_TEST_IMPORT_STALL");
}

TEST(ModelLoaderCancel, quittingDuringAHangingImportDoesNotWaitForIt)
{
    qputenv("PHONG_TEST_IMPORT_STALL", "1");
    ui::Document doc;
    QWidget parent;
    auto *loader = new ui::ModelLoader(&doc, &parent);
    ASSERT_TRUE(loader->importModel(kModel));
    QTest::qWait(300);
    ASSERT_TRUE(loader->busy());
    delete loader;  // before the fix this waited for Assimp forever (ctest's timeout failed it)
    qunsetenv("PHONG_TEST_IMPORT_STALL");
    SUCCEED();
}

TEST(ModelLoaderCancel, withoutAHangTheModelStillLoads)
{
    ui::Document doc;
    const size_t objectsBefore = doc.scene().objects.size();
    QWidget parent;
    ui::ModelLoader loader(&doc, &parent);
    QSignalSpy spy(&loader, &ui::ModelLoader::finished);
    ASSERT_TRUE(loader.importModel(kModel));
    ASSERT_TRUE(spy.wait(30000));
    EXPECT_TRUE(spy.at(0).at(0).toBool()) << spy.at(0).at(1).toString().toStdString();
    EXPECT_EQ(doc.scene().objects.size(), objectsBefore + 1);
}

}  // namespace

int main(int argc, char **argv)
{
    // Widgets without a display (ctest lists the tests before it sets the environment).
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
