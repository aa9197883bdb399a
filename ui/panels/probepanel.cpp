#include "ui/panels/probepanel.h"

#include "core/model/lighttypes.h"

#include "ui/editing/document.h"
#include "ui/widgets/viewport.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace ui {

namespace {

QString rgb(const glm::dvec3 &c)
{
    return QStringLiteral("%1  %2  %3").arg(c.r, 0, 'f', 4).arg(c.g, 0, 'f', 4).arg(c.b, 0, 'f', 4);
}

QString vec(const glm::dvec3 &v)
{
    return QStringLiteral("(%1, %2, %3)").arg(v.x, 0, 'f', 3).arg(v.y, 0, 'f', 3).arg(v.z, 0, 'f', 3);
}

QString typeName(core::LightType t)
{
    const std::string_view name = core::lightTypeInfo(t).name;
    return QString::fromLatin1(name.data(), qsizetype(name.size()));
}

}  // namespace

ProbePanel::ProbePanel(Document *document, Viewport *viewport, QWidget *parent) :
    QWidget(parent), m_document(document), m_viewport(viewport), m_where(new QLabel(this)),
    m_table(new QTableWidget(0, 6, this))
{
    m_where->setWordWrap(true);
    m_where->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_table->setHorizontalHeaderLabels(
        {tr("light"), tr("ambient"), tr("diffuse"), tr("specular"), tr("sum"), tr("V")});
    m_table->horizontalHeaderItem(1)->setToolTip(tr("k_a ⊙ I (ambient lights only)"));
    m_table->horizontalHeaderItem(2)->setToolTip(tr("f_att · f_spot · k_d ⊙ I · max(n·l, 0)"));
    m_table->horizontalHeaderItem(3)->setToolTip(
        tr("f_att · f_spot · k_s ⊙ I · max(r·v, 0)^α  (Blinn-Phong: max(n·h, 0)^α)"));
    m_table->horizontalHeaderItem(5)->setToolTip(
        tr("V — the fraction of the light seen from the point past the objects that cast shadows "
           "(CONTRACT §4; 1 for a light without shadows); diffuse and specular include it"));
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->verticalHeader()->setVisible(false);
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    auto *legend = new QLabel(tr("Arrows: <span style='color:#ffd91a'>l</span> to the light, "
                                 "<span style='color:#4080ff'>n</span> normal, "
                                 "<span style='color:#33e64d'>v</span> to the eye, "
                                 "<span style='color:#ff4033'>r</span> reflected l, "
                                 "<span style='color:#f24df2'>h</span> half vector (Blinn-Phong). "
                                 "Values are linear RGB before clamping."),
                              this);
    legend->setWordWrap(true);
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(m_where);
    layout->addWidget(m_table, 1);
    layout->addWidget(legend);
    connect(m_viewport, &Viewport::probeChanged, this, &ProbePanel::refresh);
    refresh();
}

void ProbePanel::refresh()
{
    const Probe &probe = m_viewport->probe();
    if (!probe.valid) {
        m_where->setText(tr("No probe: Ctrl+click a surface in the viewport (or turn on View → Probe Tool "
                            "and click)."));
        m_table->setRowCount(0);
        return;
    }
    const core::Scene &scene = m_document->scene();
    const QString object = size_t(probe.objectIndex) < scene.objects.size()
                               ? QString::fromStdString(scene.objects[size_t(probe.objectIndex)].name)
                               : QString();
    m_where->setText(tr("%1 (%2)  p = %3  n = %4  v = %5")
                         .arg(object, QString::fromStdString(probe.material.name), vec(probe.p), vec(probe.n),
                              vec(probe.v)));
    m_table->setRowCount(int(probe.lights.size()) + 1);
    const auto setRow = [this](int row, const QString &name, const core::Terms<double> &t, const QString &V) {
        const QString cells[6] = {name, rgb(t.ambient), rgb(t.diffuse), rgb(t.specular), rgb(t.sum()), V};
        for (int c = 0; c < 6; ++c)
            m_table->setItem(row, c, new QTableWidgetItem(cells[c]));
    };
    for (size_t i = 0; i < probe.lights.size(); ++i) {
        const core::Light &l = scene.lights[size_t(probe.lights[i].lightIndex)];
        const QString name =
            l.name.empty() ? tr("light %1").arg(probe.lights[i].lightIndex) : QString::fromStdString(l.name);
        const QString V = core::usesField(l.type, core::kFieldShadows)
                              ? QString::number(probe.lights[i].V, 'f', 4)
                              : QString();
        setRow(int(i), tr("%1 (%2)").arg(name, typeName(l.type)), probe.lights[i].terms, V);
    }
    setRow(int(probe.lights.size()), tr("total"), probe.total, QString());
}

}  // namespace ui
