// Editing as a user does it: QTest drives the real panels of a MainWindow, and the pixels read
// back through the export path (Viewport::renderToImage → GlRenderer::renderToImage) move the
// way the lecture predicts. Plus the Document's undo laws (exact restore, one step per drag,
// a signal only on a real change, a consistent selection). Needs a display (Xvfb).
#include "core/cpu/cpurenderer.h"
#include "core/io/sceneio.h"
#include "core/model/lighttypes.h"
#include "core/model/validation.h"
#include "support/gltestsupport.h"
#include "ui/editing/document.h"
#include "ui/editing/userwords.h"
#include "ui/editorpanels.h"
#include "ui/mainwindow.h"
#include "ui/panels/equationpanel.h"
#include "ui/panels/lightspanel.h"
#include "ui/panels/materialpanel.h"
#include "ui/panels/objectspanel.h"
#include "ui/panels/scenepanel.h"
#include "ui/widgets/attenuationplot.h"
#include "ui/widgets/colorbutton.h"
#include "ui/widgets/colorfield.h"
#include "ui/widgets/numberslider.h"
#include "ui/widgets/numberspinbox.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QStyle>
#include <QStyleOptionSlider>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>
#include <QUndoStack>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

namespace {

constexpr int kW = 160;
constexpr int kH = 120;

/// A shown editor window with a working GL viewport.
class Editor : public ::testing::Test
{
protected:
    void SetUp() override
    {
        window.resize(1400, 900);
        gltest::showAndWaitForGl(window, *window.viewport());
        ASSERT_TRUE(window.viewport()->glReady()) << window.viewport()->glError().toStdString();
        // The laws below are shown on the bare ball (core::ballScene): no floor in the counts.
        window.document()->setScene(core::ballScene(), {});
        // Window shortcuts (Ctrl+Z) need the active window; Xvfb has no window manager to make it so.
        QApplication::setActiveWindow(&window);
        panels = window.findChild<ui::EditorPanels *>();
        material = window.findChild<ui::MaterialPanel *>();
        ASSERT_TRUE(panels && material);
        lights = panels->lightsPanel();
        objects = panels->objectsPanel();
        scenePanel = panels->scenePanel();
    }

    ui::Document *doc() { return window.document(); }

    core::Image render(int w = kW, int h = kH)
    {
        ui::Outcome<core::Image> img = window.viewport()->renderToImage(w, h, 1);
        EXPECT_TRUE(img) << img.error().toStdString();
        return img ? std::move(img.value()) : core::Image {};
    }

    ui::MainWindow window;
    ui::EditorPanels *panels = nullptr;
    ui::MaterialPanel *material = nullptr;
    ui::LightsPanel *lights = nullptr;
    ui::ObjectsPanel *objects = nullptr;
    ui::ScenePanel *scenePanel = nullptr;
};

/// Types `value` into the control's spin box as a user does (select all, type, Enter).
void typeInto(ui::NumberSlider *control, double value)
{
    QDoubleSpinBox *spin = control->spinBox();
    QTest::keyClick(spin, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(spin, QString::number(value, 'f', spin->decimals()));
    QTest::keyClick(spin, Qt::Key_Return);
}

/// Drags the slider's handle with the mouse through `steps` moves of `dx` pixels each.
void dragSlider(QSlider *slider, int dx, int steps)
{
    QStyleOptionSlider opt;
    opt.initFrom(slider);
    opt.orientation = slider->orientation();
    opt.minimum = slider->minimum();
    opt.maximum = slider->maximum();
    opt.sliderPosition = slider->sliderPosition();
    opt.sliderValue = slider->value();
    opt.subControls = QStyle::SC_All;
    const QRect handle =
        slider->style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderHandle, slider);
    QPoint at = handle.center();
    QTest::mousePress(slider, Qt::LeftButton, {}, at);
    for (int k = 0; k < steps; ++k) {
        at.rx() += dx;
        QTest::mouseMove(slider, at);
    }
    QTest::mouseRelease(slider, Qt::LeftButton, {}, at);
}

double maxChannel(const core::Image &img, int channel)
{
    double best = 0.0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            best = std::max(best, double(img.pixel(x, y)[channel]));
    return best;
}

int countAbove(const core::Image &img, int channel, float threshold)
{
    int n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            n += img.pixel(x, y)[channel] > threshold ? 1 : 0;
    return n;
}

bool identical(const core::Image &a, const core::Image &b)
{
    return a.width == b.width && a.height == b.height && !a.empty() &&
           std::memcmp(a.pixel(0, 0), b.pixel(0, 0),
                       sizeof(float) * 4 * size_t(a.width) * size_t(a.height)) == 0;
}

double meanAbsDifference(const core::Image &a, const core::Image &b)
{
    double sum = 0.0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c)
                sum += std::abs(double(a.pixel(x, y)[c]) - double(b.pixel(x, y)[c]));
    return sum / (3.0 * a.width * a.height);
}

