#pragma once
// The spin box of every number control (NumberSlider): takes what a user types, scientific
// notation included ("1e6", "2.5E-3"), in the C locale or the user's; a value outside the
// allowed range is kept as typed and reported (outOfRange), never clamped or reverted
// behind the user's back. Text that is no number ("abc", "nan", "1e") is kept as typed too:
// Enter or leaving the box reports it (textRejected) instead of putting the previous value back
// in silence. A typed value applies on Enter or when the focus leaves, never key by key (no
// keyboard tracking). Shows large and tiny values in scientific notation too.
#include <QDoubleSpinBox>

namespace ui {

class NumberSpinBox : public QDoubleSpinBox
{
    Q_OBJECT
public:
    explicit NumberSpinBox(QWidget *parent = nullptr);

    /// The values the control accepts. The underlying QDoubleSpinBox range is wider (±1e300),
    /// so that a typed value outside [lo, hi] stays visible as typed.
    void setAllowedRange(double lo, double hi);
    double allowedMinimum() const { return m_lo; }
    double allowedMaximum() const { return m_hi; }
    bool allows(double value) const { return value >= m_lo && value <= m_hi; }
    /// Why `value` is not allowed ("must be at least 0"); empty when it is.
    QString rangeReason(double value) const;

    /// Red frame and the reason in the tooltip (empty reason: normal again).
    void setInvalid(const QString &reason);
    bool isInvalid() const { return !m_reason.isEmpty(); }
    QString invalidReason() const { return m_reason; }
    /// The tooltip shown while valid (the control's explanation).
    void setNormalToolTip(const QString &text);

    /// Parses `text` as a number (C locale first, then the user's; "−" as a minus sign);
    /// ok false for text that is no finite number.
    static double parse(const QString &text, bool *ok);
    /// Why the box's text is no usable number ("\"abc\" is not a number", "must be a finite
    /// number"); empty when it parses, or when the box is empty.
    QString textProblem() const;
    /// Whether the box already shows `value`: its text parses and its value is `value` at the
    /// box's decimals. setValue() would then only redraw it.
    bool showsValue(double value) const;
    /// Show "5.4" and "-0.35" rather than "5.400" and "-0.350" (typed values keep the box's
    /// decimals): for rows of boxes too narrow for every digit.
    void setTrimsTrailingZeros(bool trim) { m_trimZeros = trim; }

signals:
    /// Enter was pressed, or the focus left, with text that is no number: the text stays.
    void textRejected(const QString &reason);

public:

    QValidator::State validate(QString &input, int &pos) const override;
    double valueFromText(const QString &text) const override;
    QString textFromValue(double value) const override;
    void fixup(QString &input) const override;
    void stepBy(int steps) override;

protected:
    void keyPressEvent(QKeyEvent *event) override;
    void focusOutEvent(QFocusEvent *event) override;

private:
    double m_lo = 0.0;
    double m_hi = 99.99;
    QString m_reason;
    QString m_toolTip;
    bool m_trimZeros = false;
};

}  // namespace ui
