#pragma once
// The one place the file, preset, model and export code asks the user something or tells
// them an error. Every such box goes through showDialog(), so tests can answer it (a hook
// instead of a modal loop) and check what was said.
#include <QMessageBox>
#include <QString>

#include <functional>

class QWidget;

namespace ui {

struct DialogRequest
{
    QMessageBox::Icon icon = QMessageBox::Information;
    QString title;
    QString text;
    QMessageBox::StandardButtons buttons = QMessageBox::Ok;
    QMessageBox::StandardButton defaultButton = QMessageBox::NoButton;
    /// When not empty, the box has a checkbox with this label (e.g. "Load anyway").
    QString checkBoxText;
};

struct DialogAnswer
{
    QMessageBox::StandardButton button = QMessageBox::NoButton;
    bool checked = false;  ///< the checkbox's state when the box closed
};

/// Answers every box instead of the user while set (tests); an empty function restores the
/// real modal boxes.
using DialogHook = std::function<DialogAnswer(const DialogRequest &)>;
void setDialogHook(DialogHook hook);

/// Shows `request` as a modal QMessageBox (or hands it to the hook) and returns the answer.
DialogAnswer showDialog(QWidget *parent, const DialogRequest &request);
/// A warning box with one OK button: `title`, then errorLine(`text`) (the one-line error).
void showError(QWidget *parent, const QString &title, const QString &text);

/// `text` as one safe error line (core::errorLine: control characters, bidirectional
/// controls and bad UTF-8 escaped, at most 300 characters with "…"), for boxes and the status
/// bar. Every box shows its text as plain text, never as HTML.
QString errorLine(const QString &text);

}  // namespace ui