/// A 6 × 6 floor seen from above at an angle, one light of `light`'s kind, white diffuse only.
core::Scene floorScene(const core::Light &light)
{
    core::Scene s;
    s.camera.eye = {0.0, 7.0, 5.0};
    s.camera.target = {0.0, 0.0, 0.0};
    core::Object floor;
    floor.name = "floor";
    floor.geometry.kind = core::GeometryKind::Plane;
    floor.transform.scale = {3.0, 1.0, 3.0};
    floor.material.ka = core::Color(0.0);
    floor.material.kd = core::Color(1.0);
    floor.material.ks = core::Color(0.0);
    s.objects = {floor};
    s.lights = {light};
    return s;
}

/// The pixel where world point p lands (CONTRACT §2 camera), for kW × kH.
QPoint project(const core::Scene &s, const glm::dvec3 &p)
{
    const glm::dvec4 clip = core::projectionMatrix(s.camera, double(kW) / kH, 0.1, 100.0) *
                            core::viewMatrix(s.camera) * glm::dvec4(p, 1.0);
    const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
    return {int((ndc.x + 1.0) / 2.0 * kW), int((1.0 - ndc.y) / 2.0 * kH)};
}

// ---- the lecture's predictions, through the panels -------------------------------------------

TEST_F(Editor, raisingKsBrightensTheHighlight)
{
    // The default red ball: green comes only from k_s (k_d's green is 0.05), so the peak of
    // the green channel is the highlight.
    const core::Image before = render();
    typeInto(material->strengthControl(2), 0.9);
    EXPECT_NEAR(doc()->scene().objects[0].material.ks.g, 0.9, 1e-9);
    const core::Image after = render();
    EXPECT_GT(maxChannel(after, 1), maxChannel(before, 1) + 0.2);
}

TEST_F(Editor, raisingAlphaNarrowsTheHighlight)
{
    typeInto(material->alphaControl(), 8.0);  // plastic
    const int plastic = countAbove(render(), 1, 0.25f);
    typeInto(material->alphaControl(), 150.0);  // metal
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, 150.0);
    const int metal = countAbove(render(), 1, 0.25f);
    EXPECT_GT(plastic, 0);
    EXPECT_GT(metal, 0);
    EXPECT_LT(metal * 3, plastic);  // α 150 against 8: a far smaller spot
}

TEST_F(Editor, narrowingTheSpotCutoffShrinksTheLitDisc)
{
    core::Light spot;
    spot.type = core::LightType::Spot;
    spot.position = {0.0, 3.0, 0.0};
    spot.direction = {0.0, -1.0, 0.0};
    spot.cutoffDeg = 40.0;
    doc()->setScene(floorScene(spot));
    ASSERT_EQ(doc()->selectedLight(), 0);
    const int wide = countAbove(render(), 0, 0.05f);
    typeInto(lights->cutoffControl(), 20.0);
    EXPECT_DOUBLE_EQ(doc()->scene().lights[0].cutoffDeg, 20.0);
    const int narrow = countAbove(render(), 0, 0.05f);
    EXPECT_GT(narrow, 0);
    // The disc's radius goes with tan(cutoff): tan 20° / tan 40° ≈ 0.43, area ≈ 0.19.
    EXPECT_LT(narrow * 3, wide);
}

TEST_F(Editor, raisingQuadraticAttenuationDarkensDistantPointsMoreThanNearOnes)
{
    core::Light point;
    point.type = core::LightType::Point;
    point.position = {-2.5, 1.0, 0.0};
    const core::Scene s = floorScene(point);
    doc()->setScene(s);
    const QPoint nearPx = project(s, {-2.5, 0.0, 0.0});
    const QPoint farPx = project(s, {2.5, 0.0, 0.0});
    const core::Image before = render();
    typeInto(lights->attenuationControl(2), 0.5);
    EXPECT_DOUBLE_EQ(doc()->scene().lights[0].attenuation.z, 0.5);
    const core::Image after = render();
    const double nearRatio = after.pixel(nearPx.x(), nearPx.y())[0] / before.pixel(nearPx.x(), nearPx.y())[0];
    const double farRatio = after.pixel(farPx.x(), farPx.y())[0] / before.pixel(farPx.x(), farPx.y())[0];
    EXPECT_LT(nearRatio, 1.0);
    EXPECT_LT(farRatio, 0.5 * nearRatio);  // d ≈ 1 near, ≈ 5.1 far: 1/(1+0.5) against 1/(1+13)
    // The plot shows the same law.
    EXPECT_DOUBLE_EQ(lights->attenuationPlot()->coefficients().z, 0.5);
    EXPECT_DOUBLE_EQ(ui::AttenuationPlot::attenuation({1.0, 0.0, 0.5}, 2.0), 1.0 / 3.0);
}

