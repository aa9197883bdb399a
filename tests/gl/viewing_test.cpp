// The views and the viewport as a new user works in them, on the real MainWindow: labels in
// the picture for four-up and A/B, the term exposure, A/B against the user's presets, click to
// select, new lights placed in view and named uniquely, Frame Selected, and the
// normalise-and-frame step of model import. Needs a display (Xvfb).
#include "support/gltestsupport.h"
#include "ui/editing/document.h"
#include "ui/editing/importplacement.h"
#include "ui/editing/modelloader.h"
#include "ui/editing/settings.h"
#include "ui/editorpanels.h"
#include "ui/filecontroller.h"
#include "ui/mainwindow.h"
#include "ui/panels/presetbrowser.h"
#include "ui/panels/scenepanel.h"
#include "ui/widgets/viewlabels.h"
#include "ui/widgets/viewport.h"

#include <QAction>
#include <QApplication>
#include <QDeadlineTimer>
#include <QDir>
#include <QLabel>
#include <QMenu>
#include <QMouseEvent>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <gtest/gtest.h>

#include <set>

namespace {

class Viewing : public ::testing::Test
{
protected:
    void SetUp() override
    {
        ui::editorSettings()->clear();
        QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).removeRecursively();
        m_window = std::make_unique<ui::MainWindow>();
        gltest::showAndWaitForGl(*m_window, *viewport());
        ASSERT_TRUE(viewport()->glReady()) << viewport()->glError().toStdString();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(m_window.get()));
        // The laws below are shown on the bare ball (core::ballScene): its key light is off view.
        m_window->document()->setScene(core::ballScene(), {});
        QApplication::processEvents();
    }
    void TearDown() override
    {
        m_window.reset();
        ui::editorSettings()->clear();
        QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).removeRecursively();
    }
    ui::Document *doc() { return m_window->document(); }
    ui::Viewport *viewport() { return m_window->viewport(); }

    // Widget position of world point p in the single view.
    QPointF project(const glm::dvec3 &p)
    {
        const core::Camera &c = doc()->scene().camera;
        const double aspect = double(viewport()->width()) / viewport()->height();
        const glm::dvec4 clip =
            core::projectionMatrix(c, aspect, 0.01, 1000.0) * core::viewMatrix(c) * glm::dvec4(p, 1.0);
        return {(clip.x / clip.w * 0.5 + 0.5) * viewport()->width(),
                (0.5 - clip.y / clip.w * 0.5) * viewport()->height()};
    }
    void click(const QPointF &at)
    {
        QMouseEvent press(QEvent::MouseButtonPress, at, viewport()->mapToGlobal(at), Qt::LeftButton,
                          Qt::LeftButton, Qt::NoModifier);
        QMouseEvent release(QEvent::MouseButtonRelease, at, viewport()->mapToGlobal(at), Qt::LeftButton,
                            Qt::NoButton, Qt::NoModifier);
        QApplication::sendEvent(viewport(), &press);
        QApplication::sendEvent(viewport(), &release);
    }
    QStringList labelTexts()
    {
        QStringList out;
        for (QLabel *l : viewport()->labels()->visibleLabels())
            out << l->text();
        return out;
    }

    std::unique_ptr<ui::MainWindow> m_window;
};

// ---- labels, exposure, A/B --------------------------------------------------------------------

TEST_F(Viewing, fourUpQuadrantsCarryTheirTermAsALabelInThePicture)
{
    EXPECT_TRUE(labelTexts().isEmpty());  // the single combined view needs none
    viewport()->setViewLayout(ui::ViewLayout::FourUp);
    const std::vector<QLabel *> labels = viewport()->labels()->visibleLabels();
    ASSERT_EQ(labels.size(), 4u);
    const std::vector<ui::ViewRect> rects = ui::viewRects(ui::ViewLayout::FourUp, viewport()->width(),
                                                          viewport()->height(), core::TermView::Combined);
    const char *const words[] = {"Combined", "Ambient", "Diffuse", "Specular"};
    for (const ui::ViewRect &r : rects) {
        const int term = int(r.termView);
        bool found = false;
        for (QLabel *l : labels) {
            const QPoint c = l->geometry().center();
            if (r.contains(c.x(), c.y())) {
                found = true;
                EXPECT_TRUE(l->text().startsWith(QLatin1String(words[term]))) << l->text().toStdString();
            }
        }
        EXPECT_TRUE(found) << words[term];
    }
    viewport()->setViewLayout(ui::ViewLayout::Single);
    EXPECT_TRUE(labelTexts().isEmpty());
}

