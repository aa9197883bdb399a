#pragma once
// The window's first layout, as a new user meets it, and its way back ("Reset Layout"):
// - the default window geometry fits the screen's available area (QScreen::availableGeometry),
//   centred, at 1366×768 and up (defaultGeometry);
// - the docks get fixed shares of that width (left column ~18 %, right ~27 %), so the viewport
//   keeps at least half of it; the right column stacks Material | Presets over Lights | Probe |
//   Equation | Accuracy as tabs;
// - every dock's content scrolls (ScrollingDock), so no panel, however long, makes the window
//   taller than the screen;
// - the user's layout is remembered by EditorPanels (QSettings); View → Reset Layout restores
//   this one (dock placement, sizes, window geometry) and forgets nothing else.
#include <QByteArray>
#include <QObject>
#include <QRect>

class QAction;
class QDockWidget;
class QMainWindow;
class QMenu;
class QWidget;

namespace ui {

class WindowLayout : public QObject
{
    Q_OBJECT
public:
    /// Arranges the docks `window` has now (call once they all exist) and adds Reset Layout to
    /// `viewMenu`. Records that arrangement as the default.
    WindowLayout(QMainWindow *window, QMenu *viewMenu);

    /// The default window rectangle within `available`: ~92 % of it (at most all of it),
    /// centred. Never larger than `available`.
    static QRect defaultGeometry(const QRect &available);
    /// Fraction of the window width the side columns start with (left, right).
    static constexpr double kLeftShare = 0.2;
    static constexpr double kRightShare = 0.27;

    /// Puts a dock's content into a scroll area that asks for little height, once (a no-op for
    /// a dock whose widget already scrolls). Long panels scroll instead of growing the window.
    /// Every dock of the window scrolls this way (EditorPanels' docks too).
    static void makeScrolling(QDockWidget *dock);
    /// Lets a panel be narrow: its combo boxes show kComboMinimumCharacters when closed, the
    /// current item in full in the tooltip (makeScrolling calls it).
    static void fitWidth(QWidget *content);
    static constexpr int kComboMinimumCharacters = 10;
    static constexpr int kComboFrameWidth = 40;  ///< the drop-down arrow and frame, in pixels
    /// The most height such a scroll area asks for: the right column holds two docks (Material
    /// over Lights and its tabs) with their titles and tab bars, and at the window's size hint
    /// it must stay below the viewport's 600 (phong-render's default 800x600).
    static constexpr int kDockHintHeight = 160;

    /// Window geometry for its current screen (defaultGeometry) and the default dock
    /// arrangement and sizes. What View → Reset Layout does.
    void resetLayout();
    /// Geometry and dock sizes only (for a window shown for the first time, no saved layout).
    void applyDefaultGeometry();
    QAction *resetAction() const { return m_reset; }
    /// On (the default): the first show with no saved layout fits the window to its screen
    /// (EditorPanels calls firstShowWithoutSavedLayout), unless the window was resize()d
    /// before it was shown. Off: the window keeps the size it
    /// was given (`phong-editor --screenshot`: the viewport's 800×600 size hint, as
    /// phong-render's).
    void setFitOnFirstShow(bool on) { m_fitOnFirstShow = on; }
    void firstShowWithoutSavedLayout();

private:
    void arrangeDocks();
    void sizeDocks();

    QMainWindow *m_window;
    QAction *m_reset = nullptr;
    QByteArray m_defaultState;
    bool m_fitOnFirstShow = true;
};

}  // namespace ui
