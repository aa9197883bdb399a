#include "ui/widgets/attenuationplot.h"

#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ui {

AttenuationPlot::AttenuationPlot(QWidget *parent) : QWidget(parent)
{
    setToolTip(tr("f_att = 1 / (a + b·d + c·d²) against the distance d from the light"));
}

double AttenuationPlot::attenuation(const core::Vec3 &abc, double d)
{
    const double sum = abc.x + abc.y * d + abc.z * d * d;
    return sum > 0.0 ? 1.0 / sum : std::numeric_limits<double>::infinity();
}

void AttenuationPlot::setCoefficients(const core::Vec3 &abc)
{
    if (abc == m_abc)
        return;
    m_abc = abc;
    update();
}

void AttenuationPlot::setMaxDistance(double d)
{
    if (!(d > 0.0) || d == m_maxDistance)
        return;
    m_maxDistance = d;
    update();
}

void AttenuationPlot::setMarker(double d)
{
    if (d == m_marker)
        return;
    m_marker = d;
    update();
}

void AttenuationPlot::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QColor text = palette().color(QPalette::WindowText);
    p.fillRect(rect(), palette().color(QPalette::Base));
    const int fontH = fontMetrics().height();
    const QRectF area(fontMetrics().horizontalAdvance(QStringLiteral("0.00")) + 6, 4,
                      width() - fontMetrics().horizontalAdvance(QStringLiteral("0.00")) - 12,
                      height() - fontH - 10);
    if (area.width() < 10 || area.height() < 10)
        return;
    // f_att decreases with d for a, b, c ≥ 0, so its largest value is at d = 0; with a = 0 it
    // is infinite there and the scale starts a little way out instead.
    double top = attenuation(m_abc, 0.0);
    if (!std::isfinite(top))
        top = attenuation(m_abc, m_maxDistance * 0.02);
    top = std::isfinite(top) && top > 0.0 ? top : 1.0;
    const auto toPoint = [&](double d, double f) {
        return QPointF(area.left() + d / m_maxDistance * area.width(),
                       area.bottom() - std::min(f / top, 1.0) * area.height());
    };
    p.setPen(text);
    p.drawLine(area.bottomLeft(), area.bottomRight());
    p.drawLine(area.bottomLeft(), area.topLeft());
    p.drawText(QRectF(0, area.top() - 2, area.left() - 3, fontH), Qt::AlignRight,
               QString::number(top, 'g', 3));
    p.drawText(QRectF(0, area.bottom() - fontH + 2, area.left() - 3, fontH), Qt::AlignRight,
               QStringLiteral("0"));
    p.drawText(QRectF(area.left(), area.bottom() + 2, area.width(), fontH), Qt::AlignLeft, tr("d = 0"));
    p.drawText(QRectF(area.left(), area.bottom() + 2, area.width(), fontH), Qt::AlignRight,
               QString::number(m_maxDistance, 'g', 3));
    QPainterPath curve;
    const int samples = std::max(int(area.width()), 2);
    for (int k = 0; k <= samples; ++k) {
        const double d = m_maxDistance * k / samples;
        double f = attenuation(m_abc, d);
        if (!std::isfinite(f))
            f = top;
        if (k == 0)
            curve.moveTo(toPoint(d, f));
        else
            curve.lineTo(toPoint(d, f));
    }
    p.setPen(QPen(QColor(230, 120, 30), 2));
    p.drawPath(curve);
    if (m_marker >= 0.0 && m_marker <= m_maxDistance) {
        const double f = attenuation(m_abc, m_marker);
        p.setPen(QPen(QColor(60, 140, 230), 1, Qt::DashLine));
        const QPointF at = toPoint(m_marker, std::isfinite(f) ? f : top);
        p.drawLine(QPointF(at.x(), area.bottom()), QPointF(at.x(), area.top()));
        p.drawText(QRectF(at.x() + 3, area.top(), area.width(), fontH), Qt::AlignLeft,
                   tr("object: %1").arg(f, 0, 'g', 3));
    }
}

}  // namespace ui
