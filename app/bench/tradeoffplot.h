#pragma once
// The trade-off plot: error (RMSE against a reference) over frame time, both axes log-scaled,
// one colour per reference, each reference's Pareto front drawn as a line through its points
// and those points labelled. Raster painting on a QImage: needs a QGuiApplication (fonts) but
// no display and no GL, so the offscreen platform is enough.
#include "core/analysis/tradeoff.h"

#include <QImage>
#include <QString>

#include <vector>

/// Paints the plot of `rows` (frame_ms on x, metrics.all.rmse on y) into a width×height image.
/// Rows with rmse = 0 (an exact match, which a log axis cannot show) sit on the bottom edge
/// of the plot, drawn as hollow triangles and listed as "= 0" in their labels; rows with a
/// NaN time or error are left out.
QImage plotTradeoff(const std::vector<core::TradeoffRow> &rows, const QString &title, int width = 1200,
                    int height = 800);
