#pragma once
// A small plot of the attenuation factor f_att(d) = 1 / (a + b·d + c·d²) of CONTRACT §1
// against the distance d from the light, painted with QPainter. An optional marker shows the
// distance to the selected object's centre.
#include "core/model/scene.h"

#include <QWidget>

namespace ui {

class AttenuationPlot : public QWidget
{
    Q_OBJECT
public:
    explicit AttenuationPlot(QWidget *parent = nullptr);

    /// f_att(d) = 1 / (a + b·d + c·d²) with abc = (a, b, c); +inf where the sum is 0 (d = 0, a = 0).
    static double attenuation(const core::Vec3 &abc, double d);

    void setCoefficients(const core::Vec3 &abc);
    core::Vec3 coefficients() const { return m_abc; }
    /// The largest distance shown (> 0).
    void setMaxDistance(double d);
    double maxDistance() const { return m_maxDistance; }
    /// A vertical marker at distance d (< 0: none).
    void setMarker(double d);

    QSize sizeHint() const override { return {220, 110}; }
    QSize minimumSizeHint() const override { return {120, 70}; }

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    core::Vec3 m_abc {1.0, 0.0, 0.0};
    double m_maxDistance = 10.0;
    double m_marker = -1.0;
};

}  // namespace ui
