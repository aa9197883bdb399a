#pragma once
// The Help menu: User Guide (F1; docs/user-guide.md and the rest of docs/, compiled in as Qt
// resources and rendered in the app, links between them followed), Keyboard Shortcuts (every
// menu action that has one, read from the menus themselves, plus the mouse), About Phong
// Editor (the versions of the editor, Qt, Assimp and the GL renderer in use) and About Qt.
#include <QObject>
#include <QPointer>

class QAction;
class QDialog;
class QMainWindow;
class QTextBrowser;

namespace ui {

class Viewport;

class HelpMenu : public QObject
{
    Q_OBJECT
public:
    HelpMenu(QMainWindow *window, Viewport *viewport);

    QAction *userGuideAction() const { return m_guide; }
    QAction *shortcutsAction() const { return m_shortcuts; }
    QAction *aboutAction() const { return m_about; }

    /// The About box's text (HTML): editor, Qt (run time and build), Assimp, GL renderer.
    QString aboutText() const;
    /// The shortcuts as an HTML table: menu path, action, key; then the mouse.
    QString shortcutsHtml() const;
    /// Opens (or raises) the guide window; its browser for tests.
    QTextBrowser *showUserGuide();
    QTextBrowser *showShortcuts();
    /// The resource URL of the guide (qrc:/docs/docs/user-guide.md).
    static QString userGuideUrl();

private:
    QTextBrowser *showBrowser(QPointer<QDialog> &dialog, const QString &title, const QString &objectName);

    QMainWindow *m_window;
    Viewport *m_viewport;
    QAction *m_guide;
    QAction *m_shortcuts;
    QAction *m_about;
    QPointer<QDialog> m_guideDialog;
    QPointer<QDialog> m_shortcutsDialog;
};

}  // namespace ui
