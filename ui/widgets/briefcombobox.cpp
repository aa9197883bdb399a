#include "ui/widgets/briefcombobox.h"

#include <QAbstractItemView>
#include <QStyleOptionComboBox>
#include <QStylePainter>

#include <algorithm>

namespace ui {

namespace {
constexpr int kBriefRole = Qt::UserRole + 100;
}

BriefComboBox::BriefComboBox(QWidget *parent) : QComboBox(parent)
{
    setSizeAdjustPolicy(QComboBox::AdjustToContentsOnFirstShow);
    connect(this, &QComboBox::currentIndexChanged, this, &BriefComboBox::updateToolTip);
}

void BriefComboBox::addChoice(const QString &brief, const QString &full, const QVariant &value)
{
    addItem(full, value);
    setItemData(count() - 1, brief, kBriefRole);
    setItemData(count() - 1, full, Qt::ToolTipRole);
    updateGeometry();
    updateToolTip();
}

void BriefComboBox::setExplanation(const QString &text)
{
    m_explanation = text;
    updateToolTip();
}

QString BriefComboBox::briefText() const
{
    const QString brief = itemData(currentIndex(), kBriefRole).toString();
    return brief.isEmpty() ? currentText() : brief;
}

void BriefComboBox::updateToolTip()
{
    const QString full = currentText();
    setToolTip(m_explanation.isEmpty() ? full
               : full.isEmpty()        ? m_explanation
                                       : m_explanation + QStringLiteral("\n\nNow: ") + full);
}

QSize BriefComboBox::hintFor(bool minimum) const
{
    // QComboBox's own hint measures the item texts (the full ones); this one the brief names.
    QStyleOptionComboBox opt;
    initStyleOption(&opt);
    const QFontMetrics fm = fontMetrics();
    int width = fm.horizontalAdvance(QLatin1Char('x')) * (minimum ? 4 : 6);
    for (int i = 0; i < count(); ++i) {
        const QString brief = itemData(i, kBriefRole).toString();
        width = std::max(width, fm.horizontalAdvance(brief.isEmpty() ? itemText(i) : brief));
    }
    const QSize box = style()->sizeFromContents(QStyle::CT_ComboBox, &opt, QSize(width, fm.height()), this);
    return {box.width(), QComboBox::minimumSizeHint().height()};
}

QSize BriefComboBox::sizeHint() const
{
    return hintFor(false);
}

QSize BriefComboBox::minimumSizeHint() const
{
    return hintFor(true);
}

void BriefComboBox::showPopup()
{
    // The list is as wide as its longest entry, not only as wide as the closed box.
    QAbstractItemView *list = view();
    const int wanted = list->sizeHintForColumn(0) + 2 * list->frameWidth() + 24;
    list->setMinimumWidth(std::max(width(), wanted));
    QComboBox::showPopup();
}

void BriefComboBox::paintEvent(QPaintEvent *)
{
    QStylePainter painter(this);
    QStyleOptionComboBox opt;
    initStyleOption(&opt);
    opt.currentText = briefText();
    painter.drawComplexControl(QStyle::CC_ComboBox, opt);
    painter.drawControl(QStyle::CE_ComboBoxLabel, opt);
}

}  // namespace ui
