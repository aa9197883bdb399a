#include "ui/panels/scenepanel.h"

#include "core/view/cameragestures.h"
#include "core/view/framing.h"
#include "ui/editing/document.h"
#include "ui/editing/inputfeedback.h"
#include "ui/widgets/briefcombobox.h"
#include "ui/widgets/colorbutton.h"
#include "ui/widgets/colorfield.h"
#include "ui/widgets/numberslider.h"
#include "ui/widgets/numberspinbox.h"
#include "ui/widgets/viewport.h"

#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ui {

namespace {

QColor toQColor(const core::Color &c)
{
    return QColor::fromRgbF(float(std::clamp(c.r, 0.0, 1.0)), float(std::clamp(c.g, 0.0, 1.0)),
                            float(std::clamp(c.b, 0.0, 1.0)));
}

void selectData(QComboBox *box, int value)
{
    const QSignalBlocker block(box);
    box->setCurrentIndex(box->findData(value));
}

}  // namespace

core::Camera ScenePanel::frameAll(const core::Scene &scene, const core::MeshList &meshes)
{
    return core::frameObjects(scene, meshes);
}

ScenePanel::ScenePanel(Document *document, Viewport *viewport, QWidget *parent) :
    QWidget(parent), m_document(document), m_viewport(viewport)
{
    auto *layout = new QVBoxLayout(this);
    auto *shading = new QGroupBox(tr("Shading"), this);
    auto *form = new QFormLayout(shading);
    // Closed, the boxes show short names (the dock stays narrow); their lists the full entries.
    auto *reflection = new BriefComboBox(shading);
    reflection->addChoice(tr("Phong"), tr("Phong: max(r·v, 0)^α"), int(core::Reflection::Phong));
    reflection->addChoice(tr("Blinn-Phong"), tr("Blinn-Phong: max(n·h, 0)^α"), int(core::Reflection::BlinnPhong));
    reflection->setExplanation(tr("The specular term: Phong uses r = 2(n·l)n − l against v; Blinn-Phong uses "
                                  "h = normalize(l + v) against n"));
    m_reflection = reflection;
    form->addRow(tr("reflection"), m_reflection);
    auto *interpolation = new BriefComboBox(shading);
    interpolation->addChoice(tr("flat"), tr("flat (one normal per face)"), int(core::Interpolation::Flat));
    interpolation->addChoice(tr("Gouraud"), tr("Gouraud (colour interpolated)"), int(core::Interpolation::Gouraud));
    interpolation->addChoice(tr("Phong"), tr("Phong (normal interpolated)"), int(core::Interpolation::Phong));
    interpolation->setExplanation(
        tr("Where the equation is evaluated: per face (flat), per vertex with the colour "
           "interpolated (Gouraud) or per pixel with n interpolated (Phong)"));
    m_interpolation = interpolation;
    form->addRow(tr("interpolation"), m_interpolation);
    if (m_viewport) {
        auto *termView = new BriefComboBox(shading);
        termView->addChoice(tr("combined"), tr("combined"), int(core::TermView::Combined));
        termView->addChoice(tr("ambient"), tr("ambient only: Σ k_a ⊙ I"), int(core::TermView::Ambient));
        termView->addChoice(tr("diffuse"), tr("diffuse only: k_d ⊙ I · max(n·l, 0)"), int(core::TermView::Diffuse));
        termView->addChoice(tr("specular"), tr("specular only: k_s ⊙ I · max(r·v, 0)^α"),
                            int(core::TermView::Specular));
        termView->addChoice(tr("visibility V"), tr("visibility V of the selected light (grey)"),
                            int(core::TermView::Visibility));
        termView->setExplanation(
            tr("Which terms of the sum the viewport shows (a view option: not saved, not undone)"));
        m_termView = termView;
        form->addRow(tr("term view"), m_termView);
        connect(m_termView, &QComboBox::activated, this, [this](int row) {
            m_viewport->setTermView(core::TermView(m_termView->itemData(row).toInt()));
        });
        // The View menu sets the term view too; every repaint after it brings the combo along.
        connect(m_viewport, &Viewport::frameRendered, this, &ScenePanel::syncTermView);
    }
    m_encoding = new QComboBox(shading);
    m_encoding->addItem(tr("direct"), int(core::Encoding::Direct));
    m_encoding->addItem(tr("sRGB"), int(core::Encoding::Srgb));
    m_encoding->setToolTip(tr(
        "output.encoding: the clamped colour written as is (direct) or through the sRGB transfer function"));
    form->addRow(tr("encoding"), m_encoding);
    m_background = new ColorButton(shading);
    m_background->setDialogTitle(tr("Background colour"));
    m_background->setToolTip(
        tr("background: the colour of pixels no object covers (clamped and encoded like the rest)"));
    form->addRow(tr("background"), m_background);
    layout->addWidget(shading);

    // CONTRACT §5, the lecture's second half: which equation the renderers solve.
    auto *illumination = new QGroupBox(tr("Illumination"), this);
    illumination->setObjectName(QStringLiteral("illuminationGroup"));
    auto *illuminationForm = new QFormLayout(illumination);
    auto *model = new BriefComboBox(illumination);
    model->addChoice(tr("local"), tr("local (Phong, shadows)"), int(core::IlluminationModel::Local));
    model->addChoice(tr("global"), tr("global (path traced)"), int(core::IlluminationModel::Global));
    m_model = model;
    model->setExplanation(tr("illumination.model: local solves the Phong equation with its shadows; global "
                           "adds the light every surface sends on — k_d ⊙ (1/π)∫L_in(n·ω)dω + k_m ⊙ "
                           "L_in(mirror) — path traced in the Global view (F7), its export and "
                           "phong-render. The viewport always shows the local model."));
    illuminationForm->addRow(tr("model"), m_model);
    m_bounces = new NumberSlider(0.0, double(core::kMaxBounces), 0.0, double(core::kMaxBounces), 0, illumination,
                                 core::kMaxBounces);
    m_bounces->setLabel(tr("bounces"));
    m_bounces->setTermToolTip(tr("bounces B — at depth B the integral terms are left out: 0 is the local "
                                 "model with every light shadowed"));
    illuminationForm->addRow(tr("bounces B"), m_bounces);
    m_environment = new ColorButton(illumination);
    m_environment->setDialogTitle(tr("Environment colour"));
    m_environment->setToolTip(tr("environment — the radiance a ray that meets nothing receives (global model)"));
    m_environmentField = new ColorField(illumination);
    m_environmentField->setToolTip(tr("environment as red, green, blue (linear; above 1 allowed); Enter applies"));
    // The swatch, and the floats on a row of their own (the dock stays narrow).
    illuminationForm->addRow(tr("environment"), m_environment);
    illuminationForm->addRow(QString(), m_environmentField);
    layout->addWidget(illumination);

    auto *camera = new QGroupBox(tr("Camera"), this);
    auto *cameraForm = new QFormLayout(camera);
    // eye, target and up: three boxes a row, each typed value one undo step; a camera the
    // contract refuses (eye = target, up along the view) keeps the old one and says why.
    static const char *const rowNames[3] = {"eye", "target", "up"};
    static const char *const rowTips[3] = {"the eye's position", "the point looked at",
                                           "which way is up in the picture (not along the view)"};
    for (int row = 0; row < 3; ++row) {
        auto *line = new QHBoxLayout;
        line->setSpacing(2);
        for (int axis = 0; axis < 3; ++axis) {
            auto *box = new NumberSpinBox(camera);
            box->setObjectName(QStringLiteral("camera_%1_%2").arg(QLatin1String(rowNames[row])).arg(axis));
            box->setAllowedRange(-1e6, 1e6);
            box->setDecimals(3);
            box->setButtonSymbols(QAbstractSpinBox::NoButtons);
            box->setTrimsTrailingZeros(true);
            box->setMinimumWidth(40);
            box->setNormalToolTip(
                tr("camera.%1[%2]: %3").arg(QLatin1String(rowNames[row])).arg(axis).arg(tr(rowTips[row])));
            line->addWidget(box, 1);
            m_cameraFields[size_t(row)][size_t(axis)] = box;
            box->setKeyboardTracking(false);  // valueChanged on Enter or leaving the box
            connect(box, &QDoubleSpinBox::valueChanged, this, [this, row, axis, box](double v) {
                core::Camera c = m_document->scene().camera;
                glm::dvec3 &vec = row == 0 ? c.eye : row == 1 ? c.target : c.up;
                if (vec[axis] == v)
                    return;
                if (!box->allows(v)) {
                    box->setInvalid(box->rangeReason(v));
                    InputFeedback::reportRejected(
                        tr("Not applied: camera %1: %2")
                            .arg(QLatin1String(rowNames[row]), box->rangeReason(v)));
                    return;
                }
                vec[axis] = v;
                m_document->endInteraction();
                const int before = InputFeedback::rejectionCount();
                const bool applied = m_document->setCamera(c, QStringLiteral("camera:fields"));
                m_document->endInteraction();
                if (!applied && InputFeedback::rejectionCount() != before)
                    box->setInvalid(InputFeedback::lastReason());
                else
                    box->setInvalid({});
            });
        }
        cameraForm->addRow(tr(rowNames[row]), line);
    }
    m_fov = new NumberSlider(5.0, 120.0, 0.1, 179.9, 1, camera, 1150);
    m_fov->setTermToolTip(tr("fovYDeg — vertical field of view of the perspective camera (0, 180)"));
    cameraForm->addRow(tr("field of view °"), m_fov);
    auto *buttons = new QHBoxLayout;
    m_frameAll = new QPushButton(tr("Frame all"), camera);
    m_frameAll->setToolTip(tr("Look at the centre of all objects from a distance that fits them (F)"));
    m_resetCamera = new QPushButton(tr("Reset"), camera);
    m_resetCamera->setToolTip(tr("The default scene's camera (Ctrl+0)"));
    buttons->addWidget(m_frameAll);
    buttons->addWidget(m_resetCamera);
    cameraForm->addRow(buttons);
    layout->addWidget(camera);
    layout->addStretch(1);

    const auto setShading = [this] {
        core::Shading s;
        s.reflection = core::Reflection(m_reflection->currentData().toInt());
        s.interpolation = core::Interpolation(m_interpolation->currentData().toInt());
        m_document->setShading(s);
    };
    connect(m_reflection, &QComboBox::activated, this, setShading);
    connect(m_interpolation, &QComboBox::activated, this, setShading);
    connect(m_encoding, &QComboBox::activated, this,
            [this](int row) { m_document->setEncoding(core::Encoding(m_encoding->itemData(row).toInt())); });
    connect(m_background, &ColorButton::colorChosen, this, [this](const QColor &c) {
        m_document->endInteraction();
        m_document->setBackground(core::Color(c.redF(), c.greenF(), c.blueF()));
        m_document->endInteraction();
    });
    const auto editIllumination = [this](const QString &key, const auto &change) {
        core::Illumination i = m_document->scene().illumination;
        change(i);
        if (!m_document->setIllumination(i, key))
            refresh();
    };
    connect(m_model, &QComboBox::activated, this, [this, editIllumination](int row) {
        m_document->endInteraction();
        editIllumination(QStringLiteral("illumination:model"), [&](core::Illumination &i) {
            i.model = core::IlluminationModel(m_model->itemData(row).toInt());
        });
        m_document->endInteraction();
    });
    connect(m_bounces, &NumberSlider::valueEdited, this, [editIllumination](double v) {
        editIllumination(QStringLiteral("illumination:bounces"),
                         [&](core::Illumination &i) { i.bounces = int(std::lround(v)); });
    });
    connect(m_bounces, &NumberSlider::interactionStarted, this,
            [this] { m_document->beginInteraction(QStringLiteral("illumination:bounces")); });
    connect(m_bounces, &NumberSlider::interactionFinished, m_document, &Document::endInteraction);
    const auto setEnvironment = [this, editIllumination](const core::Color &c) {
        m_document->endInteraction();  // a picked or typed colour is a step of its own
        editIllumination(QStringLiteral("illumination:environment"),
                         [&](core::Illumination &i) { i.environment = c; });
        m_document->endInteraction();
    };
    connect(m_environment, &ColorButton::colorChosen, this,
            [setEnvironment](const QColor &c) { setEnvironment(core::Color(c.redF(), c.greenF(), c.blueF())); });
    connect(m_environmentField, &ColorField::colorEdited, this, setEnvironment);
    connect(m_fov, &NumberSlider::valueEdited, this, [this](double v) {
        core::Camera c = m_document->scene().camera;
        c.fovYDeg = v;
        if (!m_document->setCamera(c, QStringLiteral("camera:fov")))
            refresh();
    });
    connect(m_fov, &NumberSlider::interactionStarted, this,
            [this] { m_document->beginInteraction(QStringLiteral("camera:fov")); });
    connect(m_fov, &NumberSlider::interactionFinished, m_document, &Document::endInteraction);
    connect(m_frameAll, &QPushButton::clicked, this, &ScenePanel::frameAllObjects);
    connect(m_resetCamera, &QPushButton::clicked, this, &ScenePanel::resetCamera);
    connect(m_document, &Document::changed, this, &ScenePanel::refresh);
    refresh();
}

