#include "ui/widgets/colorfield.h"

#include "ui/editing/inputfeedback.h"
#include "ui/widgets/numberspinbox.h"

#include <QRegularExpression>

#include <cmath>

namespace ui {

ColorField::ColorField(QWidget *parent) : QLineEdit(parent)
{
    setObjectName(QStringLiteral("colorField"));
    m_normalToolTip = tr("Red, green, blue as numbers (linear): type three values ≥ 0 and press Enter");
    setToolTip(m_normalToolTip);
    setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("0.000, 0.000, 0.000  ")));
    connect(this, &QLineEdit::editingFinished, this, &ColorField::apply);
    connect(this, &QLineEdit::textEdited, this, [this] {
        if (m_invalid && parse(text()))
            setInvalid({});
    });
}

QString ColorField::format(const core::Color &c)
{
    const auto one = [](double x) {
        return (x != 0.0 && (std::abs(x) >= 1e5 || std::abs(x) < 1e-3)) ? QString::number(x, 'g', 4)
                                                                        : QString::number(x, 'f', 3);
    };
    return QStringLiteral("%1, %2, %3").arg(one(c.r), one(c.g), one(c.b));
}

Outcome<core::Color> ColorField::parse(const QString &text)
{
    static const QRegularExpression separators(QStringLiteral(R"([\s,;()]+)"));
    const QStringList parts = text.split(separators, Qt::SkipEmptyParts);
    if (parts.size() != 3)
        return Failure {tr("a colour needs three numbers (red, green, blue), not %1").arg(parts.size())};
    double v[3];
    for (int i = 0; i < 3; ++i) {
        bool ok = false;
        v[i] = NumberSpinBox::parse(parts[i], &ok);
        if (!ok)
            return Failure {tr("\"%1\" is not a number").arg(parts[i])};
        if (v[i] < 0.0)
            return Failure {tr("colour channels must be at least 0 (got %1)").arg(parts[i])};
    }
    return core::Color(v[0], v[1], v[2]);
}

void ColorField::setColor(const core::Color &color)
{
    if (hasFocus() && isModified())
        return;  // the user's text under the cursor stays
    setText(format(color));
    setInvalid({});
}

void ColorField::setInvalid(const QString &reason)
{
    if (reason.isEmpty() && !m_invalid)
        return;  // already valid: no re-polish on every refresh of its panel
    m_invalid = !reason.isEmpty();
    setProperty("invalidInput", m_invalid);
    setStyleSheet(m_invalid ? QStringLiteral("QLineEdit { border: 2px solid #d01818; border-radius: 2px; }")
                            : QString());
    setToolTip(m_invalid ? tr("Not applied: %1").arg(reason) + QStringLiteral("\n\n") + m_normalToolTip
                         : m_normalToolTip);
}

void ColorField::apply()
{
    if (!isModified())
        return;
    const Outcome<core::Color> c = parse(text());
    if (!c) {
        setInvalid(c.error());
        InputFeedback::reportRejected(tr("Not applied: %1").arg(c.error()));
        return;
    }
    setModified(false);
    const int before = InputFeedback::rejectionCount();
    emit colorEdited(c.value());
    if (InputFeedback::rejectionCount() != before)
        setInvalid(InputFeedback::lastReason());
    else
        setInvalid({});
}

}  // namespace ui