TEST_F(Editor, flatGouraudAndPhongGiveDifferentImagesOnACoarseSphere)
{
    typeInto(objects->segmentsControl(), 8.0);
    ASSERT_EQ(doc()->scene().objects[0].geometry.segments, 8);
    QComboBox *interp = scenePanel->interpolationControl();
    core::Image images[3];
    const core::Interpolation modes[3] = {core::Interpolation::Flat, core::Interpolation::Gouraud,
                                          core::Interpolation::Phong};
    QTest::keyClick(interp, Qt::Key_Home);  // the first entry: flat
    for (int k = 0; k < 3; ++k) {
        if (k > 0)
            QTest::keyClick(interp, Qt::Key_Down);
        ASSERT_EQ(doc()->scene().shading.interpolation, modes[k]);
        images[k] = render();
    }
    EXPECT_GT(meanAbsDifference(images[0], images[1]), 1e-3);
    EXPECT_GT(meanAbsDifference(images[1], images[2]), 1e-4);
    EXPECT_GT(meanAbsDifference(images[0], images[2]), 1e-3);
}

TEST_F(Editor, segmentsControlAllowsEverySphereAFileMayHold)
{
    // One limit (core::kMaxSphereSegments) for the reader and the editor: the most a file may
    // hold is read, and the Objects dock's control reaches it; one more is refused by both.
    core::Scene scene = core::ballScene();
    ASSERT_EQ(scene.objects[0].geometry.kind, core::GeometryKind::Sphere);
    scene.objects[0].geometry.segments = core::kMaxSphereSegments;
    EXPECT_TRUE(core::parseScene(core::writeScene(scene)));
    scene.objects[0].geometry.segments = core::kMaxSphereSegments + 1;
    EXPECT_FALSE(core::parseScene(core::writeScene(scene)));

    ui::NumberSlider *control = objects->segmentsControl();
    EXPECT_EQ(control->numberSpinBox()->allowedMaximum(), double(core::kMaxSphereSegments));
    typeInto(control, 8.0);
    ASSERT_EQ(doc()->scene().objects[0].geometry.segments, 8);
    control->slider()->setValue(control->slider()->maximum());  // the slider's far end
    EXPECT_EQ(doc()->scene().objects[0].geometry.segments, core::kMaxSphereSegments);
    EXPECT_TRUE(control->numberSpinBox()->allows(double(core::kMaxSphereSegments)));
    EXPECT_FALSE(control->numberSpinBox()->allows(double(core::kMaxSphereSegments + 1)));
}

TEST_F(Editor, sixteenAddedLightsRenderAsTheCpuRendererDoes)
{
    const core::LightType types[4] = {core::LightType::Point, core::LightType::Directional,
                                      core::LightType::Spot, core::LightType::Ambient};
    for (int k = 0; k < 16; ++k) {
        lights->addAction(types[k % 4])->trigger();
        // Spread them: each new light is selected, its panel moves it.
        if (types[k % 4] == core::LightType::Point || types[k % 4] == core::LightType::Spot)
            typeInto(lights->positionControl(0), -3.0 + 0.4 * k);
        typeInto(lights->intensityControl(), 0.08);
    }
    ASSERT_EQ(doc()->scene().lights.size(), 18u);
    EXPECT_EQ(doc()->selectedLight(), 17);
    const core::Image gl = render(80, 60);
    core::CpuRenderOptions options;
    options.width = 80;
    options.height = 60;
    const core::Image cpu = core::renderCpu(doc()->scene(), options);
    // Tessellated against exact sphere: silhouettes differ by a pixel here and there.
    EXPECT_LT(meanAbsDifference(gl, cpu), 0.01);
}

