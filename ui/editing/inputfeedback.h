#pragma once
// Honest inputs, window-wide:
// - InputFeedback: one place where a rejected input is reported (a spin box value out of its
//   range, an edit the Document refused because CONTRACT §2 forbids it, e.g. attenuation
//   0, 0, 0). The control that took the input frames itself red; MainWindow shows the reason
//   in the status bar. rejectionCount() lets a control tell whether the edit it just made was
//   refused (it emits, the Document validates synchronously, the count moves).
// - DocumentUndoKeys: Ctrl+Z / Ctrl+Shift+Z (QKeySequence::Undo/Redo) always reach the
//   document's Undo/Redo actions, even while a spin box or text field has the focus (a line
//   edit would otherwise take them for its own text undo). Typed values are already document
//   edits, so undoing the document is what the user means.
#include <QObject>
#include <QString>

namespace ui {

class InputFeedback : public QObject
{
    Q_OBJECT
public:
    static InputFeedback *instance();
    /// Reports a refused input: counts it, keeps the reason, emits rejected(reason).
    static void reportRejected(const QString &reason);
    static int rejectionCount();
    static QString lastReason();
    /// The control that reported `reason` holds a usable value again: emits resolved(reason),
    /// so the status bar drops that line if it still shows it.
    static void reportResolved(const QString &reason);

signals:
    void rejected(const QString &reason);
    void resolved(const QString &reason);

private:
    using QObject::QObject;
    int m_count = 0;
    QString m_last;
};

/// Installed on the application by MainWindow; acts on key events whose target is inside
/// `window` only.
class DocumentUndoKeys : public QObject
{
    Q_OBJECT
public:
    explicit DocumentUndoKeys(QWidget *window);

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    QWidget *m_window;
};

}  // namespace ui
