#include "ui/widgets/colorbutton.h"

#include <QColorDialog>

namespace ui {

ColorButton::ColorButton(QWidget *parent) : QPushButton(parent)
{
    setFixedWidth(40);
    setColor(m_color);
    connect(this, &QPushButton::clicked, this, [this] {
        const QColor chosen = QColorDialog::getColor(m_color, this, m_title);
        if (!chosen.isValid())
            return;
        setColor(chosen);
        emit colorChosen(chosen);
    });
}

void ColorButton::setColor(const QColor &color)
{
    m_color = color;
    setStyleSheet(QStringLiteral("background-color: %1").arg(color.name()));
}

} // namespace ui
