#include "ui/editing/dialogs.h"

#include "core/io/errorline.h"

#include <QCheckBox>

namespace ui {

namespace {
DialogHook &hook()
{
    static DialogHook h;
    return h;
}
}  // namespace

void setDialogHook(DialogHook h)
{
    hook() = std::move(h);
}

DialogAnswer showDialog(QWidget *parent, const DialogRequest &request)
{
    if (hook())
        return hook()(request);
    QMessageBox box(request.icon, request.title, request.text, request.buttons, parent);
    box.setTextFormat(Qt::PlainText);  // a file named "<img src=…>" is a name, not markup
    if (request.defaultButton != QMessageBox::NoButton)
        box.setDefaultButton(request.defaultButton);
    QCheckBox *check = nullptr;
    if (!request.checkBoxText.isEmpty()) {
        check = new QCheckBox(request.checkBoxText, &box);
        box.setCheckBox(check);
    }
    box.exec();
    DialogAnswer answer;
    answer.button = box.standardButton(box.clickedButton());
    if (answer.button == QMessageBox::NoButton)
        answer.button = QMessageBox::Cancel;  // closed with Escape or the title bar
    answer.checked = check && check->isChecked();
    return answer;
}

void showError(QWidget *parent, const QString &title, const QString &text)
{
    showDialog(parent, {QMessageBox::Warning, title, errorLine(text), QMessageBox::Ok, QMessageBox::Ok, {}});
}

QString errorLine(const QString &text)
{
    const QByteArray utf8 = text.toUtf8();
    return QString::fromStdString(core::errorLine(std::string_view(utf8.constData(), size_t(utf8.size()))));
}

}  // namespace ui
