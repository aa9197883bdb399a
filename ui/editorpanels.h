#pragma once
// Wires the editing side into a MainWindow without growing the shared window class: the
// Lights, Objects and Scene docks, the Edit menu (Undo/Redo from the Document's QUndoStack with
// QKeySequence::Undo/Redo, Reset to defaults), View→Frame All (F) / Frame Selected (Shift+F) /
// Reset Camera, and the window's geometry and dock layout remembered in the editor's settings
// (ui/editing/settings.h):
// restored when the window is first shown, saved when it closes.
#include "core/model/mesh.h"
#include "core/model/scene.h"

#include <QObject>

#include <vector>

class QAction;

namespace ui {

class GlobalView;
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
    GlobalView *globalView() const { return m_global; }
    QAction *undoAction() const { return m_undo; }
    QAction *redoAction() const { return m_redo; }
    QAction *resetAction() const { return m_reset; }
    QAction *frameSelectedAction() const { return m_frameSelected; }
    /// ScenePanel::frameAll for object `object` alone (View → Frame Selected, Shift+F); an
    /// out-of-range index frames everything.
    static core::Camera frameSelected(const core::Scene &scene, const std::vector<core::Mesh> &meshes,
                                      int object);

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    void restoreLayout();
    void saveLayout();

    MainWindow *m_window;
    LightsPanel *m_lights;
    ObjectsPanel *m_objects;
    ScenePanel *m_scene;
    GlobalView *m_global = nullptr;
    QAction *m_undo;
    QAction *m_redo;
    QAction *m_reset;
    QAction *m_frameSelected = nullptr;
    bool m_restored = false;
};

}  // namespace ui
