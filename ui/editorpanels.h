#pragma once
// Wires the editing side into a MainWindow without growing the shared window class: the
// Lights, Objects and Scene docks, the Edit menu (Undo/Redo from the Document's QUndoStack with
// QKeySequence::Undo/Redo, Reset to defaults), View→Frame All (F) / Reset Camera, and the
// window's geometry and dock layout remembered in the editor's settings (ui/editing/settings.h):
// restored when the window is first shown, saved when it closes.
#include <QObject>

class QAction;

namespace ui {

class LightsPanel;
class MainWindow;
class ObjectsPanel;
class ScenePanel;

class EditorPanels : public QObject
{
    Q_OBJECT
public:
    /// Builds the docks and menus into `window` (becomes its child).
    explicit EditorPanels(MainWindow *window);

    LightsPanel *lightsPanel() const { return m_lights; }
    ObjectsPanel *objectsPanel() const { return m_objects; }
    ScenePanel *scenePanel() const { return m_scene; }
    QAction *undoAction() const { return m_undo; }
    QAction *redoAction() const { return m_redo; }
    QAction *resetAction() const { return m_reset; }

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    void restoreLayout();
    void saveLayout();

    MainWindow *m_window;
    LightsPanel *m_lights;
    ObjectsPanel *m_objects;
    ScenePanel *m_scene;
    QAction *m_undo;
    QAction *m_redo;
    QAction *m_reset;
    bool m_restored = false;
};

} // namespace ui
