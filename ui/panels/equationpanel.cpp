#include "ui/panels/equationpanel.h"

#include "core/model/lightevaluation.h"
#include "ui/editing/document.h"
#include "ui/editing/userwords.h"
#include "ui/widgets/viewport.h"

#include <QFontDatabase>
#include <QMouseEvent>
#include <QPainter>
#include <QScrollArea>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace ui {

std::vector<EquationLight> equationLights(const core::Scene &scene, const core::Material &material,
                                          const glm::dvec3 &p, const glm::dvec3 &n, const glm::dvec3 &v)
{
    return core::evaluateLights(scene, material, p, n, v);
}

namespace {

QString num(double x)
{
    if (x != 0.0 && (std::abs(x) >= 1e5 || std::abs(x) < 1e-3))
        return QString::number(x, 'g', 3);
    return QString::number(x, 'f', 3);
}

QString vec(const glm::dvec3 &c)
{
    return QStringLiteral("(%1, %2, %3)").arg(num(c.x), num(c.y), num(c.z));
}

using Token = EquationView::Token;
using Line = EquationView::Line;

Token text(const QString &s, bool strong = false)
{
    Token t;
    t.text = s;
    t.strong = strong;
    return t;
}

}  // namespace

// ---- EquationView ---------------------------------------------------------------------------

EquationView::EquationView(Document *document, QWidget *parent) : QWidget(parent), m_document(document)
{
    QFont f = QFontDatabase::systemFont(QFontDatabase::FixedFont);
    setFont(f);
    setMouseTracking(true);
    setToolTip(tr(
        "Drag a blue number left or right to change it (Shift: faster, Alt: finer); one drag is one undo step"));
}

void EquationView::setLines(std::vector<Line> lines)
{
    m_lines = std::move(lines);
    const QFontMetricsF fm(font());
    QFont bold = font();
    bold.setBold(true);
    const QFontMetricsF fmBold(bold);
    const double lineHeight = fm.height() + 3.0;
    double y = 4.0, width = 0.0;
    for (Line &line : m_lines) {
        double x = 6.0;
        for (Token &t : line) {
            const double w = (t.strong ? fmBold : fm).horizontalAdvance(t.text);
            t.rect = QRectF(x, y, w, fm.height());
            x += w;
        }
        width = std::max(width, x + 6.0);
        y += lineHeight;
    }
    m_size = QSize(int(std::ceil(width)), int(std::ceil(y + 4.0)));
    setMinimumSize(m_size);
    updateGeometry();
    update();
}

QStringList EquationView::text() const
{
    QStringList out;
    for (const Line &line : m_lines) {
        QString s;
        for (const Token &t : line)
            s += t.text;
        out << s;
    }
    return out;
}

void EquationView::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), palette().color(QPalette::Base));
    QFont bold = font();
    bold.setBold(true);
    const QColor textColour = palette().color(QPalette::Text);
    const QColor link = palette().color(QPalette::Link);
    for (const Line &line : m_lines)
        for (const Token &t : line) {
            p.setFont(t.strong ? bold : font());
            if (!t.key.isEmpty()) {
                const bool active = t.key == m_dragKey;
                QColor back = link;
                back.setAlphaF(active ? 0.30f : 0.12f);
                p.fillRect(t.rect.adjusted(-1, 0, 1, 0), back);
                p.setPen(link);
                p.drawText(t.rect, Qt::AlignLeft | Qt::AlignVCenter, t.text);
                p.drawLine(t.rect.bottomLeft(), t.rect.bottomRight());
            } else {
                p.setPen(t.colour.isValid() ? t.colour : textColour);
                p.drawText(t.rect, Qt::AlignLeft | Qt::AlignVCenter, t.text);
            }
        }
}

const EquationView::Token *EquationView::tokenAt(const QPointF &pos) const
{
    for (const Line &line : m_lines)
        for (const Token &t : line)
            if (!t.key.isEmpty() && t.rect.adjusted(-2, -1, 2, 1).contains(pos))
                return &t;
    return nullptr;
}

