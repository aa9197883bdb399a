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
    m_sliderMin = sliderMin;
    m_sliderMax = sliderMax;
    m_steps = steps;
    applyScale();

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
        follow(v);
        {
            const QSignalBlocker block(m_slider);
            m_slider->setValue(m_toPosition(v));
        }
        emitEdited(v);
    });
    connect(m_spin, &NumberSpinBox::textRejected, this, &NumberSlider::reject);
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
    if (InputFeedback::rejectionCount() != before) {
        m_reported = InputFeedback::lastReason();
        m_spin->setInvalid(m_reported);
    } else {
        accept();
    }
}

void NumberSlider::reject(const QString &reason)
{
    const QString shown = m_label.isEmpty() ? reason : tr("%1 %2").arg(m_label, reason);
    m_spin->setInvalid(shown);
    m_reported = tr("Not applied: %1").arg(shown);
    InputFeedback::reportRejected(m_reported);
}

void NumberSlider::accept()
{
    m_spin->setInvalid({});
    if (!m_reported.isEmpty())
        InputFeedback::reportResolved(m_reported);
    m_reported.clear();
}

void NumberSlider::setLogarithmic(double lo, double hi)
{
    m_scale = Scale::Logarithmic;
    m_logLo = lo;
    m_sliderMin = 0.0;
    m_sliderMax = hi;
    applyScale();
}

void NumberSlider::applyScale()
{
    const double lo = m_sliderMin, hi = m_sliderMax, logLo = m_logLo;
    const int steps = m_steps;
    if (m_scale == Scale::Logarithmic) {
        m_toValue = [=](int p) { return logSliderValue(p, steps, logLo, hi); };
        m_toPosition = [=](double v) { return logSliderPosition(v, steps, logLo, hi); };
    } else {
        const double span = hi - lo;
        m_toValue = [=](int p) { return lo + span * double(p) / steps; };
        m_toPosition = [=](double v) {
            return span > 0.0 ? int(std::lround((std::clamp(v, lo, hi) - lo) / span * steps)) : 0;
        };
    }
    const QSignalBlocker block(m_slider);
    m_slider->setRange(0, steps);
    m_slider->setValue(m_toPosition(m_spin->value()));
}

void NumberSlider::follow(double value)
{
    if (m_scale == Scale::Custom || !std::isfinite(value))
        return;
    // The next 1, 2, 5 × 10^k at or beyond |value|, within what the box allows.
    const auto niceAbove = [](double a) {
        const double decade = std::pow(10.0, std::floor(std::log10(a)));
        for (const double m : {1.0, 2.0, 5.0, 10.0})
            if (m * decade >= a)
                return m * decade;
        return 10.0 * decade;
    };
    bool grown = false;
    if (value > m_sliderMax) {
        m_sliderMax = std::min(niceAbove(value), m_spin->allowedMaximum());
        grown = true;
    }
    if (m_scale == Scale::Linear && value < m_sliderMin && value < 0.0) {
        m_sliderMin = std::max(-niceAbove(-value), m_spin->allowedMinimum());
        grown = true;
    }
    if (grown && !m_slider->isSliderDown())
        applyScale();
}

bool NumberSlider::isInvalid() const
{
    return m_spin->isInvalid();
}

void NumberSlider::setMapping(ToValue toValue, ToPosition toPosition, int steps)
{
    m_scale = Scale::Custom;
    m_steps = steps;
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
    // under the user's cursor while they type would get in their way (after a refused "-5",
    // re-setting it at the first key of "0.05" left the cursor behind "0" and made "5").
    // Text that is no number always gives way to the document's value.
    if (!m_spin->showsValue(value) || (m_spin->isInvalid() && !m_spin->hasFocus()))
        m_spin->setValue(value);
    accept();  // the document's value is a valid one
    follow(value);
    if (!m_slider->isSliderDown())
        m_slider->setValue(m_toPosition(value));
}

double NumberSlider::logSliderValue(int position, int steps, double lo, double hi)
{
    if (position <= 0 || steps <= 1)
        return 0.0;
    const double t = double(std::min(position, steps) - 1) / double(steps - 1);
    return lo * std::pow(hi / lo, t);
}

int NumberSlider::logSliderPosition(double value, int steps, double lo, double hi)
{
    if (!(value > 0.0) || steps <= 1)
        return 0;
    const double t = std::log(std::clamp(value, lo, hi) / lo) / std::log(hi / lo);
    return 1 + int(std::lround(t * double(steps - 1)));
}

void NumberSlider::setTermToolTip(const QString &text)
{
    setToolTip(text);
    m_slider->setToolTip(text);
    m_spin->setNormalToolTip(text);
}

}  // namespace ui
