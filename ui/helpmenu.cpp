#include "ui/helpmenu.h"

#include "core/io/modelimport.h"
#include "ui/widgets/viewport.h"

#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QTextBrowser>
#include <QVBoxLayout>

namespace ui {

namespace {

void collectShortcuts(const QMenu *menu, const QString &path, QStringList &rows)
{
    for (QAction *a : menu->actions()) {
        if (a->isSeparator())
            continue;
        const QString text = QString(a->text()).remove(QLatin1Char('&'));
        if (a->menu()) {
            collectShortcuts(a->menu(), path + QStringLiteral(" → ") + text, rows);
            continue;
        }
        QStringList keys;
        for (const QKeySequence &k : a->shortcuts())
            keys << k.toString(QKeySequence::NativeText).toHtmlEscaped();
        if (keys.isEmpty())
            continue;
        rows << QStringLiteral("<tr><td>%1</td><td>%2</td><td><b>%3</b></td></tr>")
                    .arg(path.toHtmlEscaped(), text.toHtmlEscaped(), keys.join(QStringLiteral(", ")));
    }
}

}  // namespace

QString HelpMenu::userGuideUrl()
{
    return QStringLiteral("qrc:/docs/docs/user-guide.md");
}

HelpMenu::HelpMenu(QMainWindow *window, Viewport *viewport) :
    QObject(window), m_window(window), m_viewport(viewport)
{
    QMenu *help = window->menuBar()->addMenu(tr("&Help"));
    help->setObjectName(QStringLiteral("helpMenu"));
    m_guide = help->addAction(tr("&User Guide"), this, [this] { showUserGuide(); });
    m_guide->setShortcuts(QKeySequence::HelpContents);  // F1
    m_guide->setToolTip(tr("How to use the editor, and the project's documents, in a window of their own"));
    m_shortcuts = help->addAction(tr("&Keyboard Shortcuts"), this, [this] { showShortcuts(); });
    m_shortcuts->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Slash));
    help->addSeparator();
    m_about = help->addAction(tr("&About Phong Editor"), this, [this] {
        QMessageBox::about(m_window, tr("About Phong Editor"), aboutText());
    });
    m_about->setMenuRole(QAction::AboutRole);
    QAction *aboutQt = help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
    aboutQt->setMenuRole(QAction::AboutQtRole);
}

QString HelpMenu::aboutText() const
{
    const QString version = QCoreApplication::applicationVersion().isEmpty()
                                ? tr("(development build)")
                                : QCoreApplication::applicationVersion();
    QString gl = m_viewport->glRendererName();
    if (gl.isEmpty())
        gl = m_viewport->glError().isEmpty() ? tr("not started yet")
                                             : tr("none: %1").arg(m_viewport->glError());
    return tr("<h3>Phong Editor %1</h3>"
              "<p>A material and light editor for the Phong reflection model: "
              "I = k<sub>a</sub> I<sub>a</sub> + Σ f<sub>att</sub> f<sub>spot</sub> (k<sub>d</sub> I (n·l) + "
              "k<sub>s</sub> I (r·v)<sup>α</sup>).</p>"
              "<table>"
              "<tr><td>Qt</td><td>%2 (built with %3)</td></tr>"
              "<tr><td>Assimp</td><td>%4</td></tr>"
              "<tr><td>OpenGL renderer</td><td>%5</td></tr>"
              "</table>")
        .arg(version.toHtmlEscaped(), QString::fromLatin1(qVersion()), QStringLiteral(QT_VERSION_STR),
             QString::fromStdString(core::assimpVersion()), gl.toHtmlEscaped());
}

QString HelpMenu::shortcutsHtml() const
{
    QStringList rows;
    for (QAction *a : m_window->menuBar()->actions())
        if (a->menu())
            collectShortcuts(a->menu(), QString(a->text()).remove(QLatin1Char('&')), rows);
    const QString mouse = tr(
        "<tr><td>Viewport</td><td>Select an object or a light</td><td><b>click</b></td></tr>"
        "<tr><td>Viewport</td><td>Move, rotate, scale the selection</td><td><b>drag a gizmo handle</b></td></tr>"
        "<tr><td>Viewport</td><td>Orbit</td><td><b>left drag</b></td></tr>"
        "<tr><td>Viewport</td><td>Pan</td><td><b>middle drag, Shift+left drag</b></td></tr>"
        "<tr><td>Viewport</td><td>Zoom</td><td><b>wheel</b></td></tr>"
        "<tr><td>Viewport</td><td>Probe a point</td><td><b>Ctrl+click</b></td></tr>"
        "<tr><td>Equation panel</td><td>Change a coefficient</td><td><b>drag the number left/right</b></td></tr>"
        "<tr><td>Any number box</td><td>Type a value (1e6 works)</td><td><b>Enter</b></td></tr>");
    return tr("<h3>Keyboard shortcuts</h3><table cellspacing=\"4\">"
              "<tr><th align=\"left\">Where</th><th align=\"left\">What</th><th align=\"left\">Key</th></tr>%1</table>"
              "<h3>Mouse</h3><table cellspacing=\"4\">%2</table>")
        .arg(rows.join(QString()), mouse);
}

QTextBrowser *HelpMenu::showBrowser(QPointer<QDialog> &dialog, const QString &title,
                                    const QString &objectName)
{
    if (!dialog) {
        dialog = new QDialog(m_window);
        dialog->setObjectName(objectName);
        dialog->setWindowTitle(title);
        auto *layout = new QVBoxLayout(dialog);
        auto *browser = new QTextBrowser(dialog);
        browser->setOpenExternalLinks(true);
        layout->addWidget(browser);
        auto *buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
        connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
        layout->addWidget(buttons);
        dialog->resize(760, 640);
    }
    dialog->show();
    dialog->raise();
    dialog->activateWindow();
    return dialog->findChild<QTextBrowser *>();
}

QTextBrowser *HelpMenu::showUserGuide()
{
    const bool fresh = !m_guideDialog;
    QTextBrowser *browser =
        showBrowser(m_guideDialog, tr("Phong Editor — User Guide"), QStringLiteral("userGuide"));
    if (fresh) {
        // Back to the guide from any page it links to.
        auto *home = new QPushButton(tr("&Guide"), m_guideDialog);
        connect(home, &QPushButton::clicked, browser, &QTextBrowser::home);
        if (auto *buttons = m_guideDialog->findChild<QDialogButtonBox *>())
            buttons->addButton(home, QDialogButtonBox::ActionRole);
        auto *back = new QPushButton(tr("&Back"), m_guideDialog);
        connect(back, &QPushButton::clicked, browser, &QTextBrowser::backward);
        if (auto *buttons = m_guideDialog->findChild<QDialogButtonBox *>())
            buttons->addButton(back, QDialogButtonBox::ActionRole);
        browser->setSource(QUrl(userGuideUrl()), QTextDocument::MarkdownResource);
    }
    return browser;
}

QTextBrowser *HelpMenu::showShortcuts()
{
    QTextBrowser *browser =
        showBrowser(m_shortcutsDialog, tr("Keyboard Shortcuts"), QStringLiteral("shortcuts"));
    browser->setHtml(shortcutsHtml());  // read again: menus may have grown
    return browser;
}

}  // namespace ui
