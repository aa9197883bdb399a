#include "ui/widgets/colorbutton.h"

#include <QColorDialog>

namespace ui {

ColorButton::ColorButton(QWidget *parent) : QPushButton(parent)
{
    setFixedWidth(40);
    applyColor(m_color);
    connect(this, &QPushButton::clicked, this, [this] {
        // Parented to the window, not to the button: a style sheet cascades to its widget's
        // children, and the swatch's would paint the dialog's own buttons in the swatch colour.
        const QColor chosen = QColorDialog::getColor(m_color, window(), m_title);
        if (!chosen.isValid())
            return;
        setColor(chosen);
        emit colorChosen(chosen);
    });
}

void ColorButton::setColor(const QColor &color)
{
    // Every document change refreshes the panels: an unchanged colour must not re-polish the
    // button (a style sheet is parsed and the button redrawn on each setStyleSheet).
    if (color != m_color)
        applyColor(color);
}

void ColorButton::applyColor(const QColor &color)
{
    m_color = color;
    // Scoped to the button: an unscoped rule would paint the tooltip in the swatch's colour
    // too (red text on red). The tooltip names the colour in numbers.
    setStyleSheet(QStringLiteral("QPushButton { background-color: %1; border: 1px solid palette(mid); }")
                      .arg(color.name()));
    setProperty("swatchColor", color.name());
}

}  // namespace ui
