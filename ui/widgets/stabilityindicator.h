#pragma once
// The status bar's warning when a scene value passes its numerically stable range
// (core::stabilityWarnings, docs/numerics.md): a warning icon and the first warning's text,
// "(+N more)" when there are several, the tooltip listing all of them. Hidden when there is
// none. It only warns: the Document applies every valid value as usual.
#include <QWidget>

class QLabel;

namespace ui {

class Document;

class StabilityIndicator : public QWidget
{
    Q_OBJECT
public:
    /// Follows `document` (Document::changed) from construction on.
    explicit StabilityIndicator(Document *document, QWidget *parent = nullptr);

    /// Number of warnings for the current scene.
    int warningCount() const { return m_count; }
    /// The text shown next to the icon ("" when there is no warning).
    QString text() const;

private:
    void refresh();

    Document *m_document;
    QLabel *m_icon;
    QLabel *m_text;
    int m_count = 0;
};

}  // namespace ui
