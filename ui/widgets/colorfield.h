#pragma once
// Float per-channel entry for a colour coefficient, beside its swatch: a line edit showing
// "r, g, b" (e.g. "0.600, 0.050, 0.050"), linear, unclamped above 1 where CONTRACT §2 allows
// (intensities). Typing three numbers ≥ 0 (scientific notation too; commas, spaces or
// semicolons between them) and Enter applies them (colorEdited); anything else stays shown with
// a red frame and the reason in the status bar (InputFeedback), nothing applied.
#include "core/model/scene.h"
#include "ui/base/outcome.h"

#include <QLineEdit>

#include <optional>

namespace ui {

class ColorField : public QLineEdit
{
    Q_OBJECT
public:
    explicit ColorField(QWidget *parent = nullptr);
    /// Shows `color` (not while the user is typing in the field).
    void setColor(const core::Color &color);
    bool isInvalid() const { return m_invalid; }
    /// "r, g, b" → the colour, or nullopt and `reason`.
    static Outcome<core::Color> parse(const QString &text);
    static QString format(const core::Color &color);

signals:
    void colorEdited(const core::Color &color);

private:
    void apply();
    void setInvalid(const QString &reason);

    bool m_invalid = false;
    QString m_normalToolTip;
};

}  // namespace ui
