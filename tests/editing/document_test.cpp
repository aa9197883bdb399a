// The editor's state owner: laws that need Qt but no window and no GL (label "editing";
// links phong_ui_editing only).
#include "ui/editing/document.h"

#include <QCoreApplication>
#include <QSignalSpy>

#include <gtest/gtest.h>

namespace {

TEST(Document, emitsChangedOnlyWhenAValueReallyChanges)
{
    ui::Document doc;
    QSignalSpy spy(&doc, &ui::Document::changed);
    core::Material m = doc.scene().objects.at(0).material;
    EXPECT_FALSE(doc.setMaterial(0, m));  // same value: no signal
    EXPECT_EQ(spy.count(), 0);
    m.shininess = 64.0;
    EXPECT_TRUE(doc.setMaterial(0, m));
    EXPECT_EQ(spy.count(), 1);
    EXPECT_EQ(doc.scene().objects.at(0).material.shininess, 64.0);
    EXPECT_FALSE(doc.setMaterial(5, m));  // no such object
    EXPECT_FALSE(doc.setCamera(doc.scene().camera));
    doc.setScene(doc.scene(), doc.filePath());  // identical scene
    EXPECT_EQ(spy.count(), 1);
    core::Camera c = doc.scene().camera;
    c.fovYDeg = 30.0;
    EXPECT_TRUE(doc.setCamera(c));
    EXPECT_EQ(spy.count(), 2);
}

}  // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