TEST_F(Editor, removingTheSelectedLightKeepsTheDocumentConsistent)
{
    ASSERT_EQ(doc()->scene().lights.size(), 2u);
    QTreeWidget *list = lights->list();
    list->setCurrentItem(list->topLevelItem(1));
    ASSERT_EQ(doc()->selectedLight(), 1);
    QTest::mouseClick(lights->removeButton(), Qt::LeftButton);
    ASSERT_EQ(doc()->scene().lights.size(), 1u);
    EXPECT_EQ(doc()->selectedLight(), 0);
    EXPECT_EQ(list->topLevelItemCount(), 1);
    EXPECT_EQ(lights->typeControl()->currentData().toInt(), int(core::LightType::Ambient));
    QTest::mouseClick(lights->removeButton(), Qt::LeftButton);
    EXPECT_TRUE(doc()->scene().lights.empty());
    EXPECT_EQ(doc()->selectedLight(), -1);
    EXPECT_FALSE(lights->removeButton()->isEnabled());
    EXPECT_FALSE(doc()->removeLight(0));
    EXPECT_FALSE(render().empty());  // no light: ambient-free black ball, still a frame
    panels->undoAction()->trigger();
    panels->undoAction()->trigger();
    EXPECT_EQ(doc()->scene(), core::ballScene());
    EXPECT_GE(doc()->selectedLight(), 0);
    EXPECT_LT(doc()->selectedLight(), 2);
}

TEST_F(Editor, anUnnamedLightIsListedByItsLabelAndStaysUnnamedWhenToggled)
{
    // A scene file may leave a light unnamed ("name" is optional); the editor's own Add names them.
    core::Scene scene = doc()->scene();
    core::Light spot = core::lightTypeInfo(core::LightType::Spot).defaults;
    spot.type = core::LightType::Spot;
    spot.name.clear();
    scene.lights.push_back(spot);
    const int added = int(scene.lights.size()) - 1;
    doc()->setScene(scene);
    QTreeWidgetItem *item = lights->list()->topLevelItem(added);
    ASSERT_NE(item, nullptr);
    EXPECT_EQ(item->text(0), ui::lightLabel(doc()->scene(), added));
    EXPECT_FALSE(item->text(0).isEmpty());
    EXPECT_TRUE(item->font(0).italic());
    item->setCheckState(0, Qt::Unchecked);  // what a click on its box does
    EXPECT_FALSE(doc()->scene().lights[size_t(added)].enabled);
    EXPECT_TRUE(doc()->scene().lights[size_t(added)].name.empty());
    item->setText(0, QStringLiteral("rim"));  // what a rename does
    EXPECT_EQ(doc()->scene().lights[size_t(added)].name, "rim");
    EXPECT_FALSE(lights->list()->topLevelItem(added)->font(0).italic());
}

TEST_F(Editor, controlsThatALightTypeDoesNotUseAreHidden)
{
    struct Expect
    {
        core::LightType type;
        bool position, direction, cone, attenuation;
    };
    const Expect cases[4] = {{core::LightType::Ambient, false, false, false, false},
                             {core::LightType::Point, true, false, false, true},
                             {core::LightType::Directional, false, true, false, false},
                             {core::LightType::Spot, true, true, true, true}};
    for (const Expect &e : cases) {
        lights->addAction(e.type)->trigger();
        SCOPED_TRACE(int(e.type));
        EXPECT_EQ(lights->positionGroup()->isVisibleTo(lights), e.position);
        EXPECT_EQ(lights->directionGroup()->isVisibleTo(lights), e.direction);
        EXPECT_EQ(lights->spotGroup()->isVisibleTo(lights), e.cone);
        EXPECT_EQ(lights->attenuationGroup()->isVisibleTo(lights), e.attenuation);
        EXPECT_TRUE(lights->intensityControl()->isVisibleTo(lights));
    }
    // Changing the type through the panel changes what is shown.
    QTest::keyClick(lights->typeControl(), Qt::Key_Home);  // ambient
    EXPECT_EQ(doc()->scene().lights.back().type, core::LightType::Ambient);
    EXPECT_FALSE(lights->spotGroup()->isVisibleTo(lights));
}

