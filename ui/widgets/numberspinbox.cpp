#include "ui/widgets/numberspinbox.h"

#include <QCoreApplication>
#include <QKeyEvent>
#include <QLineEdit>
#include <QLocale>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ui {

namespace {

constexpr double kWide = 1e300;

QString trimmed(const QString &text, const QString &prefix, const QString &suffix)
{
    QString t = text.trimmed();
    if (!prefix.isEmpty() && t.startsWith(prefix))
        t.remove(0, prefix.size());
    if (!suffix.isEmpty() && t.endsWith(suffix))
        t.chop(suffix.size());
    return t.trimmed();
}

}  // namespace

NumberSpinBox::NumberSpinBox(QWidget *parent) : QDoubleSpinBox(parent)
{
    QDoubleSpinBox::setRange(-kWide, kWide);
    setCorrectionMode(QAbstractSpinBox::CorrectToPreviousValue);
    // A typed number applies on Enter (or when the focus leaves), not key by key: typing "65"
    // into a box that allows 0…64 must not apply 6 on the way.
    setKeyboardTracking(false);
}

void NumberSpinBox::setAllowedRange(double lo, double hi)
{
    m_lo = lo;
    m_hi = hi;
}

QString NumberSpinBox::rangeReason(double value) const
{
    if (!std::isfinite(value))
        return tr("must be a finite number");
    const QLocale c = QLocale::c();
    const bool noTop = m_hi >= 1e299;
    const bool noBottom = m_lo <= -1e299;
    if (allows(value))
        return {};
    if (noTop)
        return tr("must be at least %1").arg(c.toString(m_lo, 'g', 6));
    if (noBottom)
        return tr("must be at most %1").arg(c.toString(m_hi, 'g', 6));
    return tr("must be between %1 and %2").arg(c.toString(m_lo, 'g', 6), c.toString(m_hi, 'g', 6));
}

bool NumberSpinBox::showsValue(double v) const
{
    return std::abs(value() - v) <= 0.5 * std::pow(10.0, -decimals()) && textProblem().isEmpty();
}

void NumberSpinBox::setInvalid(const QString &reason)
{
    if (reason == m_reason)
        return;
    m_reason = reason;
    setProperty("invalidInput", !reason.isEmpty());
    setStyleSheet(reason.isEmpty()
                      ? QString()
                      : QStringLiteral("QDoubleSpinBox { border: 2px solid #d01818; border-radius: 2px; }"));
    setToolTip(reason.isEmpty() ? m_toolTip
                                : (tr("Not applied: %1").arg(reason) +
                                   (m_toolTip.isEmpty() ? QString() : QStringLiteral("\n\n") + m_toolTip)));
}

void NumberSpinBox::setNormalToolTip(const QString &text)
{
    m_toolTip = text;
    setToolTip(isInvalid() ? tr("Not applied: %1").arg(m_reason) + QStringLiteral("\n\n") + text : text);
}

double NumberSpinBox::parse(const QString &text, bool *ok)
{
    QString t = text.trimmed();
    t.replace(QChar(0x2212), QLatin1Char('-'));  // the typographic minus sign
    bool parsed = false;
    double v = QLocale::c().toDouble(t, &parsed);
    if (!parsed)
        v = QLocale().toDouble(t, &parsed);
    if (!parsed) {
        // The user's locale with group separators removed ("1,000,000").
        t.remove(QLocale().groupSeparator());
        v = QLocale().toDouble(t, &parsed);
    }
    if (ok)
        *ok = parsed && std::isfinite(v);
    return parsed ? v : 0.0;
}

QValidator::State NumberSpinBox::validate(QString &input, int &) const
{
    const QString t = trimmed(input, prefix(), suffix());
    if (t.isEmpty())
        return QValidator::Intermediate;
    bool ok = false;
    const double v = parse(t, &ok);
    if (ok && std::abs(v) <= kWide)
        return QValidator::Acceptable;
    // A number being typed ("-", "1e", "2.") or no number at all ("abc", "nan"): shown as
    // typed either way, so that Enter can say what is wrong with it (textProblem) rather than
    // the keys being swallowed.
    return QValidator::Intermediate;
}

QString NumberSpinBox::textProblem() const
{
    const QString t = trimmed(lineEdit()->text(), prefix(), suffix());
    if (t.isEmpty())
        return {};
    bool ok = false;
    parse(t, &ok);
    if (ok)
        return {};
    bool parsed = false;
    const double v = QLocale::c().toDouble(t, &parsed);
    if (parsed && !std::isfinite(v))
        return tr("must be a finite number, not \"%1\"").arg(t);
    return tr("\"%1\" is not a number").arg(t);
}

void NumberSpinBox::keyPressEvent(QKeyEvent *event)
{
    if (event->key() == Qt::Key_Return || event->key() == Qt::Key_Enter) {
        if (const QString problem = textProblem(); !problem.isEmpty()) {
            // QAbstractSpinBox would put the previous value back without a word.
            selectAll();
            event->ignore();
            emit textRejected(problem);
            emit editingFinished();
            return;
        }
    }
    QDoubleSpinBox::keyPressEvent(event);
}

void NumberSpinBox::focusOutEvent(QFocusEvent *event)
{
    if (const QString problem = textProblem(); !problem.isEmpty()) {
        // The text stays as typed (the base class would replace it by the previous value).
        QCoreApplication::sendEvent(lineEdit(), event);
        QWidget::focusOutEvent(event);
        emit textRejected(problem);
        emit editingFinished();
        return;
    }
    QDoubleSpinBox::focusOutEvent(event);
}

double NumberSpinBox::valueFromText(const QString &text) const
{
    bool ok = false;
    const double v = parse(trimmed(text, prefix(), suffix()), &ok);
    return ok ? v : value();
}

QString NumberSpinBox::textFromValue(double value) const
{
    const double a = std::abs(value);
    const double smallest = std::pow(10.0, -decimals());
    if (value != 0.0 && (a >= 1e7 || a < smallest))
        return QLocale().toString(value, 'g', 6);
    QString text = QDoubleSpinBox::textFromValue(value);
    const QString point = locale().decimalPoint();
    if (m_trimZeros && text.contains(point)) {
        while (text.endsWith(QLatin1Char('0')))
            text.chop(1);
        if (text.endsWith(point))
            text.chop(point.size());
    }
    return text;
}

void NumberSpinBox::fixup(QString &input) const
{
    QDoubleSpinBox::fixup(input);
}

void NumberSpinBox::stepBy(int steps)
{
    // Steps stay within the allowed range (typing may leave it; the arrows do not).
    const double next = std::clamp(value() + steps * singleStep(), m_lo, m_hi);
    setValue(next);
    selectAll();
}

}  // namespace ui
