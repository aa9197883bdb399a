#include "ui/viewcontroller.h"

#include "core/io/materiallibrary.h"
#include "ui/editing/document.h"
#include "ui/panels/presetbrowser.h"
#include "ui/panels/probepanel.h"
#include "ui/widgets/viewport.h"
#include "ui/windowlayout.h"

#include <QActionGroup>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QStatusBar>

#include <tuple>

namespace ui {

void ViewController::fillCompareMenu(QMenu *menu, Document *document)
{
    menu->clear();
    auto *group = new QActionGroup(menu);
    const auto add = [&](const core::Material &m, const QString &label) {
        QAction *a = menu->addAction(label);
        a->setCheckable(true);
        a->setChecked(m == m_viewport->compareMaterial());
        group->addAction(a);
        connect(a, &QAction::triggered, this, [this, m] {
            m_viewport->setCompareMaterial(m);
            if (m_viewport->viewLayout() != ViewLayout::Compare)
                m_viewport->setViewLayout(ViewLayout::Compare);  // choosing one means: show it
        });
    };
    menu->addSection(tr("Library"));
    for (const core::LibraryMaterial &entry : core::materialLibrary())
        add(entry.material, QString::fromStdString(entry.material.name));
    if (const PresetBrowser *presets = m_presets) {
        bool any = false;
        for (const PresetBrowser::Preset &p : presets->presets()) {
            if (p.kind != PresetBrowser::Kind::UserMaterial && p.kind != PresetBrowser::Kind::ModelMaterial)
                continue;
            if (!any)
                menu->addSection(tr("Your presets"));
            any = true;
            add(p.material, p.name);
        }
    }
    const core::Scene &scene = document->scene();
    bool anyObject = false;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        if (int(i) == document->selectedObject())
            continue;
        if (!anyObject)
            menu->addSection(tr("Materials in the scene"));
        anyObject = true;
        const core::Object &o = scene.objects[i];
        add(o.material,
            tr("%1 (on %2)").arg(QString::fromStdString(o.material.name), QString::fromStdString(o.name)));
    }
}