TEST_F(Editor, shadowControlsFollowTheLightTypeTableAndEditTheDocument)
{
    struct Expect
    {
        core::LightType type;
        bool group, radius, angular;
    };
    const Expect cases[4] = {{core::LightType::Ambient, false, false, false},
                             {core::LightType::Point, true, true, false},
                             {core::LightType::Directional, true, false, true},
                             {core::LightType::Spot, true, true, false}};
    for (const Expect &e : cases) {
        lights->addAction(e.type)->trigger();
        SCOPED_TRACE(int(e.type));
        EXPECT_EQ(lights->shadowGroup()->isVisibleTo(lights), e.group);
        EXPECT_EQ(lights->radiusControl()->isVisibleTo(lights), e.radius);
        EXPECT_EQ(lights->angularDiameterControl()->isVisibleTo(lights), e.angular);
    }
    lights->addAction(core::LightType::Point)->trigger();
    const size_t last = doc()->scene().lights.size() - 1;
    EXPECT_FALSE(doc()->scene().lights[last].shadows);
    lights->shadowsControl()->click();
    EXPECT_TRUE(doc()->scene().lights[last].shadows);
    typeInto(lights->radiusControl(), 0.25);
    EXPECT_DOUBLE_EQ(doc()->scene().lights[last].radius, 0.25);
    // The slider is logarithmic: 0.001 … 10 over its positions, 0 at the first.
    EXPECT_NEAR(ui::LightsPanel::logSliderValue(1, 1000, 1e-3, 10.0), 1e-3, 1e-12);
    EXPECT_NEAR(ui::LightsPanel::logSliderValue(1000, 1000, 1e-3, 10.0), 10.0, 1e-9);
    EXPECT_EQ(ui::LightsPanel::logSliderValue(0, 1000, 1e-3, 10.0), 0.0);
    const int mid = ui::LightsPanel::logSliderPosition(0.1, 1000, 1e-3, 10.0);
    EXPECT_NEAR(ui::LightsPanel::logSliderValue(mid, 1000, 1e-3, 10.0), 0.1, 0.1 * 0.01);
    EXPECT_NEAR(mid, 500, 1) << "0.1 is halfway between 0.001 and 10 on a log scale";
    // Casts shadows, per object.
    doc()->setSelectedObject(0);
    ASSERT_TRUE(objects->castsShadowsControl()->isChecked());
    objects->castsShadowsControl()->click();
    EXPECT_FALSE(doc()->scene().objects[0].castsShadows);
    doc()->undoStack()->undo();
    EXPECT_TRUE(doc()->scene().objects[0].castsShadows);
}

TEST_F(Editor, everyControlNamesItsTermInTheTooltip)
{
    EXPECT_TRUE(material->strengthControl(2)->slider()->toolTip().contains(QStringLiteral("k_s")));
    EXPECT_TRUE(material->strengthControl(2)->spinBox()->toolTip().contains(QStringLiteral("max(r·v, 0)^α")));
    EXPECT_TRUE(material->alphaControl()->toolTip().contains(QStringLiteral("α")));
    EXPECT_TRUE(lights->cutoffControl()->toolTip().contains(QStringLiteral("f_spot")));
    EXPECT_TRUE(lights->attenuationControl(2)->toolTip().contains(QStringLiteral("c·d²")));
}

// ---- undo -----------------------------------------------------------------------------------

TEST_F(Editor, undoRestoresExactlyTheEarlierImageAndRedoReappliesTheEdit)
{
    const core::Image original = render();
    typeInto(material->strengthControl(1), 0.2);  // k_d
    doc()->endInteraction();
    typeInto(lights->intensityControl(), 0.4);
    const core::Image edited = render();
    ASSERT_FALSE(identical(original, edited));
    QTest::keySequence(&window, QKeySequence::Undo);
    QTest::keySequence(&window, QKeySequence::Undo);
    EXPECT_EQ(doc()->scene(), core::ballScene());
    EXPECT_TRUE(identical(render(), original));
    // The panels follow the undone document.
    EXPECT_NEAR(material->strengthControl(1)->value(), 0.6, 1e-9);
    QTest::keySequence(&window, QKeySequence::Redo);
    QTest::keySequence(&window, QKeySequence::Redo);
    EXPECT_TRUE(identical(render(), edited));
}

TEST_F(Editor, oneSliderDragIsOneUndoStep)
{
    QSlider *slider = material->strengthControl(1)->slider();
    QSignalSpy moves(slider, &QSlider::valueChanged);
    const int steps = doc()->undoStack()->count();
    const core::Material before = doc()->scene().objects[0].material;
    dragSlider(slider, -12, 6);
    EXPECT_GE(moves.count(), 3);
    EXPECT_NE(doc()->scene().objects[0].material.kd, before.kd);
    EXPECT_EQ(doc()->undoStack()->count(), steps + 1);
    panels->undoAction()->trigger();
    EXPECT_EQ(doc()->scene().objects[0].material, before);
    // A second drag is a second step, even right after the first.
    panels->redoAction()->trigger();
    dragSlider(slider, -8, 3);
    EXPECT_EQ(doc()->undoStack()->count(), steps + 2);
}

// ---- CONTRACT §5 on controls ---------------------------------------------------------------

