#include "ui/editorpanels.h"

#include "core/view/cameragestures.h"
#include "core/view/framing.h"
#include "ui/editing/document.h"
#include "ui/editing/settings.h"
#include "ui/panels/globaltargets.h"
#include "ui/panels/globalview.h"
#include "ui/panels/lightspanel.h"
#include "ui/panels/objectspanel.h"
#include "ui/panels/scenepanel.h"
#include "ui/widgets/viewport.h"
#include "ui/windowlayout.h"

#include <QAction>
#include <QDockWidget>
#include <QEvent>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMainWindow>
#include <QMenu>
#include <QTimer>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>

namespace ui {

namespace {

QDockWidget *makeDock(QMainWindow *window, const QString &title, const char *objectName, QWidget *content)
{
    auto *dock = new QDockWidget(title, window);
    dock->setObjectName(QLatin1String(objectName));
    dock->setWidget(content);
    WindowLayout::makeScrolling(dock);
    return dock;
}

}  // namespace

EditorPanels::EditorPanels(const WindowParts &parts) :
    QObject(parts.window), m_window(parts.window), m_document(parts.document)
{
    QMainWindow *window = parts.window;
    Document *document = parts.document;
    m_lights = new LightsPanel(document);
    m_objects = new ObjectsPanel(document);
    m_scene = new ScenePanel(document, parts.viewport);
    QDockWidget *objects = makeDock(window, tr("Objects"), "objectsDock", m_objects);
    QDockWidget *lights = makeDock(window, tr("Lights"), "lightsDock", m_lights);
    m_lightsDock = lights;
    QDockWidget *scene = makeDock(window, tr("Scene"), "sceneDock", m_scene);
    window->addDockWidget(Qt::LeftDockWidgetArea, objects);
    window->addDockWidget(Qt::LeftDockWidgetArea, scene);
    window->tabifyDockWidget(objects, scene);
    objects->raise();
    window->addDockWidget(Qt::RightDockWidgetArea, lights);

    // The Global view (CONTRACT §5): local | global of the current view, path traced while the
    // dock is shown, at the viewport's aspect (it follows its camera and its shape). Above it,
    // its stopping rule (ui::GlobalTargets: paths per pixel or noise, kept in settings); below
    // it, the status as word-wrapped text, so a narrow dock shows it all without overlap.
    m_global = new GlobalView(document);
    m_global->followView(parts.viewport);
    auto *globalPanel = new QWidget;
    auto *globalLayout = new QVBoxLayout(globalPanel);
    globalLayout->setContentsMargins(0, 0, 0, 0);
    globalLayout->setSpacing(2);
    globalLayout->addWidget(new GlobalTargets(m_global, globalPanel));
    globalLayout->addWidget(m_global, 1);
    auto *globalStatus = new QLabel(globalPanel);
    globalStatus->setObjectName(QStringLiteral("globalStatus"));
    globalStatus->setWordWrap(true);
    globalStatus->setContentsMargins(6, 0, 6, 2);
    globalStatus->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // never widens the dock
    globalLayout->addWidget(globalStatus);
    connect(m_global, &GlobalView::progressed, globalStatus,
            [this, globalStatus] { globalStatus->setText(m_global->statusText()); });
    auto *global = new QDockWidget(tr("Global"), window);
    global->setObjectName(QStringLiteral("globalDock"));
    global->setWidget(globalPanel);
    // A column of its own between the Objects column and the viewport: beside the viewport.
    window->addDockWidget(Qt::LeftDockWidgetArea, global, Qt::Horizontal);
    global->hide();
    connect(global, &QDockWidget::visibilityChanged, m_global, &GlobalView::setActive);
    // Shown for the first time, the dock takes half of the viewport's width beside it, so the
    // comparison sits next to the picture it compares, at its size (the float button undocks it).
    QWidget *viewport = parts.viewport;
    connect(global, &QDockWidget::visibilityChanged, this, [global, viewport, window, objects](bool visible) {
        if (!visible || global->property("placed").toBool())
            return;
        global->setProperty("placed", true);
        if (global->isFloating()) {
            const QRect area(viewport->mapToGlobal(QPoint(0, 0)), viewport->size());
            global->setGeometry(area.right() - area.width() / 2, area.top(), area.width() / 2, area.height());
            return;
        }
        // Half of the viewport's first width (ui/windowlayout.h); the Objects column keeps its own.
        const int w = window->width();
        const int left = int(w * WindowLayout::kLeftShare);
        const int half = std::max(240, int(w * (1.0 - WindowLayout::kLeftShare - WindowLayout::kRightShare) / 2));
        QTimer::singleShot(0, window, [window, objects, global, left, half] {
            window->resizeDocks({objects, global}, {left, half}, Qt::Horizontal);
        });
    });

    // The Edit menu (MainWindow puts it between File and View).
    QMenu *edit = parts.editMenu;
    m_undo = document->undoStack()->createUndoAction(edit, tr("&Undo"));
    m_undo->setShortcuts(QKeySequence::Undo);
    m_redo = document->undoStack()->createRedoAction(edit, tr("&Redo"));
    m_redo->setShortcuts(QKeySequence::Redo);
    edit->addAction(m_undo);
    edit->addAction(m_redo);
    edit->addSeparator();
    QAction *duplicate =
        edit->addAction(tr("&Duplicate Object"), QKeySequence(Qt::CTRL | Qt::Key_D), this,
                        [this] { m_document->duplicateObject(m_document->selectedObject()); });
    duplicate->setObjectName(QStringLiteral("duplicateObject"));
    duplicate->setToolTip(tr("A copy of the selected object, placed beside the others"));
    edit->addSeparator();
    m_reset = edit->addAction(tr("Reset to &Defaults"), document, &Document::resetToDefaults);
    m_reset->setToolTip(tr("The default scene (undoable)"));
    QMenu *view = parts.viewMenu;
    view->addSeparator();
    view->addAction(tr("&Frame All"), QKeySequence(Qt::Key_F), m_scene, &ScenePanel::frameAllObjects);
    m_frameSelected =
        view->addAction(tr("Frame &Selected"), QKeySequence(Qt::SHIFT | Qt::Key_F), this, [this] {
            Document *doc = m_document;
            doc->endInteraction();
            doc->setCamera(frameSelected(doc->scene(), doc->objectMeshes(), doc->selectedObject()),
                           QStringLiteral("camera:frame"));
            doc->endInteraction();
        });
    m_frameSelected->setToolTip(tr("Aim the camera at the selected object and fit it in the view"));
    view->addAction(tr("Reset &Camera"), QKeySequence(Qt::CTRL | Qt::Key_0), m_scene,
                    &ScenePanel::resetCamera);
    // The six axis views on the numeric keypad, as in Blender: 1 front, 3 right, 7 top, and with
    // Ctrl the opposite side (core::axisView).
    QMenu *axes = view->addMenu(tr("Camera &Views"));
    axes->setObjectName(QStringLiteral("cameraViewsMenu"));
    const struct
    {
        const char *name;
        core::AxisView view;
        QKeySequence key;
    } axisViews[] = {
        {"&Front", core::AxisView::Front, QKeySequence(Qt::KeypadModifier | Qt::Key_1)},
        {"&Back", core::AxisView::Back, QKeySequence(Qt::ControlModifier | Qt::KeypadModifier | Qt::Key_1)},
        {"&Right", core::AxisView::Right, QKeySequence(Qt::KeypadModifier | Qt::Key_3)},
        {"&Left", core::AxisView::Left, QKeySequence(Qt::ControlModifier | Qt::KeypadModifier | Qt::Key_3)},
        {"&Top", core::AxisView::Top, QKeySequence(Qt::KeypadModifier | Qt::Key_7)},
        {"B&ottom", core::AxisView::Bottom,
         QKeySequence(Qt::ControlModifier | Qt::KeypadModifier | Qt::Key_7)},
    };
    for (const auto &a : axisViews) {
        QAction *action = axes->addAction(tr(a.name), a.key, m_scene,
                                          [this, v = int(a.view)] { m_scene->showAxisView(v); });
        action->setObjectName(QStringLiteral("axisView%1").arg(int(a.view)));
    }
    // Keypad 5 switches between perspective and orthographic, as in Blender: a view setting
    // (Viewport::setOrthographic), not a scene field, since CONTRACT §2's camera is perspective.
    axes->addSeparator();
    Viewport *viewport3d = parts.viewport;
    QAction *ortho = axes->addAction(tr("&Orthographic"));
    ortho->setObjectName(QStringLiteral("orthographicAction"));
    ortho->setCheckable(true);
    ortho->setChecked(viewport3d->orthographic());
    ortho->setShortcut(QKeySequence(Qt::KeypadModifier | Qt::Key_5));
    ortho->setToolTip(tr("A parallel projection of the view (the saved scene and exports stay perspective)"));
    connect(ortho, &QAction::toggled, viewport3d, &Viewport::setOrthographic);
    connect(viewport3d, &Viewport::orthographicChanged, ortho, &QAction::setChecked);
    buildSavedViewsMenu(view);
    QAction *toggleGlobal = global->toggleViewAction();
    toggleGlobal->setText(tr("&Global View (path traced)"));
    toggleGlobal->setShortcut(QKeySequence(Qt::Key_F7));
    toggleGlobal->setToolTip(
        tr("The current view path-traced beside the local model, with a split line to drag"));
    view->addAction(toggleGlobal);
    QMenu *docks = view->addMenu(tr("&Panels"));
    for (QDockWidget *d : window->findChildren<QDockWidget *>())
        docks->addAction(d->toggleViewAction());

    window->installEventFilter(this);
}

core::Camera EditorPanels::frameSelected(const core::Scene &scene, const core::MeshList &meshes, int object)
{
    return core::frameObject(scene, meshes, object);
}

bool EditorPanels::eventFilter(QObject *watched, QEvent *event)
{
    if (watched == m_window) {
        if (event->type() == QEvent::Show && !m_restored) {
            m_restored = true;
            restoreLayout();
        } else if (event->type() == QEvent::Close) {
            saveLayout();
        }
    }
    return QObject::eventFilter(watched, event);
}

void EditorPanels::buildSavedViewsMenu(QMenu *view)
{
    QMenu *saved = view->addMenu(tr("Saved Vie&ws"));
    saved->setObjectName(QStringLiteral("savedViewsMenu"));
    // Rebuilt each time it opens, from the scene's list.
    connect(saved, &QMenu::aboutToShow, this, [this, saved] {
        saved->clear();
        QAction *save = saved->addAction(tr("&Save Current View…"), this, [this] {
            const std::vector<core::SavedView> &views = m_document->scene().views;
            bool ok = false;
            const QString name =
                QInputDialog::getText(m_window, tr("Save View"), tr("Name of the view:"), QLineEdit::Normal,
                                      tr("View %1").arg(views.size() + 1), &ok)
                    .trimmed();
            if (ok && !name.isEmpty())
                saveCurrentView(name);
        });
        save->setObjectName(QStringLiteral("saveViewAction"));
        const std::vector<core::SavedView> &views = m_document->scene().views;
        if (views.empty())
            return;
        saved->addSeparator();
        QMenu *remove = nullptr;
        for (size_t i = 0; i < views.size(); ++i) {
            const QString name = QString::fromStdString(views[i].name);
            QAction *go = saved->addAction(name, this, [this, i] { goToSavedView(int(i)); });
            go->setObjectName(QStringLiteral("savedView%1").arg(i));
            if (i < 9)
                go->setShortcut(QKeySequence(Qt::ALT | Qt::Key(Qt::Key_1 + int(i))));
            if (!remove) {
                saved->addSeparator();
                remove = saved->addMenu(tr("&Delete"));
            }
        }
        for (size_t i = 0; i < views.size(); ++i)
            remove->addAction(QString::fromStdString(views[i].name), this, [this, i] {
                std::vector<core::SavedView> after = m_document->scene().views;
                if (i >= after.size())
                    return;
                const QString name = QString::fromStdString(after[i].name);
                after.erase(after.begin() + long(i));
                m_document->setViews(after, tr("Delete view %1").arg(name));
            });
    });
}

void EditorPanels::saveCurrentView(const QString &name)
{
    std::vector<core::SavedView> views = m_document->scene().views;
    core::SavedView v {name.toStdString(), m_document->scene().camera};
    // A view of the same name is replaced (it is the user's way to update one).
    const auto same =
        std::find_if(views.begin(), views.end(), [&](const core::SavedView &o) { return o.name == v.name; });
    if (same != views.end())
        *same = v;
    else
        views.push_back(v);
    m_document->setViews(views, tr("Save view %1").arg(name));
}

void EditorPanels::goToSavedView(int index)
{
    const std::vector<core::SavedView> &views = m_document->scene().views;
    if (index < 0 || size_t(index) >= views.size())
        return;
    m_document->endInteraction();
    m_document->setCamera(views[size_t(index)].camera, QStringLiteral("camera:saved"));
    m_document->endInteraction();
}

void EditorPanels::restoreLayout()
{
    const std::unique_ptr<QSettings> settings = editorSettings();
    const QByteArray geometry = settings->value(QStringLiteral("window/geometry")).toByteArray();
    const QByteArray state = settings->value(QStringLiteral("window/state")).toByteArray();
    if (!geometry.isEmpty())
        m_window->restoreGeometry(geometry);
    else if (m_layout)
        m_layout->firstShowWithoutSavedLayout();  // the default: fitted to the screen
    if (!state.isEmpty())
        m_window->restoreState(state);
}

void EditorPanels::saveLayout()
{
    const std::unique_ptr<QSettings> settings = editorSettings();
    settings->setValue(QStringLiteral("window/geometry"), m_window->saveGeometry());
    settings->setValue(QStringLiteral("window/state"), m_window->saveState());
}

}  // namespace ui
