// The editor's state owner: laws that need Qt but no window and no GL (label "editing";
// links phong_ui_editing only).
#include "ui/editing/document.h"

#include <QCoreApplication>
#include <QSignalSpy>
#include <QUndoStack>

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

/// A scene whose first object is a File model with a (small) mesh, and its mesh set.
core::Scene sceneWithModel(core::MeshList &meshes)
{
    core::Scene scene = core::ballScene();
    scene.objects.resize(1);
    scene.objects[0].geometry.kind = core::GeometryKind::File;
    scene.objects[0].geometry.file = "model.obj";
    meshes = core::shareMeshes({core::makeSphere(32)});
    return scene;
}

TEST(Document, undoStepsShareTheOneMeshSetAndUndoPutsBackThatVerySet)
{
    ui::Document doc;
    core::MeshList meshes;
    const core::Scene scene = sceneWithModel(meshes);
    doc.setScene(scene, {}, meshes);
    const core::MeshSet loaded = doc.meshSet();
    ASSERT_TRUE(loaded);
    ASSERT_EQ(loaded->size(), 1u);
    EXPECT_EQ(loaded->front(), meshes.front());  // the handle itself, not a copy

    // Value edits keep the set: the same pointer, and no step holds a copy of it.
    core::Material m = doc.scene().objects[0].material;
    m.shininess = 77.0;
    ASSERT_TRUE(doc.setMaterial(0, m));
    EXPECT_EQ(doc.meshSet(), loaded);
    const long holders = loaded.use_count();

    // Two structural steps (add, then remove a builtin): each holds sets by pointer. The
    // loaded set is shared by the first step's "before" and the document — not copied.
    ASSERT_EQ(doc.addObject(core::GeometryKind::Sphere), 1);
    const core::MeshSet grown = doc.meshSet();
    ASSERT_TRUE(grown);
    EXPECT_NE(grown, loaded);
    EXPECT_EQ(grown->size(), 2u);
    EXPECT_EQ(loaded.use_count(), holders);  // the document let go, the add step took it: same count
    ASSERT_TRUE(doc.removeObject(1));
    const core::MeshSet shrunk = doc.meshSet();
    EXPECT_EQ(grown.use_count(), 3);  // `grown`, and the two steps that name it (after add, before remove)

    // Undo puts back the very sets, no copies: identity, not equal contents.
    doc.undoStack()->undo();
    EXPECT_EQ(doc.meshSet(), grown);
    doc.undoStack()->undo();
    EXPECT_EQ(doc.meshSet(), loaded);
    doc.undoStack()->redo();
    EXPECT_EQ(doc.meshSet(), grown);
    doc.undoStack()->redo();
    EXPECT_EQ(doc.meshSet(), shrunk);
}

TEST(Document, aSceneWithoutModelsHoldsNoMeshSet)
{
    ui::Document doc;
    EXPECT_FALSE(doc.meshSet());
    EXPECT_TRUE(doc.objectMeshes().empty());
    ASSERT_EQ(doc.addObject(core::GeometryKind::Cube), int(core::defaultScene().objects.size()));
    EXPECT_FALSE(doc.meshSet());  // builtins need no mesh list
    core::MeshList meshes;
    const core::Scene scene = sceneWithModel(meshes);
    doc.setScene(scene, {}, meshes);
    const core::MeshSet held = doc.meshSet();
    QSignalSpy replaced(&doc, &ui::Document::sceneReplaced);
    doc.setSceneSharing(scene, {}, held);  // the same scene and the same set: no change
    EXPECT_EQ(replaced.count(), 0);
    doc.setScene(scene, {}, meshes);  // equal meshes, a new set: a replacement
    EXPECT_EQ(replaced.count(), 1);
    EXPECT_NE(doc.meshSet(), held);
}

TEST(Document, addingOrRemovingAnObjectKeepsEveryOtherMeshHandleAndCopiesNoMesh)
{
    ui::Document doc;
    core::Scene scene = core::ballScene();
    scene.objects.resize(3);
    for (size_t i = 0; i < 3; ++i) {
        scene.objects[i].geometry.kind = core::GeometryKind::File;
        scene.objects[i].geometry.file = "model" + std::to_string(i) + ".obj";
    }
    const core::MeshList meshes =
        core::shareMeshes({core::makeSphere(8), core::makeCube(), core::makeSphere(16)});
    doc.setScene(scene, {}, meshes);
    ASSERT_EQ(doc.objectMeshes(), meshes);

    // Add: the three handles stay at their indices, the builtin gets none.
    ASSERT_EQ(doc.addObject(core::GeometryKind::Cube), 3);
    ASSERT_EQ(doc.objectMeshes().size(), 4u);
    for (size_t i = 0; i < 3; ++i)
        EXPECT_EQ(doc.objectMeshes()[i], meshes[i]) << i;
    EXPECT_EQ(doc.objectMeshes()[3], nullptr);
    // Remove the first: the others move down one index, the same handles.
    ASSERT_TRUE(doc.removeObject(0));
    ASSERT_EQ(doc.objectMeshes().size(), 3u);
    EXPECT_EQ(doc.objectMeshes()[0], meshes[1]);
    EXPECT_EQ(doc.objectMeshes()[1], meshes[2]);
    // Undo puts back the very handles, at their first indices.
    doc.undoStack()->undo();
    EXPECT_EQ(doc.objectMeshes().size(), 4u);
    EXPECT_EQ(doc.objectMeshes()[0], meshes[0]);
    doc.undoStack()->undo();
    EXPECT_EQ(doc.objectMeshes(), meshes);
}

}  // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
