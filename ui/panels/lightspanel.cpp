#include "ui/panels/lightspanel.h"

#include "core/model/phongshading.h"
#include "core/view/placement.h"

#include "ui/editing/document.h"
#include "ui/editing/userwords.h"
#include "ui/widgets/attenuationplot.h"
#include "ui/widgets/colorbutton.h"
#include "ui/widgets/colorfield.h"
#include "ui/widgets/numberslider.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFont>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QMenu>
#include <QPushButton>
#include <QSignalBlocker>
#include <QToolButton>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace ui {

namespace {

QLatin1String typeName(core::LightType t)
{
    const std::string_view name = core::lightTypeInfo(t).name;
    return QLatin1String(name.data(), qsizetype(name.size()));
}
const char *const kAxes[3] = {"x", "y", "z"};

double maxChannel(const core::Color &c)
{
    return std::max({c.r, c.g, c.b});
}

QColor toQColor(const core::Color &c)
{
    return QColor::fromRgbF(float(std::clamp(c.r, 0.0, 1.0)), float(std::clamp(c.g, 0.0, 1.0)),
                            float(std::clamp(c.b, 0.0, 1.0)));
}

}  // namespace

bool LightsPanel::usesPosition(core::LightType t)
{
    return core::usesField(t, core::kFieldPosition);
}

bool LightsPanel::usesDirection(core::LightType t)
{
    return core::usesField(t, core::kFieldDirection);
}

bool LightsPanel::usesCone(core::LightType t)
{
    return core::usesField(t, core::kFieldCone);
}

bool LightsPanel::usesAttenuation(core::LightType t)
{
    return core::usesField(t, core::kFieldAttenuation);
}

