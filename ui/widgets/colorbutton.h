#pragma once
// A button that shows a colour and opens QColorDialog; colorChosen() fires only for a colour
// the user picked (never for setColor()).
#include <QColor>
#include <QPushButton>

namespace ui {

class ColorButton : public QPushButton
{
    Q_OBJECT
public:
    explicit ColorButton(QWidget *parent = nullptr);
    QColor color() const { return m_color; }
    void setColor(const QColor &color);
    /// Title of the colour dialog.
    void setDialogTitle(const QString &title) { m_title = title; }

signals:
    void colorChosen(const QColor &color);

private:
    void applyColor(const QColor &color);

    QColor m_color = Qt::white;
    QString m_title;
};

}  // namespace ui
