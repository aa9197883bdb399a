#include "ui/windowlayout.h"

#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QEvent>
#include <QGuiApplication>
#include <QLayout>
#include <QMainWindow>
#include <QMenu>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QTimer>

#include <algorithm>
#include <cmath>

namespace ui {

namespace {

/// Every dock's scroll area (makeScrolling; EditorPanels' docks too): it asks for little
/// height, because the docks share the window's height with the viewport, whose size at the
/// window's size hint (800x600, phong-render's default: --screenshot, mainwindow_test) must
/// not grow because a panel is long, and no panel may push the window past the screen. Long
/// panels scroll instead, vertically only: a dock is never narrower than its panel's minimum
/// width, so nothing is cut off at the side and no panel scrolls sideways (the panels keep
/// that minimum small: combos shrink and give their full text in the tooltip).
class DockScrollArea : public QScrollArea
{
public:
    explicit DockScrollArea(QWidget *parent) : QScrollArea(parent)
    {
        setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    }
    QSize sizeHint() const override
    {
        const QSize content = widget() ? widget()->sizeHint() : QSize(200, 150);
        return {content.width() + verticalScrollBar()->sizeHint().width(),
                std::min(content.height(), WindowLayout::kDockHintHeight)};
    }
    QSize minimumSizeHint() const override
    {
        const QSize content = widget() ? widget()->minimumSizeHint() : QSize(100, 60);
        return {content.width() + verticalScrollBar()->sizeHint().width(), 60};
    }
};

QDockWidget *dock(QMainWindow *window, const char *name)
{
    return window->findChild<QDockWidget *>(QLatin1String(name));
}

}  // namespace

QRect WindowLayout::defaultGeometry(const QRect &available)
{
    const int w = std::min(available.width(), int(std::lround(available.width() * 0.92)));
    const int h = std::min(available.height(), int(std::lround(available.height() * 0.92)));
    QRect r(0, 0, w, h);
    r.moveCenter(available.center());
    return r;
}

void WindowLayout::fitWidth(QWidget *content)
{
    // A combo box's closed width follows a short text, not its longest item; the full text of
    // the current item leads its tooltip (the open list shows every item in full).
    for (QComboBox *combo : content->findChildren<QComboBox *>()) {
        if (combo->property("fitWidth").toBool())
            continue;
        combo->setProperty("fitWidth", true);
        combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        combo->setMinimumContentsLength(kComboMinimumCharacters);
        // An explicit minimum: layouts use it instead of the minimum size hint, which Qt 6.4
        // caches from the longest item until the combo is next polished.
        combo->setMinimumWidth(combo->fontMetrics().horizontalAdvance(QLatin1Char('x')) *
                                   kComboMinimumCharacters +
                               kComboFrameWidth);
        combo->setProperty("baseToolTip", combo->toolTip());
        const auto tip = [combo] {
            const QString base = combo->property("baseToolTip").toString();
            combo->setToolTip(base.isEmpty() ? combo->currentText()
                                             : combo->currentText() + QStringLiteral("\n\n") + base);
        };
        tip();
        QObject::connect(combo, &QComboBox::currentTextChanged, combo, tip);
    }
    // The panel's layouts and their items cached minimum widths with the wide combos.
    for (QWidget *w : content->findChildren<QWidget *>())
        w->updateGeometry();
    for (QLayout *layout : content->findChildren<QLayout *>())
        layout->invalidate();
}

void WindowLayout::makeScrolling(QDockWidget *dock)
{
    if (!dock || !dock->widget())
        return;
    if (auto *scroll = qobject_cast<QScrollArea *>(dock->widget())) {
        if (scroll->widget())
            fitWidth(scroll->widget());
        return;
    }
    QWidget *content = dock->widget();
    fitWidth(content);
    auto *scroll = new DockScrollArea(dock);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setWidget(content);  // reparents content
    dock->setWidget(scroll);
}

WindowLayout::WindowLayout(QMainWindow *window, QMenu *viewMenu) : QObject(window), m_window(window)
{
    arrangeDocks();
    m_reset = new QAction(tr("Reset &Layout"), this);
    m_reset->setObjectName(QStringLiteral("resetLayoutAction"));
    m_reset->setToolTip(tr(
        "Put every panel back where it was when the editor first opened, and fit the window to the screen"));
    connect(m_reset, &QAction::triggered, this, &WindowLayout::resetLayout);
    viewMenu->addSeparator();
    viewMenu->addAction(m_reset);
    m_defaultState = window->saveState();
}

void WindowLayout::firstShowWithoutSavedLayout()
{
    // A window given a size before it was shown (resize(): tests, --screenshot) keeps it.
    if (m_fitOnFirstShow && !m_window->testAttribute(Qt::WA_Resized))
        applyDefaultGeometry();
}

void WindowLayout::arrangeDocks()
{
    for (QDockWidget *d : m_window->findChildren<QDockWidget *>())
        if (d->objectName() != QLatin1String("globalDock"))  // a picture: it stretches, never scrolls
            makeScrolling(d);
    QDockWidget *material = dock(m_window, "materialDock");
    QDockWidget *lights = dock(m_window, "lightsDock");
    if (material && lights) {
        m_window->addDockWidget(Qt::RightDockWidgetArea, material);
        m_window->splitDockWidget(material, lights, Qt::Vertical);
    }
    if (QDockWidget *presets = dock(m_window, "presetDock"); presets && material)
        m_window->tabifyDockWidget(material, presets);
    for (const char *name : {"probeDock", "equationDock", "accuracyDock"})
        if (QDockWidget *d = dock(m_window, name); d && lights)
            m_window->tabifyDockWidget(lights, d);
    if (material)
        material->raise();
    if (lights)
        lights->raise();
    if (QDockWidget *objects = dock(m_window, "objectsDock"))
        objects->raise();
}

void WindowLayout::sizeDocks()
{
    const int w = m_window->width();
    QList<QDockWidget *> columns, rows;
    QList<int> widths;
    if (QDockWidget *objects = dock(m_window, "objectsDock"); objects && !objects->isFloating()) {
        columns << objects;
        widths << int(w * kLeftShare);
    }
    QDockWidget *material = dock(m_window, "materialDock");
    QDockWidget *lights = dock(m_window, "lightsDock");
    if (material && !material->isFloating()) {
        columns << material;
        widths << int(w * kRightShare);
    }
    if (!columns.isEmpty())
        m_window->resizeDocks(columns, widths, Qt::Horizontal);
    if (material && lights) {
        // Material as tall as its panel (at most 55 %), so it is not half empty on a tall
        // screen; Lights and its tabs take the rest.
        const int h = m_window->centralWidget() ? m_window->centralWidget()->height() : m_window->height();
        int wanted = h * 55 / 100;
        if (auto *scroll = qobject_cast<QScrollArea *>(material->widget()); scroll && scroll->widget())
            wanted = std::min(wanted, scroll->widget()->sizeHint().height() + 40);  // + title and tabs
        m_window->resizeDocks({material, lights}, {wanted, h - wanted}, Qt::Vertical);
    }
}

void WindowLayout::applyDefaultGeometry()
{
    QScreen *screen = m_window->screen() ? m_window->screen() : QGuiApplication::primaryScreen();
    if (screen)
        m_window->setGeometry(defaultGeometry(screen->availableGeometry()));
    sizeDocks();
    // The dock layout takes its new size on the next layout pass: size the columns again then.
    QTimer::singleShot(0, this, &WindowLayout::sizeDocks);
}

void WindowLayout::resetLayout()
{
    if (m_window->isMaximized() || m_window->isFullScreen())
        m_window->showNormal();
    m_window->restoreState(m_defaultState);
    arrangeDocks();  // docks made after the default was recorded (Probe) join their column
    applyDefaultGeometry();
}

}  // namespace ui
