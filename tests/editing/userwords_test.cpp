// The editor's words for a scene path (ui/editing/userwords.h). The law: every key the scene
// reader reads (core::sceneFieldKeys(), from the reader's own schema) has an entry in the
// words table, so a field added to the format cannot reach the status bar as a raw key.
#include "core/io/sceneio.h"
#include "core/model/scene.h"
#include "ui/editing/userwords.h"

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QString>

#include <algorithm>
#include <string>
#include <vector>

TEST(UserWords, everyKeyTheSceneReaderReadsHasWords)
{
    const std::vector<std::string> keys = core::sceneFieldKeys();
    // The walk reaches every level: the header, the camera, a light's last fields, a material's.
    for (const char *known : {"format", "eye", "cutoffDeg", "angularDiameterDeg", "shadows", "km", "segments",
                              "castsShadows", "bounces"})
        EXPECT_NE(std::find(keys.begin(), keys.end(), known), keys.end()) << known;
    for (const std::string &key : keys)
        EXPECT_FALSE(ui::fieldWords(QString::fromStdString(key)).isEmpty())
            << "no words for \"" << key << "\"";
}

TEST(UserWords, aKeyTheTableLacksHasNoWords)
{
    EXPECT_TRUE(ui::fieldWords(QStringLiteral("noSuchField")).isEmpty());
    const core::Scene scene = core::ballScene();
    EXPECT_EQ(ui::describeScenePath("noSuchField", scene), QStringLiteral("noSuchField"));
}

TEST(UserWords, pathsOfTheShadowAndGlobalFieldsAreInThePanelsWords)
{
    const core::Scene scene = core::ballScene();
    ASSERT_FALSE(scene.lights.empty());
    ASSERT_FALSE(scene.objects.empty());
    const QString light = ui::describeScenePath("lights[0].angularDiameterDeg", scene);
    EXPECT_TRUE(light.startsWith(QStringLiteral("light \""))) << light.toStdString();
    EXPECT_TRUE(light.endsWith(ui::fieldWords(QStringLiteral("angularDiameterDeg")))) << light.toStdString();
    const QString km = ui::describeScenePath("objects[0].material.km[1]", scene);
    EXPECT_TRUE(km.endsWith(ui::fieldWords(QStringLiteral("km")) + QStringLiteral(" y"))) << km.toStdString();
    EXPECT_EQ(ui::describeScenePath("illumination.bounces", scene),
              ui::fieldWords(QStringLiteral("bounces")));
    EXPECT_EQ(ui::describeScenePath("camera.fovYDeg", scene), ui::fieldWords(QStringLiteral("fovYDeg")));
}

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
