#include "app/bench/tradeoffplot.h"

#include <QFont>
#include <QFontMetrics>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

namespace {

/// A log10 axis over whole decades [lo, hi] (exponents), mapped onto pixels [p0, p1].
struct LogAxis
{
    int lo = 0;
    int hi = 1;
    double p0 = 0.0;
    double p1 = 1.0;
    double map(double v) const
    {
        const double t = (std::log10(v) - lo) / double(hi - lo);
        return p0 + t * (p1 - p0);
    }
};

/// The decades that hold [minV, maxV] (both > 0), at least one decade wide.
LogAxis decadesFor(double minV, double maxV)
{
    LogAxis a;
    a.lo = int(std::floor(std::log10(minV)));
    a.hi = int(std::ceil(std::log10(maxV)));
    if (a.hi <= a.lo)
        a.hi = a.lo + 1;
    return a;
}

QString decadeLabel(int exponent)
{
    return QString::number(std::pow(10.0, exponent), 'g', 12);
}

const QColor kPalette[] = {QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44),
                           QColor(214, 39, 40), QColor(148, 103, 189)};

}  // namespace

QImage plotTradeoff(const std::vector<core::TradeoffRow> &rows, const QString &title, int width, int height)
{
    QImage image(width, height, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);
    QFont font = p.font();
    font.setPixelSize(13);
    p.setFont(font);
    const QFontMetrics fm(font);

    // References in order of first appearance, each with a colour.
    std::vector<std::string> refs;
    for (const core::TradeoffRow &r : rows)
        if (std::find(refs.begin(), refs.end(), r.reference) == refs.end())
            refs.push_back(r.reference);
    auto colourOf = [&](const std::string &ref) {
        const size_t k = size_t(std::find(refs.begin(), refs.end(), ref) - refs.begin());
        return kPalette[k % (sizeof kPalette / sizeof kPalette[0])];
    };

    // Data ranges; rmse = 0 is kept apart (it has no place on a log axis).
    double tMin = std::numeric_limits<double>::infinity(), tMax = 0.0;
    double eMin = std::numeric_limits<double>::infinity(), eMax = 0.0;
    bool anyZero = false;
    for (const core::TradeoffRow &r : rows) {
        const double t = r.frameMs, e = r.metrics.all.rmse;
        if (!(t > 0.0) || std::isnan(e) || !std::isfinite(t))
            continue;
        tMin = std::min(tMin, t);
        tMax = std::max(tMax, t);
        if (e > 0.0) {
            eMin = std::min(eMin, e);
            eMax = std::max(eMax, e);
        } else {
            anyZero = true;
        }
    }
    if (!(tMax > 0.0)) {
        tMin = 1.0;
        tMax = 10.0;
    }
    if (!(eMax > 0.0)) {
        eMin = 1e-4;
        eMax = 1e-1;
    }

    const QRectF plot(100.0, 60.0, width - 100.0 - 40.0, height - 60.0 - 80.0);
    LogAxis xAxis = decadesFor(tMin, tMax);
    LogAxis yAxis = decadesFor(eMin, eMax);
    if (anyZero && std::log10(eMin) - yAxis.lo < 0.3)
        --yAxis.lo;  // room between the smallest error and the "= 0" row on the bottom edge
    xAxis.p0 = plot.left();
    xAxis.p1 = plot.right();
    yAxis.p0 = plot.bottom();
    yAxis.p1 = plot.top();

    // Grid, ticks and tick labels.
    p.setPen(QPen(QColor(225, 225, 225), 1.0));
    for (int d = xAxis.lo; d < xAxis.hi; ++d)
        for (int m = 2; m <= 9; ++m) {
            const double x = xAxis.map(m * std::pow(10.0, d));
            p.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
        }
    for (int d = yAxis.lo; d < yAxis.hi; ++d)
        for (int m = 2; m <= 9; ++m) {
            const double y = yAxis.map(m * std::pow(10.0, d));
            p.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
        }
    p.setPen(QPen(QColor(170, 170, 170), 1.0));
    for (int d = xAxis.lo; d <= xAxis.hi; ++d) {
        const double x = xAxis.map(std::pow(10.0, d));
        p.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
    }
    for (int d = yAxis.lo; d <= yAxis.hi; ++d) {
        const double y = yAxis.map(std::pow(10.0, d));
        p.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
    }
    p.setPen(Qt::black);
    p.drawRect(plot);
    for (int d = xAxis.lo; d <= xAxis.hi; ++d) {
        const double x = xAxis.map(std::pow(10.0, d));
        const QString s = decadeLabel(d);
        p.drawText(QPointF(x - fm.horizontalAdvance(s) / 2.0, plot.bottom() + fm.height() + 4), s);
    }
    for (int d = yAxis.lo; d <= yAxis.hi; ++d) {
        const double y = yAxis.map(std::pow(10.0, d));
        const QString s = decadeLabel(d);
        p.drawText(QPointF(plot.left() - fm.horizontalAdvance(s) - 8, y + fm.ascent() / 2.0 - 2), s);
    }
    const QString xTitle = "frame time, ms (median wall clock, log scale)";
    p.drawText(QPointF(plot.center().x() - fm.horizontalAdvance(xTitle) / 2.0,
                       plot.bottom() + 2.5 * fm.height() + 8),
               xTitle);
    p.save();
    p.translate(24, plot.center().y());
    p.rotate(-90);
    const QString yTitle = "RMSE against the reference (log scale)";
    p.drawText(QPointF(-fm.horizontalAdvance(yTitle) / 2.0, 0), yTitle);
    p.restore();
    QFont titleFont = font;
    titleFont.setPixelSize(16);
    titleFont.setBold(true);
    p.setFont(titleFont);
    p.drawText(QPointF(plot.left(), 32), title);
    p.setFont(font);

    auto position = [&](const core::TradeoffRow &r) {
        const double e = r.metrics.all.rmse;
        return QPointF(xAxis.map(r.frameMs), e > 0.0 ? yAxis.map(e) : plot.bottom());
    };
    auto usable = [](const core::TradeoffRow &r) {
        return r.frameMs > 0.0 && std::isfinite(r.frameMs) && !std::isnan(r.metrics.all.rmse);
    };
    auto marker = [&](const QPointF &c, double radius, bool zero) {
        if (zero) {
            QPolygonF tri;
            tri << QPointF(c.x(), c.y()) << QPointF(c.x() - radius, c.y() - 1.7 * radius)
                << QPointF(c.x() + radius, c.y() - 1.7 * radius);
            p.drawPolygon(tri);
        } else {
            p.drawEllipse(c, radius, radius);
        }
    };

    // Every point, then each reference's front on top with its labels.
    for (const core::TradeoffRow &r : rows) {
        if (!usable(r))
            continue;
        const QColor c = colourOf(r.reference);
        p.setPen(QPen(c, 1.5));
        p.setBrush(Qt::NoBrush);
        marker(position(r), 4.0, !(r.metrics.all.rmse > 0.0));
    }
    std::vector<QRectF> placed;
    for (const std::string &ref : refs) {
        const std::vector<size_t> front = core::paretoFrontOf(rows, ref);
        const QColor c = colourOf(ref);
        QPolygonF line;
        for (size_t k : front)
            if (usable(rows[k]))
                line << position(rows[k]);
        p.setPen(QPen(c, 2.0));
        p.setBrush(Qt::NoBrush);
        p.drawPolyline(line);
        for (size_t k : front) {
            const core::TradeoffRow &r = rows[k];
            if (!usable(r))
                continue;
            const bool zero = !(r.metrics.all.rmse > 0.0);
            const QPointF at = position(r);
            p.setPen(QPen(c.darker(130), 1.0));
            p.setBrush(c);
            marker(at, 5.0, zero);
            const QString text = QString::fromStdString(r.config.label()) + (zero ? " (= 0)" : "");
            QRectF box(at.x() + 8, at.y() - fm.height() - 4, fm.horizontalAdvance(text) + 4, fm.height());
            if (box.right() > plot.right())
                box.moveRight(at.x() - 8);
            // Step away from labels already placed rather than draw over them.
            for (int tries = 0; tries < 8; ++tries) {
                const bool clash = std::any_of(placed.begin(), placed.end(),
                                               [&](const QRectF &q) { return q.intersects(box); });
                if (!clash)
                    break;
                box.translate(0, -fm.height());
            }
            placed.push_back(box);
            p.setPen(c.darker(150));
            p.drawText(box, Qt::AlignLeft | Qt::AlignVCenter, text);
        }
    }

    // Legend, top right inside the plot.
    const double lx = plot.right() - 300, ly = plot.top() + 12;
    p.setPen(QPen(QColor(160, 160, 160), 1.0));
    p.setBrush(QColor(255, 255, 255, 230));
    const double legendHeight = (double(refs.size()) + 2.0) * (fm.height() + 4) + 8;
    p.drawRect(QRectF(lx - 10, ly - 8, 300, legendHeight));
    double y = ly + fm.height() / 2.0;
    for (const std::string &ref : refs) {
        const QColor c = colourOf(ref);
        p.setPen(QPen(c, 2.0));
        p.drawLine(QPointF(lx, y), QPointF(lx + 24, y));
        p.setBrush(c);
        p.drawEllipse(QPointF(lx + 12, y), 4, 4);
        p.setPen(Qt::black);
        p.drawText(QPointF(lx + 32, y + fm.ascent() / 2.0 - 2), QString::fromStdString("reference: " + ref));
        y += fm.height() + 4;
    }
    p.setPen(Qt::black);
    p.drawText(QPointF(lx, y + fm.ascent() / 2.0 - 2), "filled + line: Pareto front");
    y += fm.height() + 4;
    p.drawText(QPointF(lx, y + fm.ascent() / 2.0 - 2), "triangle on the bottom edge: RMSE = 0");
    p.end();
    return image;
}
