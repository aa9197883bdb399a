#pragma once
// What MainWindow hands the controllers it builds (FileController, EditorPanels, ViewController,
// WindowLayout): the window as a plain QMainWindow, the document, the viewport and the menus it
// made. A controller uses these pointers and never looks things up by object name or title,
// and no file in ui/ includes a header that includes it back (mainwindow.h is included by
// mainwindow.cpp and app/ only).
class QDockWidget;
class QMainWindow;
class QMenu;

namespace ui {

class Document;
class Viewport;

struct WindowParts
{
    QMainWindow *window = nullptr;
    Document *document = nullptr;
    Viewport *viewport = nullptr;
    QMenu *fileMenu = nullptr;  ///< empty until FileController fills it
    QMenu *editMenu = nullptr;  ///< empty until EditorPanels and FileController fill it
    QMenu *viewMenu = nullptr;
    QDockWidget *materialDock = nullptr;
};

}  // namespace ui
