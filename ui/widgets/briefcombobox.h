#pragma once
// A combo box for a narrow dock: closed, it shows each choice's short name ("Phong"); its list
// shows the full entry ("Phong: max(r·v, 0)^α"), wide enough to read, and the current entry's
// full text is in the tooltip beside the box's own explanation. Its size hints follow the short
// names, so a dock does not grow (or get cut off) for the longest formula.
#include <QComboBox>

namespace ui {

class BriefComboBox : public QComboBox
{
    Q_OBJECT
public:
    explicit BriefComboBox(QWidget *parent = nullptr);

    /// One choice: `brief` when closed, `full` in the list (its item text), `value` its data.
    void addChoice(const QString &brief, const QString &full, const QVariant &value);
    /// The explanation of the whole box; the current choice's full text is added below it.
    void setExplanation(const QString &text);
    /// What the closed box shows for the current choice.
    QString briefText() const;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;
    void showPopup() override;

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    QSize hintFor(bool minimum) const;
    void updateToolTip();

    QString m_explanation;
};

}  // namespace ui