void ScenePanel::frameAllObjects()
{
    m_document->endInteraction();
    m_document->setCamera(frameAll(m_document->scene(), m_document->objectMeshes()),
                          QStringLiteral("camera:frame"));
    m_document->endInteraction();
}

void ScenePanel::resetCamera()
{
    m_document->endInteraction();
    m_document->setCamera(core::defaultScene().camera, QStringLiteral("camera:reset"));
    m_document->endInteraction();
}

void ScenePanel::showAxisView(int view)
{
    m_document->endInteraction();
    m_document->setCamera(core::axisView(m_document->scene().camera, core::AxisView(view)),
                          QStringLiteral("camera:axis"));
    m_document->endInteraction();
}

void ScenePanel::showEvent(QShowEvent *event)
{
    QWidget::showEvent(event);
    syncTermView();
}

void ScenePanel::syncTermView()
{
    if (m_termView && m_viewport)
        selectData(m_termView, int(m_viewport->termView()));
}

void ScenePanel::refresh()
{
    const core::Scene &s = m_document->scene();
    selectData(m_reflection, int(s.shading.reflection));
    selectData(m_interpolation, int(s.shading.interpolation));
    selectData(m_encoding, int(s.encoding));
    m_background->setColor(toQColor(s.background));
    m_fov->setValue(s.camera.fovYDeg);
    selectData(m_model, int(s.illumination.model));
    m_bounces->setValue(double(s.illumination.bounces));
    m_environment->setColor(toQColor(s.illumination.environment));
    m_environmentField->setColor(s.illumination.environment);
    const glm::dvec3 *vectors[3] = {&s.camera.eye, &s.camera.target, &s.camera.up};
    for (int row = 0; row < 3; ++row)
        for (int axis = 0; axis < 3; ++axis) {
            NumberSpinBox *box = m_cameraFields[size_t(row)][size_t(axis)];
            if (box->hasFocus() && box->isInvalid())
                continue;  // the user's rejected text stays shown with its reason
            if (box->showsValue((*vectors[row])[axis]) && !box->isInvalid())
                continue;  // unchanged (an α drag refreshes this panel at every step)
            const QSignalBlocker block(box);
            box->setValue((*vectors[row])[axis]);
            box->setInvalid({});
        }
    syncTermView();
}

}  // namespace ui
