#include "ui/widgets/numberslider.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QSignalBlocker>
#include <QSlider>

#include <algorithm>
#include <cmath>

namespace ui {

NumberSlider::NumberSlider(double sliderMin, double sliderMax, double spinMin, double spinMax, int decimals,
                           QWidget *parent, int steps)
    : QWidget(parent), m_slider(new QSlider(Qt::Horizontal, this)), m_spin(new QDoubleSpinBox(this))
{
    auto *layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_slider, 1);
    layout->addWidget(m_spin);
    m_spin->setRange(spinMin, spinMax);
    m_spin->setDecimals(decimals);
    m_spin->setSingleStep(decimals == 0 ? 1.0 : std::pow(10.0, -std::min(decimals, 2)));
    m_spin->setMaximumWidth(100);  // the size hint would fit the text of the maximum
    const double span = sliderMax - sliderMin;
    setMapping([=](int p) { return sliderMin + span * double(p) / steps; },
               [=](double v) {
                   return span > 0.0 ? int(std::lround((std::clamp(v, sliderMin, sliderMax) - sliderMin) / span * steps)) : 0;
               },
               steps);

    connect(m_slider, &QSlider::valueChanged, this, [this](int position) {
        const double v = m_toValue(position);
        {
            const QSignalBlocker block(m_spin);
            m_spin->setValue(v);
        }
        emit valueEdited(m_spin->value());  // the spin box's rounding, so both agree
    });
    connect(m_spin, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        {
            const QSignalBlocker block(m_slider);
            m_slider->setValue(m_toPosition(v));
        }
        emit valueEdited(v);
    });
    connect(m_slider, &QSlider::sliderPressed, this, &NumberSlider::interactionStarted);
    connect(m_slider, &QSlider::sliderReleased, this, &NumberSlider::interactionFinished);
    connect(m_spin, &QDoubleSpinBox::editingFinished, this, &NumberSlider::interactionFinished);
}

void NumberSlider::setMapping(ToValue toValue, ToPosition toPosition, int steps)
{
    m_toValue = std::move(toValue);
    m_toPosition = std::move(toPosition);
    const QSignalBlocker block(m_slider);
    m_slider->setRange(0, steps);
    m_slider->setValue(m_toPosition(m_spin->value()));
}

double NumberSlider::value() const
{
    return m_spin->value();
}

void NumberSlider::setValue(double value)
{
    const QSignalBlocker b1(m_slider), b2(m_spin);
    // Re-set the spin box only when it would show something else: re-formatting the text
    // under the user's cursor while they type would get in their way.
    if (std::abs(m_spin->value() - value) > 0.5 * std::pow(10.0, -m_spin->decimals()))
        m_spin->setValue(value);
    if (!m_slider->isSliderDown())
        m_slider->setValue(m_toPosition(value));
}

void NumberSlider::setTermToolTip(const QString &text)
{
    setToolTip(text);
    m_slider->setToolTip(text);
    m_spin->setToolTip(text);
}

} // namespace ui
