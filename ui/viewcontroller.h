#pragma once
// The viewport's modes in the window: View-menu entries for the four-up and A/B compare
// layouts, the compare material (the built-in library), the probe tool and clearing the
// probe, and the "Probe" dock. Built by MainWindow after its View menu; owns nothing but
// its actions (children of the window). The Probe dock appears at the first probe.
#include <QObject>

class QAction;
class QComboBox;
class QDockWidget;
class QMainWindow;
class QMenu;

namespace ui {

class Document;
class PresetBrowser;
class ProbePanel;
class Viewport;

class ViewController : public QObject
{
    Q_OBJECT
public:
    /// Adds its entries to `viewMenu` (MainWindow's View menu) and the Probe dock to `window`.
    ViewController(QMainWindow *window, QMenu *viewMenu, Document *document, Viewport *viewport);

    QAction *fourUpAction() const { return m_fourUp; }
    QAction *compareAction() const { return m_compare; }
    QAction *probeToolAction() const { return m_probeTool; }
    /// The Probe dock's panel; null until the first probe (or View → Show Probe Dock).
    ProbePanel *probePanel() const { return m_probePanel; }

    /// The user's material presets, offered in View → Compare Material (set by MainWindow once
    /// the preset browser exists; until then the library and the scene's materials only).
    void setPresetBrowser(const PresetBrowser *presets) { m_presets = presets; }
    /// The Lights dock, which the Probe dock joins as a tab when it first appears.
    void setLightsDock(QDockWidget *lights) { m_lightsDock = lights; }
    /// The term exposures offered (View → Term Exposure, the status bar's box).
    static constexpr double kExposures[] = {1.0, 2.0, 4.0, 8.0, 16.0, 32.0};
    QComboBox *exposureBox() const { return m_exposureBox; }

private:
    void fillCompareMenu(QMenu *menu, Document *document);

    Viewport *m_viewport;
    const PresetBrowser *m_presets = nullptr;
    QDockWidget *m_lightsDock = nullptr;
    QAction *m_fourUp;
    QAction *m_compare;
    QAction *m_probeTool;
    ProbePanel *m_probePanel = nullptr;
    QComboBox *m_exposureBox = nullptr;
    QDockWidget *m_probeDock = nullptr;
    bool m_probeDockIsNew = false;
};

}  // namespace ui