LightsPanel::LightsPanel(Document *document, QWidget *parent) : QWidget(parent), m_document(document)
{
    auto *layout = new QVBoxLayout(this);

    m_list = new QTreeWidget(this);
    m_list->setColumnCount(2);
    m_list->setHeaderLabels({tr("Light"), tr("Type")});
    m_list->setRootIsDecorated(false);
    m_list->setEditTriggers(QAbstractItemView::NoEditTriggers);  // double-click on the name only
    m_list->header()->setSectionResizeMode(0, QHeaderView::Stretch);
    m_list->setToolTip(
        tr("Check box: the light takes part in the sum Σ of the equation. Double-click a name to rename."));
    layout->addWidget(m_list, 1);

    auto *buttons = new QHBoxLayout;
    m_add = new QToolButton(this);
    m_add->setText(tr("Add"));
    m_add->setPopupMode(QToolButton::InstantPopup);
    auto *addMenu = new QMenu(m_add);
    for (const core::LightTypeInfo &info : core::lightTypes()) {
        const core::LightType t = info.type;
        QAction *a = addMenu->addAction(tr("%1 light").arg(typeName(t)));
        a->setObjectName(QStringLiteral("add_%1_light").arg(typeName(t)));
        connect(a, &QAction::triggered, this, [this, t] { m_document->addLight(t); });
        m_addActions[size_t(t)] = a;
    }
    m_add->setMenu(addMenu);
    m_remove = new QPushButton(tr("Remove"), this);
    m_duplicate = new QPushButton(tr("Duplicate"), this);
    buttons->addWidget(m_add);
    buttons->addWidget(m_remove);
    buttons->addWidget(m_duplicate);
    buttons->addStretch(1);
    layout->addLayout(buttons);
    connect(m_remove, &QPushButton::clicked, this,
            [this] { m_document->removeLight(m_document->selectedLight()); });
    connect(m_duplicate, &QPushButton::clicked, this,
            [this] { m_document->duplicateLight(m_document->selectedLight()); });

    m_details = new QWidget(this);
    auto *details = new QVBoxLayout(m_details);
    details->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_details);

    auto *general = new QFormLayout;
    details->addLayout(general);
    m_type = new QComboBox(m_details);
    for (const core::LightTypeInfo &info : core::lightTypes())
        m_type->addItem(typeName(info.type), int(info.type));
    m_type->setToolTip(tr("Light type: ambient adds k_a ⊙ I; point, directional and spot add "
                          "f_att · f_spot · (diffuse + specular)"));
    general->addRow(tr("type"), m_type);
    connect(m_type, &QComboBox::activated, this, [this](int row) {
        editLight("type", [&](core::Light &l) { l.type = core::LightType(m_type->itemData(row).toInt()); });
        m_document->endInteraction();
    });

    auto *intensityRow = new QHBoxLayout;
    m_intensityColor = new ColorButton(m_details);
    m_intensityColor->setDialogTitle(tr("Light colour"));
    m_intensityColor->setToolTip(tr("Colour of I — the light's intensity, multiplied into every term: "
                                    "k_a ⊙ I, k_d ⊙ I · max(n·l, 0), k_s ⊙ I · max(r·v, 0)^α"));
    m_intensity = new NumberSlider(0.0, 1.0, 0.0, 1e6, 3, m_details);
    m_intensity->setLogarithmic(1e-3, 10.0);  // the lecture's intensities span decades
    m_intensity->setLabel(tr("intensity"));
    m_intensity->setTermToolTip(tr("Strength (largest channel) of I — the light's intensity: "
                                   "k_a ⊙ I, k_d ⊙ I · max(n·l, 0), k_s ⊙ I · max(r·v, 0)^α "
                                   "(logarithmic slider, 0.001 … 10; a typed value beyond extends it)"));
    intensityRow->addWidget(m_intensityColor);
    intensityRow->addWidget(m_intensity, 1);
    general->addRow(tr("I (intensity)"), intensityRow);
    m_intensityField = new ColorField(m_details);
    m_intensityField->setToolTip(tr("I as red, green, blue (linear floats, above 1 allowed); Enter applies"));
    general->addRow(QString(), m_intensityField);
    connect(m_intensityField, &ColorField::colorEdited, this, [this](const core::Color &I) {
        m_document->endInteraction();
        editLight("intensityColor", [&](core::Light &l) { l.intensity = I; });
        m_document->endInteraction();
    });
    connect(m_intensityColor, &ColorButton::colorChosen, this, [this](const QColor &chosen) {
        const core::Color c(chosen.redF(), chosen.greenF(), chosen.blueF());
        if (!(maxChannel(c) > 0.0))
            return;  // black carries no hue: use strength 0 instead
        m_unitIntensity = c / maxChannel(c);
        m_document->endInteraction();
        editLight("intensityColor",
                  [&](core::Light &l) { l.intensity = m_unitIntensity * m_intensity->value(); });
        m_document->endInteraction();
    });
    connectNumber(m_intensity, QStringLiteral("intensity"),
                  [this](core::Light &l, double v) { l.intensity = m_unitIntensity * std::max(v, 0.0); });

    m_positionGroup = new QGroupBox(tr("Position"), m_details);
    auto *position = new QFormLayout(m_positionGroup);
    m_directionGroup = new QGroupBox(tr("Direction"), m_details);
    auto *direction = new QFormLayout(m_directionGroup);
    for (int axis = 0; axis < 3; ++axis) {
        m_position[size_t(axis)] = new NumberSlider(-10.0, 10.0, -1e6, 1e6, 3, m_positionGroup);
        m_position[size_t(axis)]->setTermToolTip(
            tr("Light position %1: l = normalize(position − p), d = |position − p| in f_att")
                .arg(QLatin1String(kAxes[axis])));
        position->addRow(QLatin1String(kAxes[axis]), m_position[size_t(axis)]);
        connectNumber(m_position[size_t(axis)], QStringLiteral("position.%1").arg(QLatin1String(kAxes[axis])),
                      [axis](core::Light &l, double v) { l.position[axis] = v; });
        m_direction[size_t(axis)] = new NumberSlider(-1.0, 1.0, -1e6, 1e6, 3, m_directionGroup);
        m_direction[size_t(axis)]->setTermToolTip(
            tr("Direction %1: directional l = −normalize(direction); spot axis s = normalize(direction), "
               "cosγ = (−l)·s")
                .arg(QLatin1String(kAxes[axis])));
        direction->addRow(QLatin1String(kAxes[axis]), m_direction[size_t(axis)]);
        connectNumber(m_direction[size_t(axis)],
                      QStringLiteral("direction.%1").arg(QLatin1String(kAxes[axis])),
                      [axis](core::Light &l, double v) { l.direction[axis] = v; });
    }
    // A spot's "look at": it stays aimed at an object (or a point) as either moves.
    m_aimAt = new QComboBox(m_directionGroup);
    m_aimAt->setObjectName(QStringLiteral("aimAt"));
    m_aimAt->setToolTip(tr("lookAt: what the spot keeps aiming at as it or its target moves (the "
                           "direction follows); \"free\" keeps the direction as typed"));
    direction->insertRow(0, tr("aim at"), m_aimAt);
    connect(m_aimAt, &QComboBox::activated, this, [this](int row) {
        const int choice = m_aimAt->itemData(row).toInt();
        const auto &objects = m_document->scene().objects;
        editLight("lookAt", [&](core::Light &l) {
            if (choice == kAimFree) {
                l.lookAt.reset();
            } else if (choice == kAimPoint) {
                // The point it aims at now, as far away as what it lights (at least 1).
                const core::Vec3 subject =
                    core::placementSubject(m_document->scene(), m_document->objectMeshes(), -1).centre;
                const double d = std::max(glm::length(subject - l.position), 1.0);
                l.lookAt = core::Light::LookAt {{}, l.position + d * core::safeNormalize(l.direction)};
            } else if (choice >= 0 && size_t(choice) < objects.size()) {
                l.lookAt = core::Light::LookAt {objects[size_t(choice)].name, {}};
            }
        });
        m_document->endInteraction();
    });
    details->addWidget(m_positionGroup);
    details->addWidget(m_directionGroup);

    m_spotGroup = new QGroupBox(tr("Spot cone"), m_details);
    auto *spot = new QFormLayout(m_spotGroup);
    m_cutoff = new NumberSlider(0.0, 180.0, 0.0, 180.0, 2, m_spotGroup, 1800);
    m_cutoff->setTermToolTip(
        tr("cutoffDeg — the cone's half-angle: f_spot = 0 where cosγ < cos(cutoff); 180° = a point light"));
    spot->addRow(tr("cutoff °"), m_cutoff);
    connectNumber(m_cutoff, QStringLiteral("cutoff"), [](core::Light &l, double v) { l.cutoffDeg = v; });
    m_exponent = new NumberSlider(0.0, 128.0, 0.0, 1e6, 2, m_spotGroup);
    m_exponent->setTermToolTip(
        tr("exponent — falloff inside the cone: f_spot = max(cosγ, 0)^exponent; 0 lights it evenly"));
    spot->addRow(tr("exponent"), m_exponent);
    connectNumber(m_exponent, QStringLiteral("exponent"), [](core::Light &l, double v) { l.exponent = v; });
    details->addWidget(m_spotGroup);

    m_attenuationGroup = new QGroupBox(tr("Attenuation f_att = 1/(a + b·d + c·d²)"), m_details);
    auto *attenuation = new QFormLayout(m_attenuationGroup);
    const char *const terms[3] = {"a", "b", "c"};
    const QString termTips[3] = {
        tr("a — constant term of f_att = 1/(a + b·d + c·d²)"),
        tr("b — linear term of f_att = 1/(a + b·d + c·d²), d = distance to the light"),
        tr("c — quadratic term of f_att = 1/(a + b·d + c·d²), d = distance to the light")};
    for (int term = 0; term < 3; ++term) {
        m_attenuation[size_t(term)] =
            new NumberSlider(0.0, term == 0 ? 2.0 : 1.0, 0.0, 1e6, 4, m_attenuationGroup);
        m_attenuation[size_t(term)]->setLogarithmic(1e-4, term == 0 ? 10.0 : 1.0);
        m_attenuation[size_t(term)]->setTermToolTip(termTips[term]);
        m_attenuation[size_t(term)]->setLabel(tr("attenuation %1").arg(QLatin1String(terms[term])));
        attenuation->addRow(QLatin1String(terms[term]), m_attenuation[size_t(term)]);
        connectNumber(m_attenuation[size_t(term)],
                      QStringLiteral("attenuation.%1").arg(QLatin1String(terms[term])),
                      [term](core::Light &l, double v) { l.attenuation[term] = v; });
    }
    m_plot = new AttenuationPlot(m_attenuationGroup);
    attenuation->addRow(m_plot);
    details->addWidget(m_attenuationGroup);

    m_shadowGroup = new QGroupBox(tr("Shadows (V)"), m_details);
    auto *shadowForm = new QFormLayout(m_shadowGroup);
    m_shadows = new QCheckBox(tr("casts shadows"), m_shadowGroup);
    m_shadows->setToolTip(tr("shadows: the light's term f_att · f_spot · (diffuse + specular) is multiplied "
                             "by V, the fraction of the light seen from the point past every object that "
                             "casts shadows"));
    shadowForm->addRow(m_shadows);
    connect(m_shadows, &QCheckBox::toggled, this, [this](bool on) {
        if (m_refreshing)
            return;
        editLight("shadows", [&](core::Light &l) { l.shadows = on; });
        m_document->endInteraction();
    });
    constexpr int kSizeSteps = 1000;
    m_radiusRow = new QWidget(m_shadowGroup);
    auto *radiusForm = new QFormLayout(m_radiusRow);
    radiusForm->setContentsMargins(0, 0, 0, 0);
    m_radius = new NumberSlider(0.0, 10.0, 0.0, 1e6, 4, m_radiusRow);
    m_radius->setMapping([](int p) { return logSliderValue(p, kSizeSteps, 1e-3, 10.0); },
                         [](double v) { return logSliderPosition(v, kSizeSteps, 1e-3, 10.0); }, kSizeSteps);
    m_radius->setLabel(tr("radius"));
    m_radius->setTermToolTip(
        tr("radius R — the light is a sphere: points that see all of it are lit, none of "
           "it in the umbra, part of it in the penumbra; 0 = a point, hard shadows "
           "(logarithmic slider, 0.001 … 10)"));
    radiusForm->addRow(tr("radius R"), m_radius);
    shadowForm->addRow(m_radiusRow);
    connectNumber(m_radius, QStringLiteral("radius"), [](core::Light &l, double v) { l.radius = v; });
    m_angularRow = new QWidget(m_shadowGroup);
    auto *angularForm = new QFormLayout(m_angularRow);
    angularForm->setContentsMargins(0, 0, 0, 0);
    m_angularDiameter = new NumberSlider(0.0, 90.0, 0.0, 90.0, 3, m_angularRow);
    m_angularDiameter->setMapping([](int p) { return logSliderValue(p, kSizeSteps, 0.01, 90.0); },
                                  [](double v) { return logSliderPosition(v, kSizeSteps, 0.01, 90.0); },
                                  kSizeSteps);
    m_angularDiameter->setLabel(tr("angular diameter"));
    m_angularDiameter->setTermToolTip(tr("angularDiameterDeg θ — the light is a disc of directions (the sun: "
                                         "0.53°); 0 = hard shadows (logarithmic slider, 0.01° … 90°)"));
    angularForm->addRow(tr("θ °"), m_angularDiameter);
    shadowForm->addRow(m_angularRow);
    connectNumber(m_angularDiameter, QStringLiteral("angularDiameterDeg"),
                  [](core::Light &l, double v) { l.angularDiameterDeg = v; });
    details->addWidget(m_shadowGroup);
    details->addStretch(1);

    connect(m_list, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem *item) {
        if (!m_refreshing && item)
            m_document->setSelectedLight(m_list->indexOfTopLevelItem(item));
    });
    connect(m_list, &QTreeWidget::itemDoubleClicked, this,
            [this](QTreeWidgetItem *item, int) { m_list->editItem(item, 0); });
    connect(m_list, &QTreeWidget::itemChanged, this, &LightsPanel::onItemChanged);
    connect(m_document, &Document::changed, this, [this] {
        refreshList();
        refreshDetails();
    });
    connect(m_document, &Document::selectedLightChanged, this, [this] {
        refreshList();
        refreshDetails();
    });
    connect(m_document, &Document::selectedObjectChanged, this, &LightsPanel::refreshDetails);
    refreshList();
    refreshDetails();
}