TEST_F(Editor, kmHasASliderABoxAndAFloatFieldEachOneUndoStep)
{
    const int km = 3;
    ui::NumberSlider *strength = material->strengthControl(km);
    ASSERT_NE(strength, nullptr);
    EXPECT_TRUE(strength->slider()->toolTip().contains(QStringLiteral("k_m")));
    const core::Material before = doc()->scene().objects[0].material;
    ASSERT_EQ(before.km, core::Color(0.0));
    const int steps = doc()->undoStack()->count();
    typeInto(strength, 0.8);
    EXPECT_EQ(doc()->scene().objects[0].material.km, core::Color(0.8));
    EXPECT_EQ(doc()->undoStack()->count(), steps + 1);
    // The float field: three channels, above 1 allowed.
    ui::ColorField *field = material->colorFieldControl(km);
    field->setFocus();
    field->selectAll();
    QTest::keyClicks(field, QStringLiteral("0.9, 0.5, 0.25"));
    QTest::keyClick(field, Qt::Key_Return);
    EXPECT_EQ(doc()->scene().objects[0].material.km, core::Color(0.9, 0.5, 0.25));
    EXPECT_EQ(doc()->undoStack()->count(), steps + 2);
    // A drag is one step.
    dragSlider(strength->slider(), -10, 4);
    EXPECT_EQ(doc()->undoStack()->count(), steps + 3);
    panels->undoAction()->trigger();
    panels->undoAction()->trigger();
    panels->undoAction()->trigger();
    EXPECT_EQ(doc()->scene().objects[0].material, before);
}

TEST_F(Editor, theIlluminationGroupEditsModelBouncesAndEnvironment)
{
    QComboBox *model = scenePanel->illuminationModelControl();
    ASSERT_NE(model, nullptr);
    const int steps = doc()->undoStack()->count();
    model->setCurrentIndex(model->findData(int(core::IlluminationModel::Global)));
    emit model->activated(model->currentIndex());
    EXPECT_EQ(doc()->scene().illumination.model, core::IlluminationModel::Global);
    typeInto(scenePanel->bouncesControl(), 7);
    EXPECT_EQ(doc()->scene().illumination.bounces, 7);
    typeInto(scenePanel->bouncesControl(), 65);  // CONTRACT §5: [0, 64]
    EXPECT_EQ(doc()->scene().illumination.bounces, 7);
    EXPECT_TRUE(scenePanel->bouncesControl()->isInvalid());
    ui::ColorField *environment = scenePanel->environmentFieldControl();
    environment->setFocus();
    environment->selectAll();
    QTest::keyClicks(environment, QStringLiteral("0.2, 0.3, 1.5"));
    QTest::keyClick(environment, Qt::Key_Return);
    EXPECT_EQ(doc()->scene().illumination.environment, core::Color(0.2, 0.3, 1.5));
    EXPECT_EQ(doc()->undoStack()->count(), steps + 3);
    // The file says so.
    const std::string json = core::writeScene(doc()->scene());
    EXPECT_NE(json.find("\"global\""), std::string::npos);
    EXPECT_NE(json.find("\"bounces\": 7"), std::string::npos) << json;
    // Undo steps back one field at a time; the panel follows.
    panels->undoAction()->trigger();
    EXPECT_EQ(doc()->scene().illumination.environment, core::Color(0.0));
    panels->undoAction()->trigger();
    EXPECT_EQ(doc()->scene().illumination.bounces, 4);
    EXPECT_EQ(scenePanel->bouncesControl()->value(), 4.0);
    panels->undoAction()->trigger();
    EXPECT_EQ(doc()->scene().illumination.model, core::IlluminationModel::Local);
    EXPECT_EQ(model->currentData().toInt(), int(core::IlluminationModel::Local));
}

TEST_F(Editor, theEquationShowsKmAndSaysWhenTheGlobalModelIsOn)
{
    ui::EquationPanel *equation = window.equationPanel();
    ASSERT_NE(equation, nullptr);
    core::Material m = doc()->scene().objects[0].material;
    m.km = core::Color(0.25, 0.5, 0.75);
    ASSERT_TRUE(doc()->setMaterial(0, m));
    QApplication::processEvents();
    const QString local = equation->lines().join(QLatin1Char('\n'));
    EXPECT_TRUE(local.contains(QStringLiteral("k_m = (0.250, 0.500, 0.750)"))) << local.toStdString();
    EXPECT_FALSE(local.contains(QStringLiteral("Global model on")));
    EXPECT_FALSE(equation->numberRect(QStringLiteral("material:km:1")).isEmpty());
    core::Illumination g = doc()->scene().illumination;
    g.model = core::IlluminationModel::Global;
    ASSERT_TRUE(doc()->setIllumination(g));
    QApplication::processEvents();
    const QString global = equation->lines().join(QLatin1Char('\n'));
    EXPECT_TRUE(global.contains(QStringLiteral("Global model on"))) << global.toStdString();
    EXPECT_TRUE(global.contains(QStringLiteral("k_m ⊙ L_in"))) << global.toStdString();
}