void EquationView::mousePressEvent(QMouseEvent *event)
{
    const Token *t = event->button() == Qt::LeftButton ? tokenAt(event->position()) : nullptr;
    if (!t) {
        QWidget::mousePressEvent(event);
        return;
    }
    m_dragToken = *t;
    m_dragKey = t->key;
    m_dragStart = t->value;
    m_dragX = event->position().x();
    m_document->beginInteraction(QStringLiteral("equation:") + m_dragKey);
    update();
}

void EquationView::mouseMoveEvent(QMouseEvent *event)
{
    if (m_dragKey.isEmpty()) {
        setCursor(tokenAt(event->position()) ? Qt::SizeHorCursor : Qt::ArrowCursor);
        return;
    }
    double dx = event->position().x() - m_dragX;
    if (event->modifiers() & Qt::ShiftModifier)
        dx *= 10.0;
    if (event->modifiers() & Qt::AltModifier)
        dx *= 0.1;
    double value;
    if (m_dragToken.multiplicative) {
        // α: a decade per 230 px; from 0 the first pixels step linearly.
        const double base = m_dragStart > 0.5 ? m_dragStart : 0.5;
        value = base * std::exp(0.01 * dx);
        if (m_dragStart <= 0.5 && dx <= 0.0)
            value = std::max(0.0, m_dragStart + dx * 0.05);
    } else {
        value = m_dragStart + dx * m_dragToken.step;
    }
    value = std::clamp(value, m_dragToken.lo, m_dragToken.hi);
    if (m_dragToken.set)
        m_dragToken.set(value, QStringLiteral("equation:") + m_dragKey);
}

void EquationView::mouseReleaseEvent(QMouseEvent *event)
{
    if (m_dragKey.isEmpty()) {
        QWidget::mouseReleaseEvent(event);
        return;
    }
    m_dragKey.clear();
    m_document->endInteraction();
    update();
}

// ---- EquationPanel --------------------------------------------------------------------------

EquationPanel::EquationPanel(Document *document, Viewport *viewport, QWidget *parent) :
    QWidget(parent), m_document(document), m_viewport(viewport), m_view(new EquationView(document, this))
{
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    auto *scroll = new QScrollArea(this);
    scroll->setWidget(m_view);
    scroll->setWidgetResizable(false);
    scroll->setFrameShape(QFrame::NoFrame);
    layout->addWidget(scroll);
    connect(m_document, &Document::changed, this, &EquationPanel::refresh);
    connect(m_document, &Document::selectedObjectChanged, this, &EquationPanel::refresh);
    connect(m_viewport, &Viewport::probeChanged, this, &EquationPanel::refresh);
    refresh();
}

QStringList EquationPanel::lines() const
{
    return m_view->text();
}

QRectF EquationPanel::numberRect(const QString &key) const
{
    for (const EquationView::Line &line : m_view->tokenLines())
        for (const Token &t : line)
            if (t.key == key)
                return t.rect;
    return {};
}