ViewController::ViewController(QMainWindow *window, QMenu *viewMenu, Document *document, Viewport *viewport) :
    QObject(window), m_viewport(viewport)
{
    viewMenu->addSeparator();
    // Layouts are exclusive but may all be off (the single view): checkable, toggled by hand.
    m_fourUp = viewMenu->addAction(tr("&Four-Up (combined, ambient, diffuse, specular)"));
    m_fourUp->setCheckable(true);
    m_fourUp->setShortcut(QKeySequence(tr("F4")));
    m_fourUp->setToolTip(
        tr("The lecture's four spheres: I = k_a I_a + k_d I (n·l) + k_s I (r·v)^α, one term per quadrant"));
    m_compare = viewMenu->addAction(tr("A/B &Compare (selected material | compare material)"));
    m_compare->setCheckable(true);
    m_compare->setShortcut(QKeySequence(tr("F6")));
    connect(m_fourUp, &QAction::toggled, this, [this](bool on) {
        if (on)
            m_viewport->setViewLayout(ViewLayout::FourUp);
        else if (m_viewport->viewLayout() == ViewLayout::FourUp)
            m_viewport->setViewLayout(ViewLayout::Single);
    });
    connect(m_compare, &QAction::toggled, this, [this](bool on) {
        if (on)
            m_viewport->setViewLayout(ViewLayout::Compare);
        else if (m_viewport->viewLayout() == ViewLayout::Compare)
            m_viewport->setViewLayout(ViewLayout::Single);
    });
    connect(m_viewport, &Viewport::viewLayoutChanged, this, [this](ViewLayout layout) {
        m_fourUp->setChecked(layout == ViewLayout::FourUp);
        m_compare->setChecked(layout == ViewLayout::Compare);
    });

    // Compare material: the library, the user's presets and the materials of the scene's
    // other objects, read again each time the menu opens (presets come and go).
    QMenu *materials = viewMenu->addMenu(tr("Compare &Material"));
    materials->setObjectName(QStringLiteral("compareMaterialMenu"));
    connect(materials, &QMenu::aboutToShow, this,
            [this, materials, document] { fillCompareMenu(materials, document); });
    fillCompareMenu(materials, document);

    // Term exposure: the ambient term of a lit scene is dim (k_a ⊙ I_a ≈ 0.02), so its view
    // reads as empty; ×N scales the term views (not the combined view) before clamping.
    QMenu *exposure = viewMenu->addMenu(tr("Term &Exposure"));
    exposure->setObjectName(QStringLiteral("termExposureMenu"));
    auto *exposures = new QActionGroup(exposure);
    m_exposureBox = new QComboBox(window);
    m_exposureBox->setObjectName(QStringLiteral("termExposureBox"));
    m_exposureBox->setToolTip(
        tr("Exposure of the term views (ambient, diffuse, specular; four-up too): "
           "the term is multiplied by it before clamping, so a dim term becomes visible"));
    for (const double e : kExposures) {
        const QString label = tr("×%1").arg(e, 0, 'g', 3);
        QAction *a = exposure->addAction(label);
        a->setCheckable(true);
        a->setChecked(e == 1.0);
        exposures->addAction(a);
        connect(a, &QAction::triggered, m_viewport, [this, e] { m_viewport->setTermExposure(e); });
        m_exposureBox->addItem(tr("term exposure %1").arg(label), e);
    }
    connect(m_exposureBox, &QComboBox::activated, this,
            [this](int i) { m_viewport->setTermExposure(m_exposureBox->itemData(i).toDouble()); });
    connect(m_viewport, &Viewport::termExposureChanged, this, [this, exposure](double e) {
        for (QAction *a : exposure->actions())
            a->setChecked(a->text() == tr("×%1").arg(e, 0, 'g', 3));
        const int i = m_exposureBox->findData(e);
        if (i >= 0)
            m_exposureBox->setCurrentIndex(i);
    });
    window->statusBar()->addPermanentWidget(m_exposureBox);
    // Shown only where it acts: a term view or the four-up view (V is shown as it is).
    const auto showExposure = [this] {
        m_exposureBox->setVisible(m_viewport->viewLayout() == ViewLayout::FourUp ||
                                  (m_viewport->viewLayout() == ViewLayout::Single &&
                                   m_viewport->termView() != core::TermView::Combined &&
                                   m_viewport->termView() != core::TermView::Visibility));
    };
    connect(m_viewport, &Viewport::viewLayoutChanged, this, showExposure);
    connect(m_viewport, &Viewport::termViewChanged, this, showExposure);
    showExposure();

    // The selected object's handles (ui/transformgizmo.h).
    QMenu *transform = viewMenu->addMenu(tr("&Transform Handles"));
    transform->setObjectName(QStringLiteral("transformMenu"));
    auto *modes = new QActionGroup(transform);
    const std::tuple<QString, QKeySequence, GizmoMode> modeItems[] = {
        {tr("&Move"), QKeySequence(Qt::Key_W), GizmoMode::Move},
        {tr("&Rotate"), QKeySequence(Qt::Key_E), GizmoMode::Rotate},
        {tr("&Scale"), QKeySequence(Qt::Key_R), GizmoMode::Scale}};
    for (const auto &[label, key, mode] : modeItems) {
        QAction *a = transform->addAction(label);
        a->setShortcut(key);
        a->setCheckable(true);
        a->setChecked(mode == m_viewport->gizmoMode());
        modes->addAction(a);
        connect(a, &QAction::triggered, m_viewport, [this, mode = mode] { m_viewport->setGizmoMode(mode); });
        connect(m_viewport, &Viewport::gizmoModeChanged, a,
                [a, mode = mode](GizmoMode m) { a->setChecked(m == mode); });
    }

    QAction *gizmos = viewMenu->addAction(tr("Show &Gizmos (lights, spot cones, handles, probe)"));
    gizmos->setObjectName(QStringLiteral("showGizmosAction"));
    gizmos->setCheckable(true);
    gizmos->setChecked(m_viewport->showGizmos());
    gizmos->setShortcut(QKeySequence(tr("Ctrl+Shift+G")));
    connect(gizmos, &QAction::toggled, m_viewport, &Viewport::setShowGizmos);
    connect(m_viewport, &Viewport::showGizmosChanged, gizmos, &QAction::setChecked);
    QAction *grid = viewMenu->addAction(tr("Ground G&rid"));
    grid->setObjectName(QStringLiteral("groundGridAction"));
    grid->setCheckable(true);
    grid->setChecked(m_viewport->showGrid());
    grid->setToolTip(tr("Lines on the floor, hidden behind the objects; never in exported images"));
    connect(grid, &QAction::toggled, m_viewport, &Viewport::setShowGrid);
    connect(m_viewport, &Viewport::showGridChanged, grid, &QAction::setChecked);

    viewMenu->addSeparator();
    m_probeTool = viewMenu->addAction(tr("&Probe Tool (click a surface; Ctrl+click works always)"));
    m_probeTool->setCheckable(true);
    m_probeTool->setShortcut(QKeySequence(tr("Ctrl+Shift+P")));
    connect(m_probeTool, &QAction::toggled, m_viewport, &Viewport::setProbeTool);
    connect(m_viewport, &Viewport::probeToolChanged, m_probeTool, &QAction::setChecked);
    viewMenu->addAction(tr("C&lear Probe"), m_viewport, &Viewport::clearProbe);

    // The dock is made at the first probe (or when asked for), so the window's first layout
    // (viewport 800x600) is the one without it.
    auto ensureDock = [this, window, document]() -> QDockWidget * {
        if (m_probeDock)
            return m_probeDock;
        m_probePanel = new ProbePanel(document, m_viewport, window);
        m_probeDock = new QDockWidget(tr("Probe"), window);
        m_probeDock->setObjectName(QStringLiteral("probeDock"));
        m_probeDock->setWidget(m_probePanel);
        window->addDockWidget(Qt::RightDockWidgetArea, m_probeDock);
        WindowLayout::makeScrolling(m_probeDock);
        // A tab beside Lights (ui/windowlayout.h), raised once: made at the first probe.
        if (QDockWidget *lights = m_lightsDock) {
            window->tabifyDockWidget(lights, m_probeDock);
            m_probeDock->raise();
        }
        m_probeDockIsNew = true;
        return m_probeDock;
    };
    viewMenu->addAction(tr("Show Probe &Dock"), this, [ensureDock] {
        QDockWidget *dock = ensureDock();
        dock->show();
        dock->raise();
    });
    connect(m_viewport, &Viewport::probeChanged, this, [this, ensureDock] {
        if (!m_viewport->probe().valid)
            return;
        // Shown at the first probe only: a user who closed it keeps it closed (View → Show
        // Probe Dock brings it back).
        QDockWidget *dock = ensureDock();
        if (m_probeDockIsNew && dock->isHidden())
            dock->show();
        m_probeDockIsNew = false;
    });

    // Rolling statistics next to the last frame's time (MainWindow's label).
    auto *stats = new QLabel(window);
    stats->setObjectName(QStringLiteral("frameStatsLabel"));
    stats->setToolTip(tr("Mean draw time over the last %1 frames (glFinish included), and the frame rate "
                         "the view really shows: the median interval between frames while it redraws "
                         "continuously (window composition and swap included). The view redraws only on a "
                         "change, so a still scene costs nothing.")
                          .arg(Viewport::kStatFrames));
    window->statusBar()->addWidget(stats);
    // At about 4 Hz (Viewport::statsChanged), not per frame: a label set per frame costs a frame's
    // share of composing the window again.
    connect(m_viewport, &Viewport::statsChanged, stats, [this, stats] {
        const double fps = m_viewport->framesPerSecond();
        stats->setText(
            fps > 0.0
                ? tr("mean %1 ms  ·  %2 fps").arg(m_viewport->meanFrameMs(), 0, 'f', 1).arg(fps, 0, 'f', 0)
                : tr("mean %1 ms").arg(m_viewport->meanFrameMs(), 0, 'f', 1));
    });
}

}  // namespace ui