double LightsPanel::logSliderValue(int position, int steps, double lo, double hi)
{
    return NumberSlider::logSliderValue(position, steps, lo, hi);
}

int LightsPanel::logSliderPosition(double value, int steps, double lo, double hi)
{
    return NumberSlider::logSliderPosition(value, steps, lo, hi);
}

QString LightsPanel::mergeKey(const QString &control) const
{
    return QStringLiteral("light:%1:%2").arg(m_document->selectedLight()).arg(control);
}

template<typename Edit>
void LightsPanel::editLight(const char *control, Edit edit, bool keepRejected)
{
    const int index = m_document->selectedLight();
    const auto &lights = m_document->scene().lights;
    if (index < 0 || size_t(index) >= lights.size())
        return;
    core::Light l = lights[size_t(index)];
    edit(l);
    // Rejected (e.g. all attenuation terms zero): a number control keeps the typed value,
    // framed red, the reason in the status bar (NumberSlider); other controls show the
    // document's value again.
    if (!m_document->setLight(index, l, mergeKey(QLatin1String(control))) && !(l == lights[size_t(index)]) &&
        !keepRejected)
        refreshDetails();
}

void LightsPanel::connectNumber(NumberSlider *control, const QString &controlKey,
                                std::function<void(core::Light &, double)> apply)
{
    connect(control, &NumberSlider::valueEdited, this, [this, controlKey, apply](double v) {
        editLight(
            controlKey.toLatin1().constData(), [&](core::Light &l) { apply(l, v); }, true);
    });
    connect(control, &NumberSlider::interactionStarted, this,
            [this, controlKey] { m_document->beginInteraction(mergeKey(controlKey)); });
    connect(control, &NumberSlider::interactionFinished, m_document, &Document::endInteraction);
}