TEST_F(Viewing, compareHalvesNameTheirMaterials)
{
    viewport()->setViewLayout(ui::ViewLayout::Compare);
    const QString a = QString::fromStdString(doc()->scene().objects[0].material.name);
    EXPECT_TRUE(labelTexts().contains(QStringLiteral("A: ") + a)) << labelTexts().join('|').toStdString();
    EXPECT_TRUE(labelTexts().contains(QStringLiteral("B: chrome"))) << labelTexts().join('|').toStdString();
    std::vector<QLabel *> labels = viewport()->labels()->visibleLabels();
    ASSERT_EQ(labels.size(), 2u);
    for (QLabel *l : labels) {  // each in its half
        const bool isA = l->text().startsWith(QLatin1String("A:"));
        EXPECT_EQ(l->geometry().center().x() < viewport()->width() / 2, isA);
    }
    core::Material gold = doc()->scene().objects[0].material;
    gold.name = "my gold";
    viewport()->setCompareMaterial(gold);
    EXPECT_TRUE(labelTexts().contains(QStringLiteral("B: my gold")));
}

TEST_F(Viewing, termExposureScalesTermViewsAndLeavesTheCombinedViewAlone)
{
    const auto render = [this] {
        ui::Outcome<core::Image> image = viewport()->renderToImage(64, 48, 1);
        EXPECT_TRUE(image) << image.error().toStdString();
        return image ? std::move(image.value()) : core::Image {};
    };
    viewport()->setTermView(core::TermView::Ambient);
    const core::Image x1 = render();
    ASSERT_FALSE(x1.empty());
    viewport()->setTermExposure(8.0);
    const core::Image x8 = render();
    const float *p1 = x1.pixel(32, 24), *p8 = x8.pixel(32, 24);
    ASSERT_GT(p1[0], 0.0f);
    EXPECT_NEAR(p8[0], std::min(1.0f, 8.0f * p1[0]), 1e-5f);  // the ambient term ×8, then clamped
    EXPECT_TRUE(labelTexts().join(' ').contains(QStringLiteral("×8")));
    viewport()->setTermView(core::TermView::Combined);
    const core::Image combined8 = render();
    viewport()->setTermExposure(1.0);
    const core::Image combined1 = render();
    EXPECT_EQ(combined8.rgba, combined1.rgba);
}

/// The visibility tests' lights: an ambient fill, and a sphere light of radius 0.3 above the
/// default ball, casting shadows.
core::Light ambientLight()
{
    core::Light ambient;
    ambient.type = core::LightType::Ambient;
    ambient.intensity = {0.2, 0.2, 0.2};
    return ambient;
}

core::Light shadowedSphereLight(const std::string &name)
{
    core::Light key;
    key.type = core::LightType::Point;
    key.name = name;
    key.position = {1.5, 4.0, 1.0};
    key.shadows = true;
    key.radius = 0.3;
    return key;
}

