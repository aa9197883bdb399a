#include "ui/panels/objectspanel.h"

#include "core/model/names.h"
#include "core/model/validation.h"
#include "ui/editing/document.h"
#include "ui/widgets/numberslider.h"

#include <QCheckBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QPushButton>
#include <QSignalBlocker>
#include <QToolButton>
#include <QVBoxLayout>

#include <cmath>

namespace ui {

namespace {
const char *const kAxes[3] = {"x", "y", "z"};
}

ObjectsPanel::ObjectsPanel(Document *document, QWidget *parent) : QWidget(parent), m_document(document)
{
    auto *layout = new QVBoxLayout(this);
    m_list = new QListWidget(this);
    m_list->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
    m_list->setToolTip(
        tr("The selected object's material is edited in the Material dock. Double-click to rename."));
    layout->addWidget(m_list, 1);

    auto *buttons = new QHBoxLayout;
    auto *add = new QToolButton(this);
    add->setText(tr("Add"));
    add->setPopupMode(QToolButton::InstantPopup);
    auto *menu = new QMenu(add);
    const auto kinds = core::enumNames<core::GeometryKind>();  // the builtins, in file-format words
    for (size_t k = 0; k < kinds.size() && k < m_addActions.size(); ++k) {
        const QString name = QString::fromUtf8(kinds[k].name);
        QAction *a = menu->addAction(name);
        a->setObjectName(QStringLiteral("add_%1").arg(name));
        connect(a, &QAction::triggered, this, [this, kind = kinds[k].value] { m_document->addObject(kind); });
        m_addActions[k] = a;
    }
    add->setMenu(menu);
    m_remove = new QPushButton(tr("Remove"), this);
    auto *duplicate = new QPushButton(tr("Duplicate"), this);
    duplicate->setObjectName(QStringLiteral("duplicateObjectButton"));
    duplicate->setToolTip(tr("A copy of the selected object, placed beside the others (Ctrl+D)"));
    buttons->addWidget(add);
    buttons->addWidget(duplicate);
    buttons->addWidget(m_remove);
    connect(duplicate, &QPushButton::clicked, this,
            [this] { m_document->duplicateObject(m_document->selectedObject()); });
    buttons->addStretch(1);
    layout->addLayout(buttons);
    connect(m_remove, &QPushButton::clicked, this,
            [this] { m_document->removeObject(m_document->selectedObject()); });

    m_details = new QWidget(this);
    auto *details = new QVBoxLayout(m_details);
    details->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_details);

    m_segmentsRow = new QWidget(m_details);
    auto *segmentsForm = new QFormLayout(m_segmentsRow);
    segmentsForm->setContentsMargins(0, 0, 0, 0);
    m_segments = new NumberSlider(Document::kMinSegments, core::kMaxSphereSegments, Document::kMinSegments,
                                  core::kMaxSphereSegments, 0, m_segmentsRow,
                                  core::kMaxSphereSegments - Document::kMinSegments);
    m_segments->setTermToolTip(tr("Sphere tessellation: N longitudes and N/2 latitudes; coarse spheres show "
                                  "flat against Gouraud against Phong interpolation"));
    segmentsForm->addRow(tr("segments"), m_segments);
    details->addWidget(m_segmentsRow);
    m_castsShadows = new QCheckBox(tr("casts shadows"), m_details);
    m_castsShadows->setToolTip(tr("castsShadows: the object's surfaces hide the lights that have shadows on "
                                  "(V of their term); off, light passes through it (it is still lit)"));
    details->addWidget(m_castsShadows);
    connect(m_castsShadows, &QCheckBox::toggled, this, [this](bool on) {
        const int index = m_document->selectedObject();
        const auto &objects = m_document->scene().objects;
        if (m_refreshing || index < 0 || size_t(index) >= objects.size())
            return;
        core::Object o = objects[size_t(index)];
        o.castsShadows = on;
        m_document->setObject(index, o, mergeKey(QStringLiteral("castsShadows")));
        m_document->endInteraction();
    });
    connectNumber(m_segments, QStringLiteral("segments"),
                  [](core::Object &o, double v) { o.geometry.segments = int(std::lround(v)); });