void LightsPanel::refreshList()
{
    const auto &lights = m_document->scene().lights;
    const QSignalBlocker block(m_list);
    m_refreshing = true;
    while (m_list->topLevelItemCount() > int(lights.size()))
        delete m_list->takeTopLevelItem(m_list->topLevelItemCount() - 1);
    for (size_t k = 0; k < lights.size(); ++k) {
        QTreeWidgetItem *item = m_list->topLevelItem(int(k));
        if (!item) {
            item = new QTreeWidgetItem(m_list);
            item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled | Qt::ItemIsUserCheckable |
                           Qt::ItemIsEditable);
        }
        const core::Light &l = lights[k];
        // An unnamed light shows the label the viewport and the probe use ("Point light 2"), in
        // italics; it stays unnamed unless the user edits the text.
        const bool unnamed = l.name.empty();
        item->setText(0, unnamed ? lightLabel(m_document->scene(), int(k)) : QString::fromStdString(l.name));
        item->setData(0, Qt::UserRole, unnamed);
        QFont font = item->font(0);
        font.setItalic(unnamed);
        item->setFont(0, font);
        item->setText(1, typeName(l.type));
        item->setCheckState(0, l.enabled ? Qt::Checked : Qt::Unchecked);
    }
    const int selected = m_document->selectedLight();
    m_list->setCurrentItem(selected >= 0 ? m_list->topLevelItem(selected) : nullptr);
    // The list grows with the lights, up to kMaxShownLights rows (the dock scrolls beyond), and
    // the selected light (a new one is selected) is scrolled into view.
    const int rowHeight = std::max(m_list->sizeHintForRow(0), m_list->fontMetrics().height() + 4);
    const int rows = std::clamp(int(lights.size()), 3, kMaxShownLights);
    m_list->setMinimumHeight(m_list->header()->sizeHint().height() + rows * rowHeight +
                             2 * m_list->frameWidth());
    if (QTreeWidgetItem *current = m_list->currentItem())
        m_list->scrollToItem(current);
    m_refreshing = false;
    m_remove->setEnabled(selected >= 0);
    m_duplicate->setEnabled(selected >= 0);
}

