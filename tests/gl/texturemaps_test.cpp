// The editor's texture maps (CONTRACT §6): the Material panel's slots (Load and Clear, each one
// undo step; a file that cannot be read is one error line and changes nothing) and the probe's
// T(p), which the equation panel shows. Widgets, no GL context.
#include "core/io/imageio.h"
#include "core/io/textureio.h"
#include "core/model/texturelookup.h"
#include "support/gltestsupport.h"
#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"
#include "ui/panels/texturemapslots.h"
#include "ui/widgets/probe.h"

#include <QLabel>
#include <QTemporaryDir>
#include <QUndoStack>

#include <gtest/gtest.h>

#include <fstream>

namespace {

/// A 4×2 PNG: red and green on the top row, blue and white below, twice.
QString writeTexture(const QTemporaryDir &dir)
{
    core::Image img(4, 2);
    const float colours[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) {
            const float *c = colours[2 * j + (i % 2)];
            float *p = img.pixel(i, j);
            p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 1.0f;
        }
    const QString path = dir.filePath(QStringLiteral("rgbw.png"));
    EXPECT_TRUE(core::writeImageFile(img, path.toStdString()).ok());
    return path;
}

struct DialogRecorder
{
    std::vector<ui::DialogRequest> requests;
    DialogRecorder()
    {
        ui::setDialogHook([this](const ui::DialogRequest &r) {
            requests.push_back(r);
            return ui::DialogAnswer {QMessageBox::Ok, false};
        });
    }
    ~DialogRecorder() { ui::setDialogHook({}); }
};

TEST(TextureMapSlots, loadAndClearAreOneUndoStepEach)
{
    QTemporaryDir dir;
    const QString png = writeTexture(dir);
    ui::Document doc;
    doc.setSelectedObject(0);
    ui::TextureMapSlots panel(&doc);
    const int before = doc.undoStack()->count();
    ASSERT_TRUE(panel.loadFile(ui::TextureMapSlots::KdMap, png));
    EXPECT_EQ(doc.undoStack()->count(), before + 1);
    const core::Material &m = doc.scene().objects[0].material;
    ASSERT_TRUE(m.kdMap.loaded());
    EXPECT_EQ(m.kdMap.texture->width, 4);
    EXPECT_TRUE(m.ksMap.empty());
    EXPECT_FALSE(panel.thumbnail(ui::TextureMapSlots::KdMap)->pixmap().isNull());
    EXPECT_TRUE(panel.fileLabel(ui::TextureMapSlots::KdMap)->text().startsWith(QStringLiteral("rgbw.png")));
    ASSERT_TRUE(panel.loadFile(ui::TextureMapSlots::KsMap, png));
    EXPECT_EQ(doc.undoStack()->count(), before + 2);
    ASSERT_TRUE(panel.clear(ui::TextureMapSlots::KdMap));
    EXPECT_EQ(doc.undoStack()->count(), before + 3);
    EXPECT_TRUE(doc.scene().objects[0].material.kdMap.empty());
    EXPECT_FALSE(panel.clear(ui::TextureMapSlots::KdMap));  // nothing to clear: no step
    doc.undoStack()->undo();
    EXPECT_TRUE(doc.scene().objects[0].material.kdMap.loaded());
    doc.undoStack()->undo();
    doc.undoStack()->undo();
    EXPECT_EQ(doc.scene().objects[0].material, core::defaultScene().objects[0].material);
}

TEST(TextureMapSlots, aShininessEditKeepsTheThumbnailItDrew)
{
    // Each step of an α drag refreshes the slots: the thumbnail is scaled again only when its
    // texture changes.
    QTemporaryDir dir;
    const core::Result<core::TextureHandle> read = core::readTextureFile(writeTexture(dir).toStdString());
    ASSERT_TRUE(read);
    ui::Document doc;
    core::Material m = doc.scene().objects[0].material;
    m.kdMap = core::TextureMap("rgbw.png", read.value());
    ASSERT_TRUE(doc.setMaterial(0, m));
    doc.setSelectedObject(0);
    ui::TextureMapSlots panel(&doc);
    const qint64 drawn = panel.thumbnail(ui::TextureMapSlots::KdMap)->pixmap().cacheKey();
    ASSERT_NE(drawn, QPixmap().cacheKey());
    m.shininess += 5.0;
    ASSERT_TRUE(doc.setMaterial(0, m));
    EXPECT_EQ(panel.thumbnail(ui::TextureMapSlots::KdMap)->pixmap().cacheKey(), drawn);
    ASSERT_TRUE(panel.clear(ui::TextureMapSlots::KdMap));
    EXPECT_TRUE(panel.thumbnail(ui::TextureMapSlots::KdMap)->pixmap().isNull());
}

TEST(TextureMapSlots, aFileThatCannotBeReadIsOneErrorLineAndChangesNothing)
{
    QTemporaryDir dir;
    const QString bad = dir.filePath(QStringLiteral("bad.png"));
    std::ofstream(bad.toStdString()) << "not an image";
    ui::Document doc;
    doc.setSelectedObject(0);
    ui::TextureMapSlots panel(&doc);
    const core::Scene before = doc.scene();
    DialogRecorder dialogs;
    for (const QString &path :
         {bad, dir.filePath(QStringLiteral("missing.png")), dir.filePath(QStringLiteral("a\x1b[2Jb.png")), dir.path()}) {
        EXPECT_FALSE(panel.loadFile(ui::TextureMapSlots::KdMap, path)) << path.toStdString();
        EXPECT_EQ(doc.scene(), before);
    }
    ASSERT_EQ(dialogs.requests.size(), 4u);
    for (const ui::DialogRequest &r : dialogs.requests) {
        EXPECT_EQ(r.icon, QMessageBox::Warning);
        EXPECT_FALSE(r.text.contains(QLatin1Char('\n'))) << r.text.toStdString();
        EXPECT_FALSE(r.text.contains(QChar(0x1b))) << r.text.toStdString();
    }
    EXPECT_EQ(doc.undoStack()->count(), 0);
}

TEST(TextureMapSlots, theProbeGivesTAtTheSurfacePointAndShadesWithIt)
{
    QTemporaryDir dir;
    const QString png = writeTexture(dir);
    core::Scene s;
    s.camera.eye = {0.0, 3.0, 0.001};
    s.lights = {gltest::makeLight(core::LightType::Directional, {1.0, 1.0, 1.0})};
    s.lights[0].direction = {0.0, -1.0, 0.0};
    core::Object plane;
    plane.geometry.kind = core::GeometryKind::Plane;
    plane.material.ka = plane.material.ks = {0.0, 0.0, 0.0};
    plane.material.kd = {0.5, 0.5, 0.5};
    s.objects = {plane};
    const ui::ViewRect rect {0, 0, 100, 100};
    const ui::Probe plain = ui::probeAt(s, {}, rect, 50.0, 50.0);
    ASSERT_TRUE(plain.valid);
    EXPECT_FALSE(plain.textured);
    const auto t = core::readTextureFile(png.toStdString());
    ASSERT_TRUE(t.ok());
    s.objects[0].material.kdMap = core::TextureMap("rgbw.png", t.value());
    const ui::Probe p = ui::probeAt(s, {}, rect, 50.0, 50.0);
    ASSERT_TRUE(p.valid);
    ASSERT_TRUE(p.textured);
    const glm::dvec3 want = core::textureAt(*t.value(), core::planeUv(p.p), s.encoding);
    EXPECT_NEAR(p.tkd.r, want.r, 1e-9);
    EXPECT_NEAR(p.tkd.g, want.g, 1e-9);
    EXPECT_EQ(p.tks, glm::dvec3(1.0));
    EXPECT_EQ(p.material.kd, plane.material.kd);  // the panel edits k_d, not k_d ⊙ T
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(p.total.diffuse[c], plain.total.diffuse[c] * want[c], 1e-12);
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, false, "texturemaps_test");
}
