#include "ui/widgets/stabilityindicator.h"

#include "core/analysis/stability.h"
#include "ui/editing/document.h"
#include "ui/editing/userwords.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QStyle>

namespace ui {

StabilityIndicator::StabilityIndicator(Document *document, QWidget *parent) :
    QWidget(parent), m_document(document), m_icon(new QLabel(this)), m_text(new QLabel(this))
{
    auto *layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    const int side = style()->pixelMetric(QStyle::PM_SmallIconSize, nullptr, this);
    m_icon->setPixmap(style()->standardIcon(QStyle::SP_MessageBoxWarning, nullptr, this).pixmap(side, side));
    layout->addWidget(m_icon);
    layout->addWidget(m_text);
    connect(m_document, &Document::changed, this, &StabilityIndicator::refresh);
    refresh();
}

QString StabilityIndicator::text() const
{
    return m_text->text();
}

void StabilityIndicator::refresh()
{
    const std::vector<core::StabilityWarning> warnings = core::stabilityWarnings(m_document->scene());
    m_count = int(warnings.size());
    if (warnings.empty()) {
        m_text->clear();
        setToolTip(QString());
        setVisible(false);
        return;
    }
    const core::Scene &scene = m_document->scene();
    QString shown = describeProblem(warnings.front().path, warnings.front().message, scene);
    if (warnings.size() > 1)
        shown += tr(" (+%1 more)").arg(warnings.size() - 1);
    m_text->setText(shown);
    QStringList lines;
    for (const core::StabilityWarning &w : warnings)
        lines << describeProblem(w.path, w.message, scene);
    setToolTip(tr("Values outside the numerically stable range (they are applied; the viewport's "
                  "float evaluation may differ from the exact render):\n") +
               lines.join('\n'));
    setVisible(true);
}

}  // namespace ui