void LightsPanel::onItemChanged(QTreeWidgetItem *item, int column)
{
    if (m_refreshing || column != 0)
        return;
    const int index = m_list->indexOfTopLevelItem(item);
    const auto &lights = m_document->scene().lights;
    if (index < 0 || size_t(index) >= lights.size())
        return;
    const bool enabled = item->checkState(0) == Qt::Checked;
    if (enabled != lights[size_t(index)].enabled)
        m_document->setLightEnabled(index, enabled);
    else if (item->text(0).toStdString() != lights[size_t(index)].name &&
             !(item->data(0, Qt::UserRole).toBool() &&
               item->text(0) == lightLabel(m_document->scene(), index)))
        m_document->renameLight(index, item->text(0));
}

void LightsPanel::refreshAimAt(const core::Light &l)
{
    const bool spot = usesPosition(l.type) && usesDirection(l.type);
    m_aimAt->setVisible(spot);
    if (auto *form = qobject_cast<QFormLayout *>(m_directionGroup->layout()))
        if (QWidget *label = form->labelForField(m_aimAt))
            label->setVisible(spot);
    const QSignalBlocker block(m_aimAt);
    m_aimAt->clear();
    m_aimAt->addItem(tr("free (the direction below)"), kAimFree);
    const auto &objects = m_document->scene().objects;
    int current = 0;
    for (size_t i = 0; i < objects.size(); ++i) {
        if (objects[i].name.empty())
            continue;  // a lookAt names its object
        m_aimAt->addItem(tr("object: %1").arg(QString::fromStdString(objects[i].name)), int(i));
        if (l.lookAt && l.lookAt->object == objects[i].name && current == 0)
            current = m_aimAt->count() - 1;
    }
    m_aimAt->addItem(l.lookAt && l.lookAt->object.empty() ? tr("the point (%1, %2, %3)")
                                                                .arg(l.lookAt->point.x, 0, 'g', 4)
                                                                .arg(l.lookAt->point.y, 0, 'g', 4)
                                                                .arg(l.lookAt->point.z, 0, 'g', 4)
                                                          : tr("the point it aims at now"),
                     kAimPoint);
    if (l.lookAt && l.lookAt->object.empty())
        current = m_aimAt->count() - 1;
    m_aimAt->setCurrentIndex(current);
}

