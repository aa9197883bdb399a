#pragma once
// Wires the editing side into a MainWindow without growing the shared window class: the
// Lights, Objects and Scene docks, the Edit menu (Undo/Redo from the Document's QUndoStack with
// QKeySequence::Undo/Redo, Reset to defaults), View→Frame All (F) / Frame Selected (Shift+F) /
// Reset Camera, and the window's geometry and dock layout remembered in the editor's settings
// (ui/editing/settings.h):
// restored when the window is first shown, saved when it closes.
#include "core/model/meshset.h"
#include "core/model/scene.h"
#include "ui/windowparts.h"

#include <QObject>

#include <vector>

class QAction;
class QDockWidget;
class QMainWindow;

namespace ui {

class Document;
class GlobalView;
class LightsPanel;
class ObjectsPanel;
class ScenePanel;
class WindowLayout;

class EditorPanels : public QObject
{
    Q_OBJECT
public:
    /// Builds the Objects, Scene, Lights and Global docks into `parts.window` (becomes its
    /// child), fills `parts.editMenu` and adds to `parts.viewMenu`.
    explicit EditorPanels(const WindowParts &parts);
    /// The layout whose screen-fitted default applies when no layout was saved (set by
    /// MainWindow once every dock exists).
    void setWindowLayout(WindowLayout *layout) { m_layout = layout; }

    LightsPanel *lightsPanel() const { return m_lights; }
    ObjectsPanel *objectsPanel() const { return m_objects; }
    ScenePanel *scenePanel() const { return m_scene; }
    GlobalView *globalView() const { return m_global; }
    QDockWidget *lightsDock() const { return m_lightsDock; }
    QAction *undoAction() const { return m_undo; }
    QAction *redoAction() const { return m_redo; }
    QAction *resetAction() const { return m_reset; }
    QAction *frameSelectedAction() const { return m_frameSelected; }
    /// View → Saved Views' actions without their dialog (also for tests): the current camera
    /// saved as `name` (replacing a view of that name), and the camera of saved view `index`.
    void saveCurrentView(const QString &name);
    void goToSavedView(int index);
    /// ScenePanel::frameAll for object `object` alone (View → Frame Selected, Shift+F); an
    /// out-of-range index frames everything.
    static core::Camera frameSelected(const core::Scene &scene, const core::MeshList &meshes, int object);

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    /// View → Saved Views: save the current camera under a name, go to a saved one (Alt+1…9),
    /// delete one; the views live in the scene (core::Scene::views), each change one undo step.
    void buildSavedViewsMenu(QMenu *view);
    void restoreLayout();
    void saveLayout();

    QMainWindow *m_window;
    Document *m_document;
    WindowLayout *m_layout = nullptr;
    QDockWidget *m_lightsDock = nullptr;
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
