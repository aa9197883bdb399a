#include "ui/mainwindow.h"

#include "core/io/sceneio.h"
#include "core/io/scenemeshes.h"
#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"
#include "ui/editing/inputfeedback.h"
#include "ui/editorpanels.h"
#include "ui/filecontroller.h"
#include "ui/helpmenu.h"
#include "ui/panels/accuracypanel.h"
#include "ui/panels/equationpanel.h"
#include "ui/panels/exportdialog.h"
#include "ui/panels/materialpanel.h"
#include "ui/viewcontroller.h"
#include "ui/widgets/stabilityindicator.h"
#include "ui/widgets/viewport.h"
#include "ui/windowlayout.h"

#include <QActionGroup>
#include <QApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QImage>
#include <QImageWriter>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSaveFile>
#include <QStatusBar>

namespace ui {

MainWindow::MainWindow(QWidget *parent, std::optional<ViewportHost> host) :
    QMainWindow(parent), m_document(new Document(this)),
    m_viewport(new Viewport(m_document, this, host.value_or(savedViewportHost()))),
    m_materialPanel(new MaterialPanel(m_document, this)), m_frameLabel(new QLabel(this)),
    m_rendererLabel(new QLabel(this))
{
    setWindowTitle(tr("Phong Editor"));
    setCentralWidget(m_viewport);
    m_viewport->setReducedWhileMoving(savedReducedWhileMoving());

    auto *dock = new QDockWidget(tr("Material"), this);
    dock->setObjectName(QStringLiteral("materialDock"));
    dock->setWidget(m_materialPanel);
    addDockWidget(Qt::RightDockWidgetArea, dock);

    // The menus are made here, in their order, and handed to the controllers that fill them
    // (ui/windowparts.h): no controller looks a menu or a dock up by name.
    WindowParts parts;
    parts.window = this;
    parts.document = m_document;
    parts.viewport = m_viewport;
    parts.fileMenu = menuBar()->addMenu(tr("&File"));  // filled by FileController
    parts.editMenu = menuBar()->addMenu(tr("&Edit"));  // by EditorPanels and FileController
    parts.materialDock = dock;
    m_viewMenu = buildViewMenu();
    parts.viewMenu = m_viewMenu;
    auto *view = new ViewController(this, m_viewMenu, m_document, m_viewport);  // four-up, A/B, probe
    auto *panels = new EditorPanels(parts);  // Lights/Objects/Scene/Global docks, Edit, layout in QSettings
    m_fileController = new FileController(parts);  // File menu, presets dock, models, export, recovery
    m_fileController->setGlobalView(panels->globalView());
    view->setPresetBrowser(m_fileController->presetBrowser());
    view->setLightsDock(panels->lightsDock());

    // Accuracy dock (ui/accuracypanel.h): hidden until asked for, since it renders references.
    auto *accuracyDock = new QDockWidget(tr("Accuracy"), this);
    accuracyDock->setObjectName(QStringLiteral("accuracyDock"));
    accuracyDock->setWidget(new AccuracyPanel(m_document, m_viewport, accuracyDock));
    addDockWidget(Qt::RightDockWidgetArea, accuracyDock);
    accuracyDock->hide();
    m_viewMenu->addAction(accuracyDock->toggleViewAction());
    // The live equation (ui/equationpanel.h): a tab beside Lights.
    auto *equationDock = new QDockWidget(tr("Equation"), this);
    equationDock->setObjectName(QStringLiteral("equationDock"));
    m_equationPanel = new EquationPanel(m_document, m_viewport, equationDock);
    equationDock->setWidget(m_equationPanel);
    addDockWidget(Qt::RightDockWidgetArea, equationDock);
    m_viewMenu->addAction(equationDock->toggleViewAction());
    new HelpMenu(this, m_viewport);                 // the last menu: User Guide (F1), shortcuts, About
    m_layout = new WindowLayout(this, m_viewMenu);  // last: every dock exists (ui/windowlayout.h)
    panels->setWindowLayout(m_layout);

    statusBar()->addWidget(m_frameLabel);
    statusBar()->addWidget(
        new StabilityIndicator(m_document, this));  // numerics.md: values past their stable range
    statusBar()->addPermanentWidget(m_rendererLabel);
    connect(m_viewport, &Viewport::statsChanged, this, [this] {
        // At about 4 Hz. The last new shader variant and its compile + link time (GlRenderer).
        const double ms = m_viewport->lastFrameMs();
        const GlRenderer &r = m_viewport->renderer();
        QString text = tr("frame %1 ms").arg(ms, 0, 'f', 2);
        if (m_viewport->lastFrameReduced())  // View → Reduced Resolution While Moving, in effect
            text += tr("  ·  1/%1 resolution while moving").arg(m_viewport->lastFrameDivisor());
        if (!r.lastCompileKey().isEmpty()) {
            // In the user's words; the variant key (docs/variants.md) is in the tooltip.
            text += tr("  ·  shader for this scene built in %1 ms").arg(r.lastCompileMs(), 0, 'f', 1);
            m_frameLabel->setToolTip(
                tr("The viewport compiles a shader specialised to the scene's lights and "
                   "shading (docs/variants.md); the last one was %1.")
                    .arg(r.lastCompileKey()));
        }
        m_frameLabel->setText(text);
    });
    // Refused inputs (out of range, or what CONTRACT §2 forbids) are said, not swallowed.
    connect(InputFeedback::instance(), &InputFeedback::rejected, this,
            [this](const QString &reason) { statusBar()->showMessage(reason, 10000); });
    connect(InputFeedback::instance(), &InputFeedback::resolved, this, [this](const QString &reason) {
        if (statusBar()->currentMessage() == reason)
            statusBar()->clearMessage();  // the box that was refused holds a usable value now
    });
    new DocumentUndoKeys(this);  // Ctrl+Z undoes the document, whatever has the focus
    connect(m_viewport, &Viewport::glInitialized, this, [this](bool ok) {
        QString text = ok ? m_viewport->glRendererName() : tr("no OpenGL: %1").arg(m_viewport->glError());
        // Which surface draws the view, and why when it is the software default.
        if (ok && m_viewport->host() == ViewportHost::Native)
            text += softwareOpenGlRenderer().isEmpty() ? tr("  ·  native viewport")
                                                       : tr("  ·  native viewport (software OpenGL)");
        m_rendererLabel->setText(errorLine(text));
    });
}

QMenu *MainWindow::buildViewMenu()
{
    QMenu *view = menuBar()->addMenu(tr("&View"));
    view->setObjectName(QStringLiteral("viewMenu"));
    // Term views are a view setting (not saved); interpolation and reflection are scene data.
    auto *terms = new QActionGroup(this);
    const std::pair<QString, core::TermView> termItems[] = {
        {tr("&Combined"), core::TermView::Combined},
        {tr("&Ambient term"), core::TermView::Ambient},
        {tr("&Diffuse term"), core::TermView::Diffuse},
        {tr("&Specular term"), core::TermView::Specular},
        {tr("&Visibility V of the selected light (shadows)"), core::TermView::Visibility}};
    for (const auto &[label, term] : termItems) {
        QAction *a = view->addAction(label);
        a->setCheckable(true);
        a->setChecked(term == m_viewport->termView());
        terms->addAction(a);
        connect(a, &QAction::triggered, this, [this, term = term] { m_viewport->setTermView(term); });
    }
    view->addSeparator();
    auto *interpolation = new QActionGroup(this);
    const std::pair<QString, core::Interpolation> interpItems[] = {
        {tr("&Flat"), core::Interpolation::Flat},
        {tr("&Gouraud"), core::Interpolation::Gouraud},
        {tr("&Phong interpolation"), core::Interpolation::Phong}};
    for (const auto &[label, mode] : interpItems) {
        QAction *a = view->addAction(label);
        a->setCheckable(true);
        interpolation->addAction(a);
        connect(a, &QAction::triggered, this, [this, mode = mode] {
            core::Shading s = m_document->scene().shading;
            s.interpolation = mode;
            m_document->setShading(s);
        });
        connect(m_document, &Document::changed, a,
                [this, a, mode = mode] { a->setChecked(m_document->scene().shading.interpolation == mode); });
        a->setChecked(m_document->scene().shading.interpolation == mode);
    }
    view->addSeparator();
    auto *reflection = new QActionGroup(this);
    const std::pair<QString, core::Reflection> reflItems[] = {
        {tr("Phong &reflection"), core::Reflection::Phong},
        {tr("&Blinn-Phong reflection"), core::Reflection::BlinnPhong}};
    for (const auto &[label, model] : reflItems) {
        QAction *a = view->addAction(label);
        a->setCheckable(true);
        reflection->addAction(a);
        connect(a, &QAction::triggered, this, [this, model = model] {
            core::Shading s = m_document->scene().shading;
            s.reflection = model;
            m_document->setShading(s);
        });
        connect(m_document, &Document::changed, a,
                [this, a, model = model] { a->setChecked(m_document->scene().shading.reflection == model); });
        a->setChecked(m_document->scene().shading.reflection == model);
    }
    view->addSeparator();
    // The preference for the viewport's surface (ui/widgets/viewport.h); the surface is made
    // with the window, so the choice applies from the next start.
    QAction *native = view->addAction(tr("&Native Viewport Window"));
    native->setObjectName(QStringLiteral("nativeViewportAction"));
    native->setCheckable(true);
    native->setChecked(savedViewportHost() == ViewportHost::Native);
    const QString software = softwareOpenGlRenderer();
    if (!software.isEmpty())
        native->setText(tr("&Native Viewport Window (default on software OpenGL)"));
    native->setToolTip(tr("Draw the 3D view in a window of its own instead of a widget, so that only the "
                          "view is redrawn each frame, not the whole window (much faster with software "
                          "OpenGL, the default there). The choice is kept; it takes effect when the "
                          "editor starts next."));
    connect(native, &QAction::toggled, this, [this](bool on) {
        saveViewportHost(on ? ViewportHost::Native : ViewportHost::Widget);
        statusBar()->showMessage(on == (m_viewport->host() == ViewportHost::Native)
                                     ? tr("The viewport is already drawn this way.")
                                     : tr("The viewport will be drawn %1 when the editor starts next.")
                                           .arg(on ? tr("in a window of its own") : tr("as a widget")),
                                 10000);
    });
    // The moving view's resolution (ui/widgets/viewport.h, docs/tradeoff.md): applies at once.
    QAction *reduced = view->addAction(tr("&Reduced Resolution While Moving"));
    reduced->setObjectName(QStringLiteral("reducedResolutionAction"));
    reduced->setCheckable(true);
    reduced->setChecked(m_viewport->reducedWhileMoving());
    if (!software.isEmpty())
        reduced->setText(tr("&Reduced Resolution While Moving (default on software OpenGL)"));
    reduced->setToolTip(tr("While the view orbits, a value is dragged or a light moves, and just after an "
                           "undo, draw the scene at half the width and height and stretch it over the "
                           "view; the full picture returns when the view is still. The choice is kept."));
    connect(reduced, &QAction::toggled, this, [this](bool on) {
        saveReducedWhileMoving(on);
        m_viewport->setReducedWhileMoving(on);
    });
    return view;
}

Outcome<> MainWindow::openScene(const QString &path)
{
    core::Result<core::OpenedScene> opened = core::openSceneFile(path.toStdString());
    if (!opened)
        return opened.error();  // its one safe line, as the status bar shows it
    m_document->setScene(opened.value().scene, path, std::move(opened.value().meshes));
    return {};
}

Outcome<> MainWindow::writeImage(const core::Image &image, const QString &path)
{
    return writeImageFile(image, path, {});  // the one image-writing path (exportdialog.h)
}

}  // namespace ui