void EquationPanel::refresh()
{
    const core::Scene &scene = m_document->scene();
    const Probe &probe = m_viewport->probe();
    const bool probed =
        probe.valid && probe.objectIndex >= 0 && probe.objectIndex < int(scene.objects.size());
    const int object = probed ? probe.objectIndex : m_document->selectedObject();
    std::vector<Line> lines;
    const bool blinn = scene.shading.reflection == core::Reflection::BlinnPhong;
    const QString spec = blinn ? QStringLiteral("n·h") : QStringLiteral("r·v");

    const bool global = scene.illumination.model == core::IlluminationModel::Global;
    lines.push_back({text(tr("I = Σ_ambient k_a ⊙ I"), true)});
    lines.push_back({text(tr("  + Σ_others f_att · f_spot · %1(k_d ⊙ I · max(n·l, 0)").arg(global ? QStringLiteral("V · ") : QString()),
                          true)});
    lines.push_back({text(tr("             + [n·l > 0] · k_s ⊙ I · max(%1, 0)^α)").arg(spec), true)});
    if (global) {
        // CONTRACT §5: the light other surfaces send on, path traced (the Global view).
        lines.push_back({text(tr("  + k_d ⊙ (1/π) ∫ L_in(p, ω) (n·ω) dω"), true)});
        lines.push_back({text(tr("  + k_m ⊙ L_in(p, 2(n·v)n − v)"), true)});
        lines.push_back({text(tr("Global model on (%n bounce(s)): the integral and mirror terms are path "
                                 "traced in the Global view (F7); below, the local part at p.",
                                 nullptr, scene.illumination.bounces))});
    }
    if (object < 0 || object >= int(scene.objects.size())) {
        lines.push_back({text(tr("No object in the scene."))});
        m_view->setLines(std::move(lines));
        return;
    }
    const core::Material &material = probed ? probe.material : scene.objects[size_t(object)].material;
    Document *doc = m_document;

    // A draggable number bound to a material channel (0..2) of k_a/k_d/k_s or α.
    const auto materialNumber = [&](int which, int channel) {
        Token t;
        // which: 0 k_a, 1 k_d, 2 k_s, 3 α, 4 k_m.
        const glm::dvec3 *k = which == 0   ? &material.ka
                              : which == 1 ? &material.kd
                              : which == 4 ? &material.km
                                           : &material.ks;
        static const char *const names[] = {"ka", "kd", "ks", "alpha", "km"};
        if (which != 3) {
            t.value = (*k)[channel];
            t.key = QStringLiteral("material:%1:%2").arg(QLatin1String(names[which])).arg(channel);
            t.hi = 1e6;
        } else {
            t.value = material.shininess;
            t.key = QStringLiteral("material:alpha");
            t.multiplicative = true;
            t.hi = 1e9;
        }
        t.text = which != 3 ? num(t.value) : QString::number(t.value, 'g', 4);
        t.set = [doc, object, which, channel](double value, const QString &key) {
            if (object >= int(doc->scene().objects.size()))
                return false;
            core::Material m = doc->scene().objects[size_t(object)].material;
            if (which == 0)
                m.ka[channel] = value;
            else if (which == 1)
                m.kd[channel] = value;
            else if (which == 2)
                m.ks[channel] = value;
            else if (which == 4)
                m.km[channel] = value;
            else
                m.shininess = value;
            return doc->setMaterial(object, m, key);
        };
        return t;
    };
    const auto materialVector = [&](Line &line, int which) {
        line.push_back(text(QStringLiteral("(")));
        for (int c = 0; c < 3; ++c) {
            line.push_back(materialNumber(which, c));
            line.push_back(text(c < 2 ? QStringLiteral(", ") : QStringLiteral(")")));
        }
    };
    // A draggable number bound to a light field: 0 intensity[c], 1 attenuation[c], 2 exponent,
    // 3 cutoff.
    const auto lightNumber = [&](int lightIndex, int field, int channel) {
        const core::Light &light = scene.lights[size_t(lightIndex)];
        Token t;
        static const char *const names[] = {"intensity", "attenuation", "exponent", "cutoff"};
        t.key =
            QStringLiteral("light:%1:%2:%3").arg(lightIndex).arg(QLatin1String(names[field])).arg(channel);
        switch (field) {
        case 0:
            t.value = light.intensity[channel];
            break;
        case 1:
            t.value = light.attenuation[channel];
            break;
        case 2:
            t.value = light.exponent;
            t.step = 0.1;
            break;
        default:
            t.value = light.cutoffDeg;
            t.step = 0.25;
            t.hi = 180.0;
            break;
        }
        t.text = field == 3 ? QString::number(t.value, 'f', 1) + QStringLiteral("°") : num(t.value);
        t.set = [doc, lightIndex, field, channel](double value, const QString &key) {
            if (lightIndex >= int(doc->scene().lights.size()))
                return false;
            core::Light l = doc->scene().lights[size_t(lightIndex)];
            switch (field) {
            case 0:
                l.intensity[channel] = value;
                break;
            case 1:
                l.attenuation[channel] = value;
                break;
            case 2:
                l.exponent = value;
                break;
            default:
                l.cutoffDeg = value;
                break;
            }
            return doc->setLight(lightIndex, l, key);
        };
        return t;
    };
    const auto intensityVector = [&](Line &line, int lightIndex) {
        line.push_back(text(QStringLiteral("(")));
        for (int c = 0; c < 3; ++c) {
            line.push_back(lightNumber(lightIndex, 0, c));
            line.push_back(text(c < 2 ? QStringLiteral(", ") : QStringLiteral(")")));
        }
    };

    // The coefficients, all draggable.
    {
        lines.push_back({text(tr("%1:").arg(objectLabel(scene, object)))});
        Line ka {text(tr("  k_a = "))};
        materialVector(ka, 0);
        lines.push_back(std::move(ka));
        Line kd {text(tr("  k_d = "))};
        materialVector(kd, 1);
        lines.push_back(std::move(kd));
        Line ks {text(tr("  k_s = "))};
        materialVector(ks, 2);
        ks.push_back(text(tr("   α = ")));
        ks.push_back(materialNumber(3, 0));
        lines.push_back(std::move(ks));
        Line km {text(tr("  k_m = "))};
        materialVector(km, 4);
        if (!global) {
            Token unused = text(tr("   (mirror: used by the global model only)"));
            unused.colour = palette().color(QPalette::PlaceholderText);
            km.push_back(unused);
        }
        lines.push_back(std::move(km));
    }
    if (!probed) {
        lines.push_back({});
        lines.push_back(
            {text(tr("Ctrl+click a surface in the viewport to see the equation evaluated there."))});
        m_view->setLines(std::move(lines));
        return;
    }
    lines.push_back({text(tr("at p = %1").arg(vec(probe.p)))});
    lines.push_back({text(tr("   n = %1").arg(vec(probe.n)))});
    lines.push_back({text(tr("   v = %1").arg(vec(probe.v)))});

    // CONTRACT §6: with a map, the terms take k_d(p) = k_d ⊙ T_kd(p) and k_s(p) = k_s ⊙ T_ks(p).
    core::Material shaded = material;
    if (probe.textured) {
        lines.push_back({text(tr("   (u, v) = (%1, %2)").arg(num(probe.uv.x), num(probe.uv.y)))});
        lines.push_back({text(tr("   T(p): k_d map %1, k_s map %2").arg(vec(probe.tkd), vec(probe.tks)))});
        shaded.kd *= probe.tkd;
        shaded.ks *= probe.tks;
        lines.push_back({text(tr("   k_d(p) = k_d ⊙ T = %1,  k_s(p) = k_s ⊙ T = %2").arg(vec(shaded.kd), vec(shaded.ks)))});
    }
    const std::vector<EquationLight> terms = equationLights(scene, shaded, probe.p, probe.n, probe.v);
    glm::dvec3 sum(0.0);
    const QColor dim = palette().color(QPalette::PlaceholderText);
    for (const EquationLight &q : terms) {
        const core::Light &light = scene.lights[size_t(q.lightIndex)];
        lines.push_back({});
        lines.push_back({text(lightLabel(scene, q.lightIndex), true)});
        if (q.incident.ambient) {
            Line l {text(tr("   ambient  = k_a ⊙ I = "))};
            materialVector(l, 0);
            l.push_back(text(QStringLiteral(" ⊙ ")));
            intensityVector(l, q.lightIndex);
            lines.push_back(std::move(l));
            lines.push_back({text(QStringLiteral("            = ")), text(vec(q.terms.ambient), true)});
            sum += q.terms.ambient;
            continue;
        }
        if (!q.positional) {
            lines.push_back({text(tr("   f_att = 1 (directional)   f_spot = 1"))});
        } else {
            lines.push_back({text(tr("   d = %1").arg(num(q.incident.d)))});
            Line att {text(tr("   f_att = 1 / ("))};
            att.push_back(lightNumber(q.lightIndex, 1, 0));
            att.push_back(text(QStringLiteral(" + ")));
            att.push_back(lightNumber(q.lightIndex, 1, 1));
            att.push_back(text(QStringLiteral("·d + ")));
            att.push_back(lightNumber(q.lightIndex, 1, 2));
            att.push_back(text(QStringLiteral("·d²) = ")));
            att.push_back(text(num(q.incident.fatt), true));
            lines.push_back(std::move(att));
            if (q.isCone) {
                const double gamma = glm::degrees(std::acos(std::clamp(q.cosGamma, -1.0, 1.0)));
                Line spot {text(tr("   f_spot: γ = %1°, cutoff ").arg(QString::number(gamma, 'f', 1)))};
                spot.push_back(lightNumber(q.lightIndex, 3, 0));
                lines.push_back(std::move(spot));
                if (q.incident.fspot > 0.0) {
                    Line f {text(tr("     = max(cos γ, 0)^e = %1^").arg(num(q.cosGamma)))};
                    f.push_back(lightNumber(q.lightIndex, 2, 0));
                    f.push_back(text(QStringLiteral(" = ")));
                    f.push_back(text(num(q.incident.fspot), true));
                    lines.push_back(std::move(f));
                } else {
                    lines.push_back({text(tr("     outside the cone: f_spot = 0"), true)});
                }
            } else {
                lines.push_back({text(tr("   f_spot = 1"))});
            }
        }
        lines.push_back({text(tr("   n·l = %1   %2 = %3").arg(num(q.nl), spec, num(q.rv)))});
        if (!(q.nl > 0.0) || q.incident.fspot == 0.0) {
            Token why =
                text(q.nl > 0.0 ? tr("   outside the cone: no diffuse, no specular")
                                : tr("   n·l ≤ 0, the light is behind the surface: no diffuse, no specular"));
            why.colour = dim;
            lines.push_back({why});
            Line iLine {text(tr("   I = "))};
            intensityVector(iLine, q.lightIndex);
            lines.push_back(std::move(iLine));
            continue;
        }
        // CONTRACT §4: V, the fraction of the light seen from p (the probe's, core::ShadowTracer).
        double V = 1.0;
        if (light.shadows && core::usesField(light.type, core::kFieldShadows)) {
            for (const ProbeLight &pl : probe.lights)
                if (pl.lightIndex == q.lightIndex)
                    V = pl.V;
            lines.push_back({text(tr("   V = %1 of the light is seen from p").arg(num(V)), true)});
        }
        const double scale = q.incident.fatt * q.incident.fspot * V;
        const glm::dvec3 diffuseV = q.terms.diffuse * V, specularV = q.terms.specular * V;
        Line iLine {text(tr("   I = "))};
        intensityVector(iLine, q.lightIndex);
        lines.push_back(std::move(iLine));
        const QString factors = V != 1.0 || light.shadows ? tr("f_att · f_spot · V = %1 · ").arg(num(scale))
                                                           : QStringLiteral("%1 · ").arg(num(scale));
        Line diffuse {text(tr("   diffuse  = ") + factors)};
        materialVector(diffuse, 1);
        diffuse.push_back(text(tr(" ⊙ I · %1").arg(num(q.nl))));
        lines.push_back(std::move(diffuse));
        lines.push_back({text(QStringLiteral("            = ")), text(vec(diffuseV), true)});
        Line specular {text(tr("   specular = ") + factors)};
        materialVector(specular, 2);
        specular.push_back(text(QStringLiteral(" ⊙ I · %1^").arg(num(std::max(q.rv, 0.0)))));
        specular.push_back(materialNumber(3, 0));
        lines.push_back(std::move(specular));
        lines.push_back({text(QStringLiteral("            = ")), text(vec(specularV), true)});
        sum += diffuseV + specularV;
    }
    if (terms.empty())
        lines.push_back({text(tr("No light is on: the point is black."))});
    lines.push_back({});
    const glm::dvec3 clamped(core::clamp01(sum.x), core::clamp01(sum.y), core::clamp01(sum.z));
    lines.push_back({text(tr("I = Σ = ")), text(vec(sum), true)});
    lines.push_back({text(tr("on screen (clamped to [0, 1]) = ")), text(vec(clamped), true)});
    m_view->setLines(std::move(lines));
}

}  // namespace ui
