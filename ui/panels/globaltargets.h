#pragma once
// The Global view's stopping rule on screen (CONTRACT §5, issue 13: "it stops at a target noise
// or sample count"): a spin box for the paths per pixel and one for the noise estimate (the RMS
// standard error of the pixel means that the view's status line shows; 0 = off). The render
// stops at whichever it reaches first. Both are kept in the editor's settings
// (ui/editing/settings.h, keys globalView/targetSamples and globalView/targetNoise) and read
// back when the editor starts.
#include <QWidget>

class QDoubleSpinBox;
class QSpinBox;

namespace ui {

class GlobalView;

class GlobalTargets : public QWidget
{
    Q_OBJECT
public:
    /// Reads the saved targets, applies them to `view` and keeps both in step from then on.
    explicit GlobalTargets(GlobalView *view, QWidget *parent = nullptr);

    QSpinBox *samplesBox() const { return m_samples; }
    QDoubleSpinBox *noiseBox() const { return m_noise; }

    static constexpr const char *kSamplesKey = "globalView/targetSamples";
    static constexpr const char *kNoiseKey = "globalView/targetNoise";

private:
    GlobalView *m_view;
    QSpinBox *m_samples;
    QDoubleSpinBox *m_noise;
};

}  // namespace ui
