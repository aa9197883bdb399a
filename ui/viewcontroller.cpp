#include "ui/viewcontroller.h"

#include "core/io/materiallibrary.h"
#include "ui/editing/document.h"
#include "ui/panels/probepanel.h"
#include "ui/widgets/viewport.h"

#include <QActionGroup>
#include <QLabel>
#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>

namespace ui {

QMenu *ViewController::findViewMenu(QMainWindow *window)
{
    if (QMenu *byName = window->menuBar()->findChild<QMenu *>(QStringLiteral("viewMenu")))
        return byName;
    for (QAction *a : window->menuBar()->actions())
        if (a->menu() && QString(a->text()).remove(QLatin1Char('&')) == tr("View"))
            return a->menu();
    return nullptr;
}

ViewController::ViewController(QMainWindow *window, QMenu *viewMenu, Document *document, Viewport *viewport)
    : QObject(window), m_viewport(viewport)
{
    if (!viewMenu)
        viewMenu = window->menuBar()->addMenu(tr("&View"));
    viewMenu->addSeparator();
    // Layouts are exclusive but may all be off (the single view): checkable, toggled by hand.
    m_fourUp = viewMenu->addAction(tr("&Four-Up (combined, ambient, diffuse, specular)"));
    m_fourUp->setCheckable(true);
    m_fourUp->setShortcut(QKeySequence(tr("F4")));
    m_fourUp->setToolTip(tr("The lecture's four spheres: I = k_a I_a + k_d I (n·l) + k_s I (r·v)^α, one term per quadrant"));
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

    QMenu *materials = viewMenu->addMenu(tr("Compare &Material"));
    auto *group = new QActionGroup(materials);
    for (const core::LibraryMaterial &entry : core::materialLibrary()) {
        QAction *a = materials->addAction(QString::fromStdString(entry.material.name));
        a->setCheckable(true);
        a->setChecked(entry.material == m_viewport->compareMaterial());
        group->addAction(a);
        connect(a, &QAction::triggered, this, [this, m = entry.material] {
            m_viewport->setCompareMaterial(m);
            if (m_viewport->viewLayout() != ViewLayout::Compare)
                m_viewport->setViewLayout(ViewLayout::Compare);  // choosing one means: show it
        });
    }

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
        QDockWidget *dock = ensureDock();
        if (dock->isHidden())
            dock->show();
    });

    // Rolling statistics next to the last frame's time (MainWindow's label).
    auto *stats = new QLabel(window);
    stats->setObjectName(QStringLiteral("frameStatsLabel"));
    stats->setToolTip(tr("Mean frame time over the last %1 frames (glFinish included) and the frame rate it "
                         "allows. The view redraws only on a change, so a still scene costs nothing.")
                          .arg(Viewport::kStatFrames));
    window->statusBar()->addWidget(stats);
    connect(m_viewport, &Viewport::frameRendered, stats, [this, stats] {
        stats->setText(tr("mean %1 ms  ·  %2 fps").arg(m_viewport->meanFrameMs(), 0, 'f', 1)
                           .arg(m_viewport->framesPerSecond(), 0, 'f', 0));
    });
}

} // namespace ui
