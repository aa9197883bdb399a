#include "ui/widgets/numberslider.h"

#include "ui/editing/inputfeedback.h"
#include "ui/widgets/numberspinbox.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QSignalBlocker>
#include <QSlider>

#include <algorithm>
#include <cmath>

namespace ui {

NumberSlider::NumberSlider(double sliderMin, double sliderMax, double spinMin, double spinMax, int decimals,
                           QWidget *parent, int steps) :
    QWidget(parent),
    m_slider(new QSlider(Qt::Horizontal, this)), m_spin(new NumberSpinBox(this))
{
    auto *layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_slider, 1);
    layout->addWidget(m_spin);
    m_spin->setAllowedRange(spinMin, spinMax);
    m_spin->setDecimals(decimals);
    m_spin->setSingleStep(decimals == 0 ? 1.0 : std::pow(10.0, -std::min(decimals, 2)));
    m_spin->setMaximumWidth(100);  // the size hint would fit the text of the maximum
    const double span = sliderMax - sliderMin;
    setMapping([=](int p) { return sliderMin + span * double(p) / steps; },
               [=](double v) {
                   return span > 0.0 ? int(std::lround((std::clamp(v, sliderMin, sliderMax) - sliderMin) /
                                                       span * steps))
                                     : 0;
               },
               steps);

    connect(m_slider, &QSlider::valueChanged, this, [this](int position) {
        const double v = m_toValue(position);
        {
            const QSignalBlocker block(m_spin);
            m_spin->setValue(v);
        }
        emitEdited(m_spin->value());  // the spin box's rounding, so both agree
    });
    connect(m_spin, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (!m_spin->allows(v)) {
            // Kept as typed, framed red, the reason in the status bar; the document keeps
            // its value until the user types one it can take.
            reject(m_spin->rangeReason(v));
            return;
        }
        {
            const QSignalBlocker block(m_slider);
            m_slider->setValue(m_toPosition(v));
        }
        emitEdited(v);
    });
    connect(m_slider, &QSlider::sliderPressed, this, &NumberSlider::interactionStarted);
    connect(m_slider, &QSlider::sliderReleased, this, &NumberSlider::interactionFinished);
    connect(m_spin, &QDoubleSpinBox::editingFinished, this, &NumberSlider::interactionFinished);
}

void NumberSlider::emitEdited(double value)
{
    // The Document validates synchronously: a refusal (CONTRACT §2, e.g. attenuation 0, 0, 0)
    // is reported through InputFeedback while valueEdited runs.
    const int before = InputFeedback::rejectionCount();
    emit valueEdited(value);
    if (InputFeedback::rejectionCount() != before)
        m_spin->setInvalid(InputFeedback::lastReason());
    else
        m_spin->setInvalid({});
}

void NumberSlider::reject(const QString &reason)
{
    const QString shown = m_label.isEmpty() ? reason : tr("%1 %2").arg(m_label, reason);
    m_spin->setInvalid(shown);
    InputFeedback::reportRejected(tr("Not applied: %1").arg(shown));
}

bool NumberSlider::isInvalid() const
{
    return m_spin->isInvalid();
}

void NumberSlider::setMapping(ToValue toValue, ToPosition toPosition, int steps)
{
    m_toValue = std::move(toValue);
    m_toPosition = std::move(toPosition);
    const QSignalBlocker block(m_slider);
    m_slider->setRange(0, steps);
    m_slider->setValue(m_toPosition(m_spin->value()));
}

QDoubleSpinBox *NumberSlider::spinBox() const
{
    return m_spin;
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
    if (std::abs(m_spin->value() - value) > 0.5 * std::pow(10.0, -m_spin->decimals()) || m_spin->isInvalid())
        m_spin->setValue(value);
    m_spin->setInvalid({});  // the document's value is a valid one
    if (!m_slider->isSliderDown())
        m_slider->setValue(m_toPosition(value));
}

void NumberSlider::setTermToolTip(const QString &text)
{
    setToolTip(text);
    m_slider->setToolTip(text);
    m_spin->setNormalToolTip(text);
}

}  // namespace ui
