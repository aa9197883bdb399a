#include "ui/widgets/viewlabels.h"

#include "ui/editing/document.h"
#include "ui/widgets/viewport.h"

#include <QLabel>

namespace ui {

namespace {

QString termText(core::TermView term, double exposure)
{
    QString t;
    switch (term) {
    case core::TermView::Combined: return QObject::tr("Combined: ambient + diffuse + specular");
    case core::TermView::Ambient: t = QObject::tr("Ambient: k_a ⊙ I"); break;
    case core::TermView::Diffuse: t = QObject::tr("Diffuse: k_d ⊙ I · max(n·l, 0)"); break;
    case core::TermView::Specular: t = QObject::tr("Specular: k_s ⊙ I · max(r·v, 0)^α"); break;
    }
    if (exposure != 1.0)
        t += QObject::tr("   (exposure ×%1)").arg(exposure, 0, 'g', 4);
    return t;
}

QString materialName(const core::Material &m)
{
    return m.name.empty() ? QObject::tr("(unnamed material)") : QString::fromStdString(m.name);
}

} // namespace

ViewLabels::ViewLabels(Viewport *viewport, Document *document)
    : QObject(viewport), m_viewport(viewport), m_document(document)
{
}

QLabel *ViewLabels::label(size_t i)
{
    while (m_labels.size() <= i) {
        auto *l = new QLabel(m_viewport);
        l->setObjectName(QStringLiteral("viewLabel%1").arg(m_labels.size()));
        l->setAttribute(Qt::WA_TransparentForMouseEvents);
        l->setStyleSheet(QStringLiteral("QLabel { color: #f0f0f0; background: rgba(0, 0, 0, 150); "
                                        "padding: 2px 6px; border-radius: 3px; }"));
        l->hide();
        m_labels.push_back(l);
    }
    return m_labels[i];
}

std::vector<QLabel *> ViewLabels::visibleLabels() const
{
    std::vector<QLabel *> out;
    for (QLabel *l : m_labels)
        if (!l->isHidden())
            out.push_back(l);
    return out;
}

void ViewLabels::refresh()
{
    struct Shown
    {
        QString text;
        int x, y;
        bool right;  // anchored at its right edge (the right half of the compare view)
    };
    std::vector<Shown> shown;
    const int w = m_viewport->width(), h = m_viewport->height();
    const double exposure = m_viewport->termExposure();
    const int margin = 6;
    switch (m_viewport->viewLayout()) {
    case ViewLayout::FourUp:
        for (const ViewRect &r : viewRects(ViewLayout::FourUp, w, h, m_viewport->termView()))
            shown.push_back({termText(r.termView, r.termView == core::TermView::Combined ? 1.0 : exposure),
                             r.x + margin, r.y + margin, false});
        break;
    case ViewLayout::Compare: {
        const core::Scene &scene = m_document->scene();
        const int object = m_document->selectedObject();
        const QString a = object >= 0 && object < int(scene.objects.size())
                              ? materialName(scene.objects[size_t(object)].material)
                              : tr("(no object)");
        shown.push_back({tr("A: %1").arg(a), margin, margin, false});
        shown.push_back({tr("B: %1").arg(materialName(m_viewport->compareMaterial())), w - margin, margin, true});
        break;
    }
    case ViewLayout::Single:
        if (m_viewport->termView() != core::TermView::Combined)
            shown.push_back({termText(m_viewport->termView(), exposure), margin, margin, false});
        break;
    }
    for (size_t i = 0; i < m_labels.size() || i < shown.size(); ++i) {
        if (i >= shown.size()) {
            m_labels[i]->hide();
            continue;
        }
        QLabel *l = label(i);
        l->setText(shown[i].text);
        l->adjustSize();
        l->move(shown[i].right ? shown[i].x - l->width() : shown[i].x, shown[i].y);
        l->show();
        l->raise();
    }
}

} // namespace ui