TEST_F(Editor, editMenuHasUndoRedoWithTheStandardKeysAndAnUndoableReset)
{
    EXPECT_EQ(panels->undoAction()->shortcut(), QKeySequence(QKeySequence::Undo));
    EXPECT_EQ(panels->redoAction()->shortcut(), QKeySequence(QKeySequence::Redo));
    typeInto(material->alphaControl(), 5.0);
    const core::Scene edited = doc()->scene();
    panels->resetAction()->trigger();
    EXPECT_EQ(doc()->scene(), core::defaultScene());
    panels->undoAction()->trigger();
    EXPECT_EQ(doc()->scene(), edited);
}

// ---- Document laws (no widgets) ---------------------------------------------------------------

TEST(DocumentUndo, changedFiresOnlyOnARealChange)
{
    ui::Document doc;
    QSignalSpy spy(&doc, &ui::Document::changed);
    EXPECT_FALSE(doc.setLight(1, doc.scene().lights[1]));
    EXPECT_FALSE(doc.setBackground(doc.scene().background));
    EXPECT_FALSE(doc.setObject(0, doc.scene().objects[0]));
    EXPECT_FALSE(doc.setLightEnabled(0, true));
    EXPECT_FALSE(doc.renameLight(0, QStringLiteral("ambient")));
    EXPECT_FALSE(doc.resetToDefaults());
    doc.setSelectedLight(1);  // selection is not a scene change
    EXPECT_EQ(spy.count(), 0);
    EXPECT_EQ(doc.undoStack()->count(), 0);
    EXPECT_TRUE(doc.setLightEnabled(0, false));
    EXPECT_EQ(spy.count(), 1);
    EXPECT_EQ(doc.undoStack()->count(), 1);
}

TEST(DocumentUndo, valuesTheContractRejectsAreRefused)
{
    ui::Document doc;
    core::Light l = doc.scene().lights[1];
    l.attenuation = core::Vec3(0.0);
    EXPECT_FALSE(doc.setLight(1, l));
    l = doc.scene().lights[1];
    l.intensity.r = -1.0;
    EXPECT_FALSE(doc.setLight(1, l));
    core::Material m = doc.scene().objects[0].material;
    m.shininess = std::nan("");
    EXPECT_FALSE(doc.setMaterial(0, m));
    EXPECT_EQ(doc.scene(), core::defaultScene());
    EXPECT_EQ(doc.undoStack()->count(), 0);
}

TEST(DocumentUndo, editsWithTheSameKeyMergeUntilTheInteractionEnds)
{
    ui::Document doc;
    core::Light l = doc.scene().lights[1];
    doc.beginInteraction(QStringLiteral("drag"));
    for (int k = 1; k <= 5; ++k) {
        l.position.x = k;
        EXPECT_TRUE(doc.setLight(1, l, QStringLiteral("drag")));
    }
    doc.endInteraction();
    EXPECT_EQ(doc.undoStack()->count(), 1);
    l.position.x = 9.0;
    EXPECT_TRUE(doc.setLight(1, l, QStringLiteral("drag")));  // after the end: a new step
    EXPECT_EQ(doc.undoStack()->count(), 2);
    core::Material m = doc.scene().objects[0].material;
    m.shininess = 7.0;
    EXPECT_TRUE(doc.setMaterial(0, m));  // another key: a new step
    EXPECT_EQ(doc.undoStack()->count(), 3);
    doc.undoStack()->undo();
    doc.undoStack()->undo();
    EXPECT_DOUBLE_EQ(doc.scene().lights[1].position.x, 5.0);
    doc.undoStack()->undo();
    EXPECT_EQ(doc.scene(), core::defaultScene());
}

TEST(DocumentUndo, anEditAfterUndoNeverMergesIntoTheUndoneStep)
{
    ui::Document doc;
    core::Light l = doc.scene().lights[1];
    l.position.x = 1.0;
    doc.setLight(1, l);
    l.position.x = 1.5;
    doc.setLight(1, l);  // same default key, within the window: merged
    ASSERT_EQ(doc.undoStack()->count(), 1);
    doc.undoStack()->undo();
    l.position.x = 3.0;
    doc.setLight(1, l);
    EXPECT_EQ(doc.undoStack()->count(), 1);  // the redo tail went, a fresh step came
    doc.undoStack()->undo();
    EXPECT_EQ(doc.scene(), core::defaultScene());
}

