#include "ui/widgets/viewlabels.h"

#include "core/model/variantkey.h"
#include "core/view/framing.h"
#include "core/view/placement.h"

#include "ui/editing/document.h"
#include "ui/editing/userwords.h"
#include "ui/gl/gizmos.h"
#include "ui/widgets/viewport.h"

#include <QEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QRect>

#include <algorithm>
#include <cmath>

namespace ui {

namespace {

QString termText(core::TermView term, double exposure)
{
    QString t;
    switch (term) {
    case core::TermView::Combined:
        return QObject::tr("Combined: ambient + diffuse + specular");
    case core::TermView::Ambient:
        t = QObject::tr("Ambient: k_a ⊙ I");
        break;
    case core::TermView::Diffuse:
        t = QObject::tr("Diffuse: k_d ⊙ I · max(n·l, 0)");
        break;
    case core::TermView::Specular:
        t = QObject::tr("Specular: k_s ⊙ I · max(r·v, 0)^α");
        break;
    case core::TermView::Visibility:
        return QObject::tr("Visibility V");  // visibilityText says of which light
    }
    if (exposure != 1.0)
        t += QObject::tr("   (exposure ×%1)").arg(exposure, 0, 'g', 4);
    return t;
}

/// The visibility view's label: which light's V it shows, and why that light when it is not
/// the selected one (core::visibilityViewLight).
QString visibilityText(const core::Scene &scene, int selected)
{
    const int shown = core::visibilityViewLight(scene, selected);
    if (shown < 0)
        return QObject::tr("Visibility V: no light has shadows on, so V = 1 everywhere (Lights → shadows)");
    const QString name = lightLabel(scene, shown);
    if (!scene.lights[size_t(shown)].shadows)
        return QObject::tr("Visibility V of %1: its shadows are off, so V = 1 (white) everywhere").arg(name);
    QString t =
        QObject::tr("Visibility V of %1: white = all of the light seen, grey = penumbra, black = umbra "
                    "or facing away")
            .arg(name);
    if (shown != selected)
        t += selected >= 0 && size_t(selected) < scene.lights.size()
                 ? QObject::tr("\n(%1 casts no shadows: select a light to see its V)")
                       .arg(lightLabel(scene, selected))
                 : QObject::tr("\n(no light selected: select one to see its V)");
    return t;
}

QString materialName(const core::Material &m)
{
    return m.name.empty() ? QObject::tr("(unnamed material)") : QString::fromStdString(m.name);
}

}  // namespace

ViewLabels::ViewLabels(Viewport *viewport, Document *document) :
    QObject(viewport), m_viewport(viewport), m_document(document)
{ }

QLabel *ViewLabels::label(size_t i)
{
    while (m_labels.size() <= i) {
        auto *l = new QLabel(m_viewport);
        l->setObjectName(QStringLiteral("viewLabel%1").arg(m_labels.size()));
        l->setAttribute(Qt::WA_TransparentForMouseEvents);
        l->installEventFilter(this);
        if (m_viewport->host() == ViewportHost::Native) {
            // Over a native window only another native window shows, and it cannot be
            // translucent: an opaque plate.
            l->setAttribute(Qt::WA_NativeWindow);
            l->setStyleSheet(QStringLiteral("QLabel { color: #f0f0f0; background: rgb(24, 24, 28); "
                                            "padding: 2px 6px; }"));
        } else {
            l->setStyleSheet(QStringLiteral("QLabel { color: #f0f0f0; background: rgba(0, 0, 0, 150); "
                                            "padding: 2px 6px; border-radius: 3px; }"));
        }
        l->hide();
        l->raise();
        m_labels.push_back(l);
    }
    return m_labels[i];
}

bool ViewLabels::eventFilter(QObject *watched, QEvent *event)
{
    auto *l = qobject_cast<QLabel *>(watched);
    if (l && event->type() == QEvent::MouseButtonPress && l->property("lightMarker").toBool() &&
        static_cast<QMouseEvent *>(event)->button() == Qt::LeftButton) {
        bringLightIntoView(l->property("lightIndex").toInt());
        return true;
    }
    return QObject::eventFilter(watched, event);
}

void ViewLabels::bringLightIntoView(int light)
{
    const core::Scene &scene = m_document->scene();
    if (light < 0 || size_t(light) >= scene.lights.size())
        return;
    m_document->setSelectedLight(light);
    const core::MeshList &meshes = m_document->objectMeshes();
    const std::optional<glm::dvec3> anchor = gizmoAnchor(scene, core::sceneSphere(scene, meshes), light);
    if (!anchor)
        return;
    // The objects a user looks at (the floor left out) and the light's gizmo, fitted along the
    // current view direction (core::frameBox): the light is then inside the view.
    core::Box box {*anchor, *anchor};
    if (const std::optional<core::Box> objects =
            core::worldBoxWithout(scene, meshes, core::floorObject(scene, meshes))) {
        box.lo = glm::min(box.lo, objects->lo);
        box.hi = glm::max(box.hi, objects->hi);
    }
    core::Camera camera = core::frameBox(scene.camera, box);
    // frameBox fits the vertical field of view; a view narrower than it is tall fits less
    // across: back off until the sphere fits horizontally too.
    const double aspect = double(std::max(m_viewport->width(), 1)) / double(std::max(m_viewport->height(), 1));
    const double halfY = 0.5 * glm::radians(camera.fovYDeg);
    const double halfX = std::atan(aspect * std::tan(halfY));
    if (halfX < halfY)
        camera.eye = camera.target + (camera.eye - camera.target) * (std::sin(halfY) / std::sin(halfX));
    m_document->endInteraction();
    m_document->setCamera(camera, QStringLiteral("camera:frame"));
    m_document->endInteraction();
}

std::vector<QLabel *> ViewLabels::visibleLabels() const
{
    std::vector<QLabel *> out;
    for (QLabel *l : m_labels)
        if (!l->isHidden() && !l->property("lightMarker").toBool())
            out.push_back(l);
    return out;
}

std::vector<QLabel *> ViewLabels::lightMarkers() const
{
    std::vector<QLabel *> out;
    for (QLabel *l : m_labels)
        if (!l->isHidden() && l->property("lightMarker").toBool())
            out.push_back(l);
    return out;
}

void ViewLabels::refresh()
{
    struct Shown
    {
        QString text;
        int x, y;
        bool right;           // anchored at its right edge (the right half of the compare view)
        bool marker = false;  // an off-view light's marker
        int light = -1;       // the marker's light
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
        shown.push_back(
            {tr("B: %1").arg(materialName(m_viewport->compareMaterial())), w - margin, margin, true});
        break;
    }
    case ViewLayout::Single:
        if (m_viewport->termView() == core::TermView::Visibility)
            shown.push_back(
                {visibilityText(m_document->scene(), m_document->selectedLight()), margin, margin, false});
        else if (m_viewport->termView() != core::TermView::Combined)
            shown.push_back({termText(m_viewport->termView(), exposure), margin, margin, false});
        break;
    }
    // Lights whose gizmo is outside the view: a marker at the edge, pointing at it, so the
    // user knows where the light is (the default key light sits beside and behind the eye).
    if (m_viewport->viewLayout() != ViewLayout::FourUp && m_viewport->showGizmos() && w > 0 && h > 0) {
        const core::Scene &scene = m_viewport->viewScene();  // the orthographic view's camera too
        const core::SceneSphere bounds = core::sceneSphere(scene, m_document->objectMeshes());
        const ViewRect rect = viewRects(ViewLayout::Single, w, h, core::TermView::Combined).front();
        const glm::dmat4 view = core::viewMatrix(scene.camera);
        static const char *const arrows[8] = {"→", "↗", "↑", "↖", "←", "↙", "↓", "↘"};
        for (size_t i = 0; i < scene.lights.size(); ++i) {
            const std::optional<glm::dvec3> anchor = gizmoAnchor(scene, bounds, int(i));
            if (!anchor)
                continue;
            const std::optional<glm::dvec2> at = projectToRect(scene.camera, rect, *anchor);
            if (at && rect.contains(at->x, at->y))
                continue;  // its gizmo is in view
            // Direction on screen (y down): from the projection, or from the view-space
            // position when the light is behind the eye.
            glm::dvec2 dir;
            if (at) {
                dir = *at - glm::dvec2(w / 2.0, h / 2.0);
            } else {
                const glm::dvec4 q = view * glm::dvec4(*anchor, 1.0);
                dir = glm::dvec2(q.x, -q.y);
            }
            if (glm::length(dir) < 1e-9)
                continue;
            dir = glm::normalize(dir);
            const double angle = std::atan2(-dir.y, dir.x);  // counter-clockwise, y up
            const int octant = int(std::lround(angle / (M_PI / 4.0)) + 8) % 8;
            // Where the ray from the centre leaves the view, inset by the margin.
            const double tx = std::abs(dir.x) > 1e-9 ? (w / 2.0 - 60.0) / std::abs(dir.x) : 1e9;
            const double ty = std::abs(dir.y) > 1e-9 ? (h / 2.0 - 20.0) / std::abs(dir.y) : 1e9;
            const double t = std::max(0.0, std::min(tx, ty));
            const glm::dvec2 edge = glm::dvec2(w / 2.0, h / 2.0) + t * dir;
            shown.push_back({tr("%1 %2").arg(QString::fromUtf8(arrows[octant]), lightLabel(scene, int(i))),
                             int(edge.x) - 40, int(edge.y) - 10, false, true, int(i)});
        }
    }
    // The view's labels first (they come first in `shown`); a marker that would cover one
    // moves past it, below it in the upper half of the view and above it in the lower half
    // (at 1366×768 the visibility view's two-line label ran under "↗ Point light 1").
    std::vector<QRect> placed;
    for (size_t i = 0; i < m_labels.size() || i < shown.size(); ++i) {
        if (i >= shown.size()) {
            m_labels[i]->hide();
            continue;
        }
        QLabel *l = label(i);
        l->setProperty("lightMarker", shown[i].marker);
        l->setProperty("lightIndex", shown[i].light);
        // A marker is a button: a click selects its light and brings it into view.
        l->setAttribute(Qt::WA_TransparentForMouseEvents, !shown[i].marker);
        l->setCursor(shown[i].marker ? Qt::PointingHandCursor : Qt::ArrowCursor);
        l->setToolTip(shown[i].marker ? tr("Click: select this light and bring it into view") : QString());
        l->setText(shown[i].text);
        l->adjustSize();
        QRect r(QPoint(shown[i].right ? shown[i].x - l->width() : shown[i].x, shown[i].y), l->size());
        if (shown[i].marker) {
            for (int pass = 0; pass < 2; ++pass)  // a move past one label may meet another
                for (const QRect &other : placed)
                    if (r.intersects(other.adjusted(-2, -2, 2, 2)))
                        r.moveTop(r.center().y() < h / 2 ? other.bottom() + 1 + margin
                                                         : other.top() - margin - r.height());
            r.moveLeft(std::clamp(r.left(), 0, std::max(0, w - r.width())));
            r.moveTop(std::clamp(r.top(), 0, std::max(0, h - r.height())));
        }
        placed.push_back(r);
        l->move(r.topLeft());
        l->show();
        l->raise();
    }
}

}  // namespace ui