TEST_F(Viewing, visibilityViewFromTheViewMenuShowsTheSelectedLightsVAndNamesTheLight)
{
    core::Scene s = doc()->scene();
    const core::Light ambient = ambientLight(), key = shadowedSphereLight("key");
    core::Light fill = key;
    fill.name = "fill";
    fill.shadows = false;
    s.lights = {ambient, key, fill};
    doc()->setScene(s);
    doc()->setSelectedLight(0);
    QAction *visibility = nullptr;
    for (QAction *a : m_window->findChildren<QAction *>())
        if (a->text().startsWith(QStringLiteral("&Visibility")))
            visibility = a;
    ASSERT_NE(visibility, nullptr) << "View → Visibility";
    visibility->trigger();
    EXPECT_EQ(viewport()->termView(), core::TermView::Visibility);
    // The ambient light has no V: the view shows the first shadowed light and says why.
    QString text = labelTexts().join(' ');
    EXPECT_TRUE(text.contains(QStringLiteral("key"))) << text.toStdString();
    EXPECT_TRUE(text.contains(QStringLiteral("casts no shadows"))) << text.toStdString();
    doc()->setSelectedLight(1);
    text = labelTexts().join(' ');
    EXPECT_TRUE(text.contains(QStringLiteral("key"))) << text.toStdString();
    EXPECT_FALSE(text.contains(QStringLiteral("casts no shadows"))) << text.toStdString();
    doc()->setSelectedLight(2);
    text = labelTexts().join(' ');
    EXPECT_TRUE(text.contains(QStringLiteral("fill"))) << text.toStdString();
    EXPECT_TRUE(text.contains(QStringLiteral("shadows are off"))) << text.toStdString();
    // The exported picture is the view: a grey, and white for the light whose shadows are off.
    const auto render = [this] {
        ui::Outcome<core::Image> image = viewport()->renderToImage(64, 48, 1);
        EXPECT_TRUE(image) << image.error().toStdString();
        return image ? std::move(image.value()) : core::Image {};
    };
    const core::Image white = render();
    ASSERT_FALSE(white.empty());
    for (size_t p = 0; p < white.rgba.size(); p += 4) {
        if (white.rgba[p + 3] == 1.0f) {
            EXPECT_EQ(white.rgba[p], 1.0f);
        }
    }
    doc()->setSelectedLight(1);
    const core::Image grey = render();
    ASSERT_FALSE(grey.empty());
    bool shadowed = false;
    for (size_t p = 0; p < grey.rgba.size(); p += 4) {
        if (grey.rgba[p + 3] == 1.0f) {
            EXPECT_EQ(grey.rgba[p], grey.rgba[p + 2]);
        }
        shadowed = shadowed || (grey.rgba[p + 3] == 1.0f && grey.rgba[p] < 0.5f);
    }
    EXPECT_TRUE(shadowed) << "the key light's shadow is in the picture";
}

TEST_F(Viewing, compareMaterialMenuOffersTheUsersPresets)
{
    auto *presets = m_window->findChild<ui::PresetBrowser *>();
    ASSERT_NE(presets, nullptr);
    core::Material m = doc()->scene().objects[0].material;
    m.kd = {0.1, 0.7, 0.2};
    m.name = "my green";
    ASSERT_TRUE(doc()->setMaterial(0, m));
    const auto saved = presets->saveCurrentMaterial(QStringLiteral("my green"));
    ASSERT_TRUE(saved) << saved.error().toStdString();
    auto *menu = m_window->findChild<QMenu *>(QStringLiteral("compareMaterialMenu"));
    ASSERT_NE(menu, nullptr);
    emit menu->aboutToShow();
    QAction *mine = nullptr;
    for (QAction *a : menu->actions())
        if (a->text() == QLatin1String("my green"))
            mine = a;
    ASSERT_NE(mine, nullptr) << "the user's preset is offered";
    mine->trigger();
    EXPECT_EQ(viewport()->viewLayout(), ui::ViewLayout::Compare);
    EXPECT_EQ(viewport()->compareMaterial().kd, core::Color(0.1, 0.7, 0.2));
}

TEST_F(Viewing, aLightOutOfViewIsMarkedAtTheEdgeInItsDirection)
{
    // The default key light, (2, 2, 3), is up, right and beside the eye at (0, 0, 4).
    const int key = 1;
    ASSERT_EQ(doc()->scene().lights[size_t(key)].type, core::LightType::Point);
    std::vector<QLabel *> markers = viewport()->labels()->lightMarkers();
    ASSERT_EQ(markers.size(), 1u);
    EXPECT_TRUE(markers[0]->text().contains(QString::fromStdString(doc()->scene().lights[size_t(key)].name)));
    const QPoint c = markers[0]->geometry().center();
    EXPECT_GT(c.x(), viewport()->width() / 2);   // to the right
    EXPECT_LT(c.y(), viewport()->height() / 2);  // and up
    EXPECT_TRUE(viewport()->rect().contains(markers[0]->geometry()));
    // Moved into view, the gizmo itself shows and the marker goes.
    core::Light l = doc()->scene().lights[size_t(key)];
    l.position = {0.8, 0.8, 1.5};
    ASSERT_TRUE(doc()->setLight(key, l));
    EXPECT_TRUE(viewport()->labels()->lightMarkers().empty());
}