TEST(DocumentUndo, aDragBackToTheStartLeavesNoStep)
{
    ui::Document doc;
    const core::Light start = doc.scene().lights[1];
    core::Light l = start;
    doc.beginInteraction(QStringLiteral("k"));
    l.position.y = 5.0;
    doc.setLight(1, l, QStringLiteral("k"));
    doc.setLight(1, start, QStringLiteral("k"));
    doc.endInteraction();
    EXPECT_EQ(doc.undoStack()->count(), 0);
    EXPECT_EQ(doc.scene(), core::defaultScene());
}

TEST(DocumentUndo, undoingAnAddKeepsTheSelectionInRange)
{
    ui::Document doc;
    doc.setScene(core::ballScene(), {});  // one object, two lights
    QSignalSpy selection(&doc, &ui::Document::selectedLightChanged);
    const int added = doc.addLight(core::LightType::Spot);
    EXPECT_EQ(added, 2);
    EXPECT_EQ(doc.selectedLight(), 2);
    EXPECT_GE(doc.scene().lights[2].cutoffDeg, 30.0);  // the type's, or wider to cover the ball
    doc.undoStack()->undo();
    EXPECT_EQ(doc.scene().lights.size(), 2u);
    EXPECT_EQ(doc.selectedLight(), 1);
    EXPECT_EQ(selection.count(), 2);
    EXPECT_EQ(doc.duplicateLight(0), 1);
    EXPECT_EQ(doc.scene().lights[1].name, "ambient copy");
    EXPECT_EQ(doc.addObject(core::GeometryKind::Cube), 1);
    EXPECT_EQ(doc.selectedObject(), 1);
    EXPECT_TRUE(doc.removeObject(0));
    EXPECT_EQ(doc.selectedObject(), 0);
    EXPECT_EQ(doc.scene().objects[0].geometry.kind, core::GeometryKind::Cube);
    EXPECT_EQ(doc.addObject(core::GeometryKind::File), -1);
}

TEST(DocumentUndo, segmentsAreClampedAndOpeningAFileStartsANewHistory)
{
    ui::Document doc;
    core::Object o = doc.scene().objects[0];
    o.geometry.segments = 2;
    EXPECT_TRUE(doc.setObject(0, o));
    EXPECT_EQ(doc.scene().objects[0].geometry.segments, ui::Document::kMinSegments);
    o.geometry.segments = 100000;
    EXPECT_TRUE(doc.setObject(0, o));
    EXPECT_EQ(doc.scene().objects[0].geometry.segments, core::kMaxSphereSegments);
    core::Scene other = core::ballScene();
    other.background = core::Color(1.0, 0.0, 0.0);
    doc.setScene(other, QStringLiteral("other.json"));
    EXPECT_EQ(doc.undoStack()->count(), 0);
    EXPECT_TRUE(doc.resetToDefaults());
    EXPECT_EQ(doc.scene(), core::defaultScene());
    doc.undoStack()->undo();
    EXPECT_EQ(doc.scene(), other);
}

TEST(ScenePanel, frameAllCentresTheObjectsAndKeepsTheViewDirection)
{
    core::Scene s = core::ballScene();
    s.objects[0].transform.translate = {5.0, 0.0, 0.0};
    const core::Camera c = ui::ScenePanel::frameAll(s, {});
    EXPECT_NEAR(glm::distance(c.target, glm::dvec3(5.0, 0.0, 0.0)), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(glm::normalize(c.eye - c.target), glm::dvec3(0.0, 0.0, 1.0)), 1.0, 1e-12);
    // The bounding sphere (radius √3) fits: distance · sin(fov / 2) ≥ radius.
    EXPECT_GE(glm::length(c.eye - c.target) * std::sin(glm::radians(c.fovYDeg / 2.0)), std::sqrt(3.0));
}

}  // namespace

int main(int argc, char **argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    if (::testing::GTEST_FLAG(list_tests))
        return RUN_ALL_TESTS();  // test discovery needs no display
    // The window remembers its layout in QSettings: keep the tests' away from the user's.
    QTemporaryDir config;
    qputenv("XDG_CONFIG_HOME", config.path().toLocal8Bit());
    QSurfaceFormat::setDefaultFormat(ui::Viewport::requestedFormat());
    QApplication app(argc, argv);
    return RUN_ALL_TESTS();
}