void LightsPanel::refreshDetails()
{
    const int index = m_document->selectedLight();
    const auto &scene = m_document->scene();
    const bool valid = index >= 0 && size_t(index) < scene.lights.size();
    m_details->setEnabled(valid);
    if (!valid) {
        m_positionGroup->setVisible(false);
        m_directionGroup->setVisible(false);
        m_spotGroup->setVisible(false);
        m_attenuationGroup->setVisible(false);
        m_shadowGroup->setVisible(false);
        return;
    }
    const core::Light &l = scene.lights[size_t(index)];
    m_type->setCurrentIndex(m_type->findData(int(l.type)));
    const double strength = maxChannel(l.intensity);
    if (strength > 0.0)
        m_unitIntensity = l.intensity / strength;  // a black light keeps the last colour
    m_intensity->setValue(strength);
    m_intensityColor->setColor(toQColor(m_unitIntensity));
    m_intensityField->setColor(l.intensity);
    for (int axis = 0; axis < 3; ++axis) {
        m_position[size_t(axis)]->setValue(l.position[axis]);
        m_direction[size_t(axis)]->setValue(l.direction[axis]);
        m_attenuation[size_t(axis)]->setValue(l.attenuation[axis]);
    }
    refreshAimAt(l);
    m_cutoff->setValue(l.cutoffDeg);
    m_exponent->setValue(l.exponent);
    m_positionGroup->setVisible(usesPosition(l.type));
    m_directionGroup->setVisible(usesDirection(l.type));
    m_spotGroup->setVisible(usesCone(l.type));
    m_attenuationGroup->setVisible(usesAttenuation(l.type));
    m_shadowGroup->setVisible(core::usesField(l.type, core::kFieldShadows));
    m_radiusRow->setVisible(core::usesField(l.type, core::kFieldRadius));
    m_angularRow->setVisible(core::usesField(l.type, core::kFieldAngularDiameter));
    {
        const QSignalBlocker block(m_shadows);
        m_shadows->setChecked(l.shadows);
    }
    m_radius->setValue(l.radius);
    m_angularDiameter->setValue(l.angularDiameterDeg);
    m_radiusRow->setEnabled(l.shadows);
    m_angularRow->setEnabled(l.shadows);
    m_plot->setCoefficients(l.attenuation);
    // The plot reaches past the selected object, whose distance it marks.
    const int object = m_document->selectedObject();
    double marker = -1.0;
    if (object >= 0 && size_t(object) < scene.objects.size())
        marker = glm::length(l.position - scene.objects[size_t(object)].transform.translate);
    m_plot->setMaxDistance(std::max(10.0, marker * 1.5));
    m_plot->setMarker(marker);
}

}  // namespace ui