TEST_F(Viewing, aLightMarkerNeverCoversTheVisibilityViewsLabel)
{
    // At 1366×768 the visibility view's two-line label ran under "↗ Point light 1": a light
    // out of view above the eye is marked at the top edge, where the label is. At the
    // screen sizes of the layout tests, every marker moves past the label and stays in view.
    core::Scene s = doc()->scene();
    const core::Light key = shadowedSphereLight("");
    s.lights = {ambientLight(), key};
    for (const glm::dvec3 &at :
         {glm::dvec3(-1.0, 40.0, 4.0), glm::dvec3(1.0, 40.0, 4.0), glm::dvec3(-30.0, 20.0, 4.0)}) {
        core::Light above = key;
        above.shadows = false;
        above.radius = 0.0;
        above.position = s.camera.eye + at;
        s.lights.push_back(above);
    }
    doc()->setScene(s);
    doc()->setSelectedLight(0);  // the ambient light: the label's second line says why
    viewport()->setTermView(core::TermView::Visibility);
    for (const QSize size : {QSize(1366, 768), QSize(1920, 1080), QSize(1366, 768)}) {
        m_window->resize(size);
        for (int k = 0; k < 5; ++k)
            QApplication::processEvents(QEventLoop::AllEvents, 50);

        const std::vector<QLabel *> labels = viewport()->labels()->visibleLabels();
        const std::vector<QLabel *> markers = viewport()->labels()->lightMarkers();
        ASSERT_EQ(labels.size(), 1u);
        ASSERT_GE(markers.size(), 2u) << "the lights above the eye are out of view";
        EXPECT_TRUE(labels[0]->text().contains(QStringLiteral("casts no shadows")))
            << labels[0]->text().toStdString();
        for (size_t i = 0; i < markers.size(); ++i) {
            EXPECT_FALSE(markers[i]->geometry().intersects(labels[0]->geometry()))
                << size.width() << "x" << size.height() << ": " << markers[i]->text().toStdString()
                << " over the label";
            EXPECT_TRUE(viewport()->rect().contains(markers[i]->geometry()))
                << markers[i]->text().toStdString();
            for (size_t j = 0; j < i; ++j)
                EXPECT_FALSE(markers[i]->geometry().intersects(markers[j]->geometry()))
                    << markers[i]->text().toStdString() << " over " << markers[j]->text().toStdString();
        }
    }
}

// ---- selecting, lights, framing ---------------------------------------------------------------

