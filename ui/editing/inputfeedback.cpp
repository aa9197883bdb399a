#include "ui/editing/inputfeedback.h"

#include <QApplication>
#include <QKeyEvent>
#include <QWidget>

namespace ui {

InputFeedback *InputFeedback::instance()
{
    static InputFeedback *hub = new InputFeedback(qApp);
    return hub;
}

void InputFeedback::reportRejected(const QString &reason)
{
    InputFeedback *hub = instance();
    ++hub->m_count;
    hub->m_last = reason;
    emit hub->rejected(reason);
}

void InputFeedback::reportResolved(const QString &reason)
{
    emit instance()->resolved(reason);
}

int InputFeedback::rejectionCount()
{
    return instance()->m_count;
}

QString InputFeedback::lastReason()
{
    return instance()->m_last;
}

DocumentUndoKeys::DocumentUndoKeys(QWidget *window) : QObject(window), m_window(window)
{
    qApp->installEventFilter(this);
}

bool DocumentUndoKeys::eventFilter(QObject *watched, QEvent *event)
{
    if (event->type() != QEvent::ShortcutOverride)
        return QObject::eventFilter(watched, event);
    auto *widget = qobject_cast<QWidget *>(watched);
    if (!widget || widget->window() != m_window)
        return QObject::eventFilter(watched, event);
    auto *key = static_cast<QKeyEvent *>(event);
    if (key->matches(QKeySequence::Undo) || key->matches(QKeySequence::Redo)) {
        // Not accepted: the shortcut map then fires the window's Undo/Redo action instead of
        // handing the key to the focused text field.
        event->ignore();
        return true;
    }
    return QObject::eventFilter(watched, event);
}

}  // namespace ui
