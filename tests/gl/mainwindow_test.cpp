// The editor window as a user drives it: open a scene (a bad one keeps the old scene), export
// an image, render the shown viewport through the export path. Needs a display (Xvfb).
#include "core/io/imageio.h"
#include "core/io/sceneio.h"
#include "support/gltestsupport.h"
#include "ui/editing/document.h"
#include "ui/mainwindow.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QMouseEvent>
#include <QTemporaryDir>
#include <QWheelEvent>

#include <gtest/gtest.h>

namespace {

TEST(MainWindow, openingABadSceneKeepsThePreviousSceneAndSaysWhy)
{
    ui::MainWindow window;
    QTemporaryDir dir;
    const QString good = dir.filePath(QStringLiteral("good.json"));
    core::Scene scene = core::ballScene();
    scene.objects[0].material.shininess = 77.0;
    ASSERT_TRUE(core::saveSceneFile(scene, good.toStdString()).ok());
    const ui::Outcome<> opened = window.openScene(good);
    ASSERT_TRUE(opened) << opened.error().toStdString();
    EXPECT_EQ(window.document()->scene(), scene);

    const QString bad = dir.filePath(QStringLiteral("bad.json"));
    QFile f(bad);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(R"({"format": "phong-scene", "version": 1, "lights": [{"type": "spot", "cutoffDeg": 200}]})");
    f.close();
    const ui::Outcome<> refused = window.openScene(bad);
    EXPECT_FALSE(refused);
    EXPECT_TRUE(refused.error().contains(QStringLiteral("bad.json"))) << refused.error().toStdString();
    EXPECT_EQ(window.document()->scene(), scene);  // unchanged
    EXPECT_FALSE(window.openScene(dir.filePath(QStringLiteral("missing.json"))));
    EXPECT_EQ(window.document()->scene(), scene);
}

TEST(MainWindow, exportedImageHasTheImageSizeIsOpaqueAndQuantizedHalvesUp)
{
    QTemporaryDir dir;
    core::Image image(5, 3);
    for (size_t k = 0; k < image.rgba.size(); k += 4) {
        image.rgba[k] = 0.5f / 255.0f + 1e-6f;  // just above a half step: rounds up to 1
        image.rgba[k + 1] = 1.0f;
        image.rgba[k + 2] = 0.0f;
        image.rgba[k + 3] = 0.0f;  // uncovered: the file is opaque all the same
    }
    const QString path = dir.filePath(QStringLiteral("out.png"));
    const ui::Outcome<> written = ui::MainWindow::writeImage(image, path);
    ASSERT_TRUE(written) << written.error().toStdString();
    const core::Result<core::Image> back = core::readImageFile(path.toStdString());
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back.value().width, 5);
    EXPECT_EQ(back.value().height, 3);
    const float *p = back.value().pixel(4, 2);
    EXPECT_FLOAT_EQ(p[0], 1.0f / 255.0f);
    EXPECT_FLOAT_EQ(p[1], 1.0f);
    EXPECT_FLOAT_EQ(p[3], 1.0f);
}

TEST(MainWindow, failedExportLeavesNoFile)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("no/such/folder/out.png"));
    const ui::Outcome<> refused = ui::MainWindow::writeImage(core::Image(4, 4), path);
    EXPECT_FALSE(refused);
    EXPECT_FALSE(refused.error().isEmpty());
    EXPECT_FALSE(QFile::exists(path));
    EXPECT_FALSE(ui::MainWindow::writeImage(core::Image(), dir.filePath(QStringLiteral("empty.png"))));
    EXPECT_FALSE(QFile::exists(dir.filePath(QStringLiteral("empty.png"))));
}

TEST(MainWindow, shownViewportRendersTheDocumentThroughTheExportPath)
{
    ui::MainWindow window;
    window.resize(window.sizeHint());
    ui::Viewport *viewport = window.viewport();
    gltest::showAndWaitForGl(window, *viewport);
    ASSERT_TRUE(viewport->glReady()) << viewport->glError().toStdString();
    EXPECT_FALSE(viewport->glRendererName().isEmpty());
    EXPECT_EQ(viewport->size(), QSize(800, 600));  // the default size phong-render uses
    const ui::Outcome<core::Image> rendered = viewport->renderToImage(77, 55, 1);
    ASSERT_TRUE(rendered) << rendered.error().toStdString();
    const core::Image &img = rendered.value();
    ASSERT_EQ(img.width, 77);
    ASSERT_EQ(img.height, 55);
    const float *centre = img.pixel(38, 27);
    EXPECT_GT(centre[0], 2.0f * centre[1]);  // the default red ball
    // An edit reaches the next render: a black diffuse and ambient leave only the highlight.
    core::Material m = window.document()->scene().objects[0].material;
    m.kd = m.ka = m.ks = core::Color(0.0);
    ASSERT_TRUE(window.document()->setMaterial(0, m));
    const ui::Outcome<core::Image> black = viewport->renderToImage(77, 55, 1);
    ASSERT_TRUE(black) << black.error().toStdString();
    EXPECT_FLOAT_EQ(black.value().pixel(38, 27)[0], 0.0f);
}

TEST(MainWindow, leftDragOrbitsAndWheelZoomsTheDocumentCamera)
{
    ui::MainWindow window;
    ui::Viewport *viewport = window.viewport();
    viewport->resize(400, 300);
    const core::Camera before = window.document()->scene().camera;
    const QPointF a(100, 100), b(160, 120);
    QMouseEvent press(QEvent::MouseButtonPress, a, viewport->mapToGlobal(a), Qt::LeftButton, Qt::LeftButton,
                      Qt::NoModifier);
    QMouseEvent move(QEvent::MouseMove, b, viewport->mapToGlobal(b), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QMouseEvent release(QEvent::MouseButtonRelease, b, viewport->mapToGlobal(b), Qt::LeftButton, Qt::NoButton,
                        Qt::NoModifier);
    QApplication::sendEvent(viewport, &press);
    QApplication::sendEvent(viewport, &move);
    QApplication::sendEvent(viewport, &release);
    const core::Camera orbited = window.document()->scene().camera;
    EXPECT_NE(orbited.eye, before.eye);
    EXPECT_EQ(orbited.target, before.target);
    EXPECT_NEAR(glm::length(orbited.eye - orbited.target), glm::length(before.eye - before.target), 1e-9);

    QWheelEvent wheel(QPointF(50, 50), viewport->mapToGlobal(QPointF(50, 50)), QPoint(), QPoint(0, 120),
                      Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(viewport, &wheel);
    const core::Camera zoomed = window.document()->scene().camera;
    EXPECT_NEAR(glm::length(zoomed.eye - zoomed.target), 0.9 * glm::length(orbited.eye - orbited.target),
                1e-9);
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, false, "mainwindow_test");
}