    const struct
    {
        const char *title;
        std::array<NumberSlider *, 3> *controls;
        double sliderMin, sliderMax, spinMin, spinMax;
        const char *tip;
    } groups[3] = {
        {"Translate", &m_translate, -10.0, 10.0, -1e6, 1e6,
         "T of M = T · Rz · Ry · Rx · S: moves the object (scene units)"},
        {"Rotate °", &m_rotate, -180.0, 180.0, -3600.0, 3600.0,
         "Rx, Ry, Rz of M = T · Rz · Ry · Rx · S (degrees, counter-clockwise seen from the axis' positive end)"},
        {"Scale", &m_scale, 0.01, 10.0, 1e-4, 1e6,
         "S of M = T · Rz · Ry · Rx · S; normals use the inverse transpose"}};
    for (int g = 0; g < 3; ++g) {
        auto *box = new QGroupBox(tr(groups[g].title), m_details);
        auto *form = new QFormLayout(box);
        for (int axis = 0; axis < 3; ++axis) {
            auto *control = new NumberSlider(groups[g].sliderMin, groups[g].sliderMax, groups[g].spinMin,
                                             groups[g].spinMax, 3, box);
            control->setTermToolTip(tr("%1 (%2)").arg(tr(groups[g].tip), QLatin1String(kAxes[axis])));
            form->addRow(QLatin1String(kAxes[axis]), control);
            (*groups[g].controls)[size_t(axis)] = control;
            const QString key =
                QStringLiteral("%1.%2").arg(QLatin1String(groups[g].title), QLatin1String(kAxes[axis]));
            if (g == 0)
                connectNumber(control, key,
                              [axis](core::Object &o, double v) { o.transform.translate[axis] = v; });
            else if (g == 1)
                connectNumber(control, key,
                              [axis](core::Object &o, double v) { o.transform.rotateDeg[axis] = v; });
            else
                connectNumber(control, key,
                              [axis](core::Object &o, double v) { o.transform.scale[axis] = v; });
        }
        details->addWidget(box);
    }
    details->addStretch(1);

    connect(m_list, &QListWidget::currentRowChanged, this, [this](int row) {
        if (!m_refreshing && row >= 0)
            m_document->setSelectedObject(row);
    });
    connect(m_list, &QListWidget::itemChanged, this, [this](QListWidgetItem *item) {
        if (m_refreshing)
            return;
        const int index = m_list->row(item);
        const auto &objects = m_document->scene().objects;
        if (index < 0 || size_t(index) >= objects.size())
            return;
        core::Object o = objects[size_t(index)];
        o.name = item->text().toStdString();
        m_document->setObject(index, o, QStringLiteral("object:%1:name").arg(index));
        m_document->endInteraction();
    });
    connect(m_document, &Document::changed, this, &ObjectsPanel::refresh);
    connect(m_document, &Document::selectedObjectChanged, this, &ObjectsPanel::refresh);
    refresh();
}

QString ObjectsPanel::mergeKey(const QString &control) const
{
    return QStringLiteral("object:%1:%2").arg(m_document->selectedObject()).arg(control);
}

void ObjectsPanel::connectNumber(NumberSlider *control, const QString &controlKey,
                                 std::function<void(core::Object &, double)> apply)
{
    connect(control, &NumberSlider::valueEdited, this, [this, controlKey, apply](double v) {
        const int index = m_document->selectedObject();
        const auto &objects = m_document->scene().objects;
        if (index < 0 || size_t(index) >= objects.size())
            return;
        core::Object o = objects[size_t(index)];
        apply(o, v);
        if (!m_document->setObject(index, o, mergeKey(controlKey)) && !(o == objects[size_t(index)]))
            refresh();  // rejected (CONTRACT §2): show the document's value
    });
    connect(control, &NumberSlider::interactionStarted, this,
            [this, controlKey] { m_document->beginInteraction(mergeKey(controlKey)); });
    connect(control, &NumberSlider::interactionFinished, m_document, &Document::endInteraction);
}

void ObjectsPanel::refresh()
{
    const auto &objects = m_document->scene().objects;
    {
        const QSignalBlocker block(m_list);
        m_refreshing = true;
        while (m_list->count() > int(objects.size()))
            delete m_list->takeItem(m_list->count() - 1);
        for (size_t k = 0; k < objects.size(); ++k) {
            QListWidgetItem *item = m_list->item(int(k));
            if (!item) {
                item = new QListWidgetItem(m_list);
                item->setFlags(item->flags() | Qt::ItemIsEditable);
            }
            item->setText(QString::fromStdString(objects[k].name));
        }
        m_list->setCurrentRow(m_document->selectedObject());
        m_refreshing = false;
    }
    const int index = m_document->selectedObject();
    const bool valid = index >= 0 && size_t(index) < objects.size();
    m_remove->setEnabled(valid);
    m_details->setEnabled(valid);
    if (!valid)
        return;
    const core::Object &o = objects[size_t(index)];
    m_segmentsRow->setVisible(o.geometry.kind == core::GeometryKind::Sphere);
    m_segments->setValue(o.geometry.segments);
    {
        const QSignalBlocker block(m_castsShadows);
        m_castsShadows->setChecked(o.castsShadows);
    }
    for (int axis = 0; axis < 3; ++axis) {
        m_translate[size_t(axis)]->setValue(o.transform.translate[axis]);
        m_rotate[size_t(axis)]->setValue(o.transform.rotateDeg[axis]);
        m_scale[size_t(axis)]->setValue(o.transform.scale[axis]);
    }
}

}  // namespace ui