TEST_F(Viewing, clickSelectsTheObjectUnderTheCursorAndADragDoesNot)
{
    const int cube = doc()->addObject(core::GeometryKind::Cube);
    ASSERT_EQ(cube, 1);
    core::Object o = doc()->scene().objects[1];
    o.transform.translate = {2.5, 0.0, 0.0};
    o.transform.scale = glm::dvec3(0.5);
    ASSERT_TRUE(doc()->setObject(1, o));
    doc()->setCamera(ui::ScenePanel::frameAll(doc()->scene(), doc()->objectMeshes()));
    doc()->setSelectedObject(0);
    click(project({2.5, 0.0, 0.0}));
    EXPECT_EQ(doc()->selectedObject(), 1);
    click(project({0.0, 0.0, 0.0}));
    EXPECT_EQ(doc()->selectedObject(), 0);
    // Clicking the background keeps the selection; dragging orbits and selects nothing.
    click(QPointF(2, 2));
    EXPECT_EQ(doc()->selectedObject(), 0);
    const QPointF a = project({2.5, 0.0, 0.0}), b = a + QPointF(40, 0);
    const core::Camera before = doc()->scene().camera;
    QMouseEvent press(QEvent::MouseButtonPress, a, viewport()->mapToGlobal(a), Qt::LeftButton, Qt::LeftButton,
                      Qt::NoModifier);
    QMouseEvent move(QEvent::MouseMove, b, viewport()->mapToGlobal(b), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QMouseEvent release(QEvent::MouseButtonRelease, b, viewport()->mapToGlobal(b), Qt::LeftButton,
                        Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(viewport(), &press);
    QApplication::sendEvent(viewport(), &move);
    QApplication::sendEvent(viewport(), &release);
    EXPECT_EQ(doc()->selectedObject(), 0);
    EXPECT_NE(doc()->scene().camera.eye, before.eye);
}

TEST_F(Viewing, newLightsAppearInTheViewWithUniqueNames)
{
    std::set<std::string> names;
    std::vector<glm::dvec3> places;
    for (const core::LightType type :
         {core::LightType::Point, core::LightType::Point, core::LightType::Spot, core::LightType::Point,
          core::LightType::Directional, core::LightType::Spot}) {
        const int index = doc()->addLight(type);
        ASSERT_GE(index, 0);
        const core::Light &l = doc()->scene().lights[size_t(index)];
        EXPECT_TRUE(names.insert(l.name).second) << l.name;
        const std::optional<QPointF> at = viewport()->gizmoPosition(index);
        ASSERT_TRUE(at.has_value());
        EXPECT_TRUE(QRectF(viewport()->rect()).contains(*at))
            << l.name << " at " << at->x() << ", " << at->y();
        if (type != core::LightType::Directional) {
            for (const glm::dvec3 &p : places)
                EXPECT_GT(glm::length(p - l.position), 0.1) << l.name;
            places.push_back(l.position);
        }
        if (type == core::LightType::Spot) {  // aimed at the scene: the sphere's centre is in its cone
            EXPECT_GT(glm::dot(glm::normalize(l.direction), glm::normalize(-l.position)), 0.999);
        }
    }
    // Names stay unique after a rename and a duplicate.
    ASSERT_TRUE(doc()->renameLight(2, "Key"));
    ASSERT_GE(doc()->duplicateLight(2), 0);
    ASSERT_GE(doc()->duplicateLight(2), 0);
    std::set<std::string> all;
    for (const core::Light &l : doc()->scene().lights)
        EXPECT_TRUE(all.insert(l.name).second) << l.name;
}

TEST_F(Viewing, frameSelectedAimsAtTheSelectedObjectAndFitsIt)
{
    const int cube = doc()->addObject(core::GeometryKind::Cube);
    core::Object o = doc()->scene().objects[size_t(cube)];
    o.transform.translate = {6.0, 1.0, -2.0};
    ASSERT_TRUE(doc()->setObject(cube, o));
    doc()->setSelectedObject(cube);
    auto *panels = m_window->findChild<ui::EditorPanels *>();
    ASSERT_NE(panels, nullptr);
    ASSERT_NE(panels->frameSelectedAction(), nullptr);
    EXPECT_EQ(panels->frameSelectedAction()->shortcut(), QKeySequence(Qt::SHIFT | Qt::Key_F));
    panels->frameSelectedAction()->trigger();
    const core::Camera &c = doc()->scene().camera;
    EXPECT_NEAR(glm::length(c.target - glm::dvec3(6.0, 1.0, -2.0)), 0.0, 1e-9);
    // Every corner of the cube in view.
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 corner(6.0 + ((k & 1) ? 1 : -1), 1.0 + ((k & 2) ? 1 : -1),
                                -2.0 + ((k & 4) ? 1 : -1));
        const QPointF p = project(corner);
        EXPECT_TRUE(QRectF(viewport()->rect()).contains(p));
    }
    doc()->undoStack();  // (framing is an undoable camera step like Frame All)
}

// ---- move / rotate / scale handles ---------------------------------------------------------------

void drag(ui::Viewport *viewport, const QPointF &from, const QPointF &to)
{
    QMouseEvent press(QEvent::MouseButtonPress, from, viewport->mapToGlobal(from), Qt::LeftButton,
                      Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(viewport, &press);
    for (int k = 1; k <= 8; ++k) {
        const QPointF at = from + (to - from) * (k / 8.0);
        QMouseEvent move(QEvent::MouseMove, at, viewport->mapToGlobal(at), Qt::NoButton, Qt::LeftButton,
                         Qt::NoModifier);
        QApplication::sendEvent(viewport, &move);
    }
    QMouseEvent release(QEvent::MouseButtonRelease, to, viewport->mapToGlobal(to), Qt::LeftButton,
                        Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(viewport, &release);
}

TEST_F(Viewing, handlesMoveRotateAndScaleTheSelectionOneUndoStepPerDrag)
{
    doc()->setSelectedObject(0);
    const core::Transform start = doc()->scene().objects[0].transform;
    const QPointF centre = project(start.translate);
    QUndoStack *undo = doc()->undoStack();

    // Move: drag the X arrow's tip 45 px further along its screen direction.
    viewport()->setGizmoMode(ui::GizmoMode::Move);
    std::optional<QPointF> tip = viewport()->transformHandlePosition(0);
    ASSERT_TRUE(tip.has_value());
    EXPECT_EQ(viewport()->transformHandleAt(*tip), 0);
    QPointF dir = *tip - centre;
    dir /= std::hypot(dir.x(), dir.y());
    int steps = undo->index();
    drag(viewport(), *tip, *tip + 45.0 * dir);
    core::Transform t = doc()->scene().objects[0].transform;
    EXPECT_GT(t.translate.x, start.translate.x + 0.1);
    EXPECT_DOUBLE_EQ(t.translate.y, start.translate.y);
    EXPECT_DOUBLE_EQ(t.translate.z, start.translate.z);
    EXPECT_NEAR(project(t.translate).x() - centre.x(), 45.0 * dir.x(), 2.0);  // the object follows the cursor
    EXPECT_EQ(undo->index(), steps + 1);
    undo->undo();
    EXPECT_EQ(doc()->scene().objects[0].transform, start);

    // Scale: pull the Y handle's end out by half its length: scale.y × 1.5.
    viewport()->setGizmoMode(ui::GizmoMode::Scale);
    tip = viewport()->transformHandlePosition(1);
    ASSERT_TRUE(tip.has_value());
    const QPointF along = *tip - centre;
    steps = undo->index();
    drag(viewport(), *tip, *tip + 0.5 * along);
    t = doc()->scene().objects[0].transform;
    EXPECT_NEAR(t.scale.y, 1.5 * start.scale.y, 0.02);
    EXPECT_DOUBLE_EQ(t.scale.x, start.scale.x);
    EXPECT_EQ(undo->index(), steps + 1);
    undo->undo();

    // Rotate: sweep a point of the Z ring (Z points at the eye) a quarter turn
    // counter-clockwise as seen: +90° about Z.
    viewport()->setGizmoMode(ui::GizmoMode::Rotate);
    const std::optional<QPointF> ring = viewport()->transformHandlePosition(2);
    ASSERT_TRUE(ring.has_value());
    ASSERT_EQ(viewport()->transformHandleAt(*ring), 2);
    const QPointF r = *ring - centre;
    const QPointF quarter(r.y(), -r.x());  // screen y is down: (x, y) → (y, −x) turns CCW as seen
    steps = undo->index();
    QMouseEvent press(QEvent::MouseButtonPress, *ring, viewport()->mapToGlobal(*ring), Qt::LeftButton,
                      Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(viewport(), &press);
    for (int k = 1; k <= 9; ++k) {
        const double a = M_PI / 2.0 * k / 9.0;
        const QPointF at = centre + r * std::cos(a) + quarter * std::sin(a);
        QMouseEvent move(QEvent::MouseMove, at, viewport()->mapToGlobal(at), Qt::NoButton, Qt::LeftButton,
                         Qt::NoModifier);
        QApplication::sendEvent(viewport(), &move);
    }
    QMouseEvent release(QEvent::MouseButtonRelease, centre + quarter,
                        viewport()->mapToGlobal(centre + quarter), Qt::LeftButton, Qt::NoButton,
                        Qt::NoModifier);
    QApplication::sendEvent(viewport(), &release);
    t = doc()->scene().objects[0].transform;
    EXPECT_NEAR(t.rotateDeg.z, start.rotateDeg.z + 90.0, 1.0);
    EXPECT_EQ(undo->index(), steps + 1);
    // Keys switch the mode.
    viewport()->setFocus();
    QTest::keyClick(viewport(), Qt::Key_W);
    EXPECT_EQ(viewport()->gizmoMode(), ui::GizmoMode::Move);
}

// ---- import -----------------------------------------------------------------------------------

bool importAndWait(ui::MainWindow &window, const QString &path)
{
    ui::ModelLoader *loader = window.fileController()->modelLoader();
    QSignalSpy spy(loader, &ui::ModelLoader::finished);
    if (!loader->importModel(path))
        return false;
    const QDeadlineTimer deadline(120000);
    while (loader->busy() && !deadline.hasExpired())
        spy.wait(100);
    return !spy.isEmpty() && spy.last().at(0).toBool();
}

TEST_F(Viewing, importNormalisesA3dsModelSizesAndPlacesItBesideTheSceneFramesAndSelectsIt)
{
    const QString cat = QStringLiteral("/usr/share/glmark2/models/cat.3ds");
    const QString model = QFile::exists(cat) ? cat : QStringLiteral(PHONG_TEST_DATA_DIR "/models/tetra.3ds");
    ASSERT_TRUE(importAndWait(*m_window, model));
    const core::Scene &scene = doc()->scene();
    ASSERT_EQ(scene.objects.size(), 2u);
    const core::Object &o = scene.objects[1];
    // 3DS is Z-up, but Assimp's reader has turned it to +Y already: no second turn.
    EXPECT_EQ(o.transform.rotateDeg, glm::dvec3(0.0, 0.0, 0.0));
    EXPECT_EQ(doc()->selectedObject(), 1);
    // World box: largest extent 2 (a builtin's size), right of the sphere, bottoms level.
    ASSERT_NE(doc()->objectMeshes()[1], nullptr);
    const core::Mesh &mesh = *doc()->objectMeshes()[1];
    const glm::dmat4 m = core::modelMatrix(o.transform);
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::vec3 &p : mesh.positions) {
        const glm::dvec3 w(m * glm::dvec4(glm::dvec3(p), 1.0));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
    }
    const glm::dvec3 size = hi - lo;
    EXPECT_NEAR(std::max({size.x, size.y, size.z}), 2.0, 1e-3);
    EXPECT_GT(lo.x, 1.0);  // beside the unit sphere, not overlapping it
    EXPECT_NEAR(lo.y, -1.0, 1e-3);
    // Both objects in view.
    for (const glm::dvec3 &p : {lo, hi, glm::dvec3(-1.0), glm::dvec3(1.0)})
        EXPECT_TRUE(QRectF(viewport()->rect()).contains(project(p))) << p.x << " " << p.y << " " << p.z;

    // Turned off (File → Normalise Imported Models), the model comes in as the file has it.
    auto *normalise = m_window->findChild<QAction *>(QStringLiteral("normaliseImportsAction"));
    ASSERT_NE(normalise, nullptr);
    ASSERT_TRUE(normalise->isChecked());
    normalise->trigger();
    EXPECT_FALSE(ui::editorSettings()->value(QLatin1String(ui::kNormaliseImportsKey), true).toBool());
    ASSERT_TRUE(importAndWait(*m_window, model));
    EXPECT_EQ(doc()->scene().objects.back().transform, core::Transform {});
}

TEST_F(Viewing, theUpAxisTheFileSaysIsTurnedOntoYAndNamedInTheStatusBar)
{
    // FBX with UpAxis 2: its +Z becomes the editor's +Y.
    ASSERT_TRUE(importAndWait(*m_window, QStringLiteral(PHONG_TEST_DATA_DIR "/models/tetra-zup.fbx")));
    EXPECT_EQ(doc()->scene().objects.back().transform.rotateDeg, glm::dvec3(-90.0, 0.0, 0.0));
    const QString line = m_window->statusBar()->currentMessage();
    EXPECT_TRUE(line.contains(QStringLiteral("+Z")) && line.contains(QStringLiteral("FBX UpAxis")))
        << line.toStdString();
}

TEST_F(Viewing, theImportUpAxisOptionOverridesTheFormatsConvention)
{
    // A Y-up STL: Auto takes STL as Z-up and tips it onto its back; +Y keeps it standing.
    const QString stl = QStringLiteral(PHONG_TEST_DATA_DIR "/models/tetra-ascii.stl");
    ASSERT_TRUE(importAndWait(*m_window, stl));
    EXPECT_EQ(doc()->scene().objects.back().transform.rotateDeg, glm::dvec3(-90.0, 0.0, 0.0));
    auto *plusY = m_window->findChild<QAction *>(QStringLiteral("importUpAxis:+y"));
    ASSERT_NE(plusY, nullptr);
    plusY->trigger();
    EXPECT_EQ(ui::editorSettings()->value(QLatin1String(ui::kImportUpAxisKey)).toString(), QStringLiteral("+y"));
    ASSERT_TRUE(importAndWait(*m_window, stl));
    EXPECT_EQ(doc()->scene().objects.back().transform.rotateDeg, glm::dvec3(0.0, 0.0, 0.0));
    EXPECT_TRUE(m_window->statusBar()->currentMessage().contains(QStringLiteral("+Y")));
}

TEST_F(Viewing, turnUprightTurnsTheSelectedObjectAboutItsXAxisInOneUndoStep)
{
    ASSERT_TRUE(importAndWait(*m_window, QStringLiteral(PHONG_TEST_DATA_DIR "/models/tetra-ascii.stl")));
    const int index = doc()->selectedObject();
    const core::Transform before = doc()->scene().objects[size_t(index)].transform;
    auto *plus = m_window->findChild<QAction *>(QStringLiteral("turnUprightPlusAction"));
    auto *minus = m_window->findChild<QAction *>(QStringLiteral("turnUprightMinusAction"));
    ASSERT_NE(plus, nullptr);
    ASSERT_NE(minus, nullptr);
    const int steps = doc()->undoStack()->count();
    plus->trigger();
    EXPECT_EQ(doc()->scene().objects[size_t(index)].transform.rotateDeg, before.rotateDeg + glm::dvec3(90, 0, 0));
    EXPECT_EQ(doc()->undoStack()->count(), steps + 1);
    doc()->undoStack()->undo();
    EXPECT_EQ(doc()->scene().objects[size_t(index)].transform, before);
    minus->trigger();  // the STL's −90° less 90°: −180°, kept as 180°
    EXPECT_EQ(doc()->scene().objects[size_t(index)].transform.rotateDeg, glm::dvec3(180, 0, 0));
    EXPECT_EQ(doc()->undoStack()->count(), steps + 1);
}

TEST_F(Viewing, theImportCreaseAngleGoesIntoTheNewObjectsGeometryAndItsNormals)
{
    const QString cube = QStringLiteral(PHONG_TEST_DATA_DIR "/models/cube-shared.ply");
    ASSERT_TRUE(importAndWait(*m_window, cube));
    EXPECT_EQ(doc()->scene().objects.back().geometry.creaseAngleDeg, core::kDefaultCreaseAngleDeg);
    EXPECT_EQ(doc()->objectMeshes().back()->positions.size(), 24u);  // flat faces
    ui::editorSettings()->setValue(QLatin1String(ui::kImportCreaseAngleKey), 100.0);
    ASSERT_TRUE(importAndWait(*m_window, cube));
    EXPECT_EQ(doc()->scene().objects.back().geometry.creaseAngleDeg, 100.0);
    EXPECT_EQ(doc()->objectMeshes().back()->positions.size(), 8u);  // smoothed corners
}

TEST(ImportPlacement, uprightRotationTurnsEachAxisOntoPlusY)
{
    using core::ModelAxis;
    const std::pair<ModelAxis, glm::dvec3> axes[] = {{ModelAxis::PosX, {1, 0, 0}}, {ModelAxis::NegX, {-1, 0, 0}},
                                                     {ModelAxis::PosY, {0, 1, 0}}, {ModelAxis::NegY, {0, -1, 0}},
                                                     {ModelAxis::PosZ, {0, 0, 1}}, {ModelAxis::NegZ, {0, 0, -1}}};
    for (const auto &[axis, direction] : axes) {
        core::Transform t;
        t.rotateDeg = ui::uprightRotationDeg(axis);
        const glm::dvec3 turned(core::modelMatrix(t) * glm::dvec4(direction, 0.0));
        EXPECT_NEAR(glm::distance(turned, glm::dvec3(0, 1, 0)), 0.0, 1e-12) << core::axisName(axis);
    }
    core::Transform t;
    t.rotateDeg = {150, 10, 20};
    EXPECT_EQ(ui::turnedUpright(t, 1).rotateDeg, glm::dvec3(-120, 10, 20));
    EXPECT_EQ(ui::turnedUpright(t, -1).rotateDeg, glm::dvec3(60, 10, 20));
    EXPECT_EQ(ui::chosenUpAxis(ui::ImportUpAxis::PosZ, {}).axis, core::ModelAxis::PosZ);
    const core::ModelUpAxis fbx {core::ModelAxis::NegZ, true, "FBX UpAxis and UpAxisSign"};
    EXPECT_EQ(ui::chosenUpAxis(ui::ImportUpAxis::Auto, fbx), fbx);
}

}  // namespace

int main(int argc, char **argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    if (::testing::GTEST_FLAG(list_tests))
        return RUN_ALL_TESTS();  // test discovery needs no display
    QTemporaryDir config;  // the window's layout lives in QSettings: keep the tests' away from the user's
    qputenv("XDG_CONFIG_HOME", config.path().toLocal8Bit());
    QStandardPaths::setTestModeEnabled(true);
    QSurfaceFormat::setDefaultFormat(ui::Viewport::requestedFormat());
    QApplication app(argc, argv);
    // One name per process (ctest runs the cases in parallel processes): presets of their own.
    QCoreApplication::setApplicationName(
        QStringLiteral("phong-viewing-test-%1").arg(QCoreApplication::applicationPid()));
    // Settings of its own too: the import tests change File menu settings (normalise, up axis)
    // that the cases running beside it in other processes would otherwise see or reset.
    ui::setEditorSettingsApplication(QCoreApplication::applicationName());
    const int status = RUN_ALL_TESTS();
    QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).removeRecursively();
    return status;
}
