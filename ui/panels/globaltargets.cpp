#include "ui/panels/globaltargets.h"

#include "ui/editing/settings.h"
#include "ui/panels/globalview.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSpinBox>

#include <cmath>

namespace ui {

GlobalTargets::GlobalTargets(GlobalView *view, QWidget *parent) :
    QWidget(parent), m_view(view), m_samples(new QSpinBox(this)), m_noise(new QDoubleSpinBox(this))
{
    setObjectName(QStringLiteral("globalTargets"));
    m_samples->setObjectName(QStringLiteral("globalTargetSamples"));
    m_samples->setRange(1, GlobalView::kMaxTargetSamples);
    m_samples->setSuffix(tr(" paths/pixel"));
    m_samples->setKeyboardTracking(false);  // one restart when the number is typed, not per digit
    m_samples->setToolTip(tr("The render stops after this many paths per pixel"));
    m_noise->setObjectName(QStringLiteral("globalTargetNoise"));
    m_noise->setRange(0.0, 1.0);
    m_noise->setDecimals(4);
    m_noise->setSingleStep(0.001);
    m_noise->setSpecialValueText(tr("off"));  // 0: only the sample count stops the render
    m_noise->setKeyboardTracking(false);
    m_noise->setToolTip(
        tr("…or as soon as the noise estimate (the status line's \"noise\": the RMS standard error "
           "of the pixel means, linear radiance) falls to this; off: the sample count alone"));

    auto *row = new QHBoxLayout(this);
    row->setContentsMargins(6, 2, 6, 2);
    auto *stopAt = new QLabel(tr("Stop at"), this);
    stopAt->setBuddy(m_samples);
    auto *orNoise = new QLabel(tr("or noise ≤"), this);
    orNoise->setBuddy(m_noise);
    row->addWidget(stopAt);
    row->addWidget(m_samples);
    row->addWidget(orNoise);
    row->addWidget(m_noise);
    row->addStretch(1);

    // The saved targets; anything unreadable or out of range falls back to the view's own.
    const auto settings = editorSettings();
    bool ok = false;
    const int samples = settings->value(QString::fromLatin1(kSamplesKey)).toInt(&ok);
    m_samples->setValue(
        ok && samples >= 1 && samples <= GlobalView::kMaxTargetSamples ? samples : view->targetSamples());
    const double noise = settings->value(QString::fromLatin1(kNoiseKey)).toDouble(&ok);
    m_noise->setValue(ok && std::isfinite(noise) && noise >= 0.0 && noise <= 1.0 ? noise
                                                                                 : view->targetNoise());
    view->setTargetSamples(m_samples->value());
    view->setTargetNoise(m_noise->value());

    connect(m_samples, &QSpinBox::valueChanged, this, [this](int n) {
        m_view->setTargetSamples(n);
        editorSettings()->setValue(QString::fromLatin1(kSamplesKey), n);
    });
    connect(m_noise, &QDoubleSpinBox::valueChanged, this, [this](double e) {
        m_view->setTargetNoise(e);
        editorSettings()->setValue(QString::fromLatin1(kNoiseKey), e);
    });
}

}  // namespace ui
