#pragma once
// A number control of the editor: a slider and a spin box showing the same value. The slider
// covers the usual range; the spin box takes typed values beyond it where CONTRACT §2 allows
// (e.g. intensities above 1), in any notation (NumberSpinBox: "1e6"); a value outside the
// allowed range, or one the Document refuses, stays shown, framed red, with the reason in the
// status bar (InputFeedback); once the box holds a usable value again the frame goes and the
// status bar's reason is cleared. Text that is no number ("abc", "nan") is kept as typed and
// framed red with the reason too. The slider may map positions to values non-linearly (alpha's
// logarithmic scale, setLogarithmic for values that span decades). A linear or logarithmic
// slider follows a value beyond its end: its range grows to the next 1, 2, 5 × 10^k that holds
// it, so the handle never sits at an end that is not the value. valueEdited() fires only for the
// user's changes, never for setValue().
#include <QWidget>

#include <functional>

class QDoubleSpinBox;
class QSlider;

namespace ui {

class NumberSpinBox;

class NumberSlider : public QWidget
{
    Q_OBJECT
public:
    /// Slider position (0..steps) → value, and back.
    using ToValue = std::function<double(int position)>;
    using ToPosition = std::function<int(double value)>;

    /// Linear slider over [sliderMin, sliderMax] in `steps` steps; spin box over
    /// [spinMin, spinMax] with `decimals` decimals (0: whole numbers).
    NumberSlider(double sliderMin, double sliderMax, double spinMin, double spinMax, int decimals,
                 QWidget *parent = nullptr, int steps = 1000);
    /// Replaces the slider mapping (positions 0..steps). A custom mapping keeps its range.
    void setMapping(ToValue toValue, ToPosition toPosition, int steps);
    /// Logarithmic slider: position 0 is 0, positions 1..steps run from `lo` to `hi`
    /// geometrically (logSliderValue); its top grows like a linear one's.
    void setLogarithmic(double lo, double hi);
    /// The slider's current ends (after any growth).
    double sliderMinimum() const { return m_sliderMin; }
    double sliderMaximum() const { return m_sliderMax; }
    static double logSliderValue(int position, int steps, double lo, double hi);
    static int logSliderPosition(double value, int steps, double lo, double hi);

    double value() const;
    /// Shows `value` without emitting valueEdited (the document's value, after a change).
    void setValue(double value);
    /// The tooltip on the whole control, its slider and its spin box.
    void setTermToolTip(const QString &text);
    QSlider *slider() const { return m_slider; }
    QDoubleSpinBox *spinBox() const;
    NumberSpinBox *numberSpinBox() const { return m_spin; }
    /// What the control sets, for messages ("α", "attenuation c").
    void setLabel(const QString &label) { m_label = label; }
    /// The spin box shows a value that was not applied (red frame; reason in its tooltip and,
    /// when it happened, in the status bar through InputFeedback).
    bool isInvalid() const;

signals:
    /// The user moved the slider or changed the spin box.
    void valueEdited(double value);
    /// Slider pressed (a drag begins) / released or spin box editing finished (the step ends).
    void interactionStarted();
    void interactionFinished();

private:
    enum class Scale { Linear, Logarithmic, Custom };
    void emitEdited(double value);
    void reject(const QString &reason);
    /// The box holds a usable value again: no frame, and the status bar's reason for this
    /// control (if it still shows) is cleared.
    void accept();
    /// Grows a linear or logarithmic slider's range to hold `value`.
    void follow(double value);
    void applyScale();

    QSlider *m_slider;
    NumberSpinBox *m_spin;
    QString m_label;
    ToValue m_toValue;
    ToPosition m_toPosition;
    Scale m_scale = Scale::Linear;
    double m_sliderMin = 0.0;
    double m_sliderMax = 1.0;
    double m_logLo = 1e-3;
    int m_steps = 1000;
    QString m_reported;  // the status-bar line this control last showed
};

}  // namespace ui
