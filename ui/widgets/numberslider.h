#pragma once
// A number control of the editor: a slider and a spin box showing the same value. The slider
// covers the usual range; the spin box takes typed values beyond it where CONTRACT §2 allows
// (e.g. intensities above 1), in any notation (NumberSpinBox: "1e6"); a value outside the
// allowed range, or one the Document refuses, stays shown, framed red, with the reason in the
// status bar (InputFeedback). The slider may map positions to values non-linearly (alpha's
// logarithmic scale). valueEdited() fires only for the user's changes, never for setValue().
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
    /// Replaces the slider mapping (positions 0..steps).
    void setMapping(ToValue toValue, ToPosition toPosition, int steps);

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
    void emitEdited(double value);
    void reject(const QString &reason);

    QSlider *m_slider;
    NumberSpinBox *m_spin;
    QString m_label;
    ToValue m_toValue;
    ToPosition m_toPosition;
};

}  // namespace ui
