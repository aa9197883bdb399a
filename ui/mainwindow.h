#pragma once
// The editor window: the viewport in the centre, a "Material" dock for the first object's
// material, File→Open / Export Image / Quit, View→term view, interpolation and reflection,
// and a status bar with the frame time and the GL_RENDERER string. Panels edit the Document;
// only the viewport talks to GL.
#include "core/model/image.h"
#include "ui/base/outcome.h"

#include <QMainWindow>

#include <optional>

class QLabel;
class QMenu;

namespace ui {

class Document;
class EquationPanel;
class FileController;
class MaterialPanel;
class Viewport;
class WindowLayout;
enum class ViewportHost;

class MainWindow : public QMainWindow
{
    Q_OBJECT
public:
    /// `host`: the viewport's surface (ui/widgets/viewport.h); default the saved preference
    /// (View → Native Viewport Window), which is the QOpenGLWidget unless changed.
    explicit MainWindow(QWidget *parent = nullptr, std::optional<ViewportHost> host = std::nullopt);

    Document *document() const { return m_document; }
    Viewport *viewport() const { return m_viewport; }
    FileController *fileController() const { return m_fileController; }
    WindowLayout *windowLayout() const { return m_layout; }
    EquationPanel *equationPanel() const { return m_equationPanel; }

    /// Reads a scene file (core::readSceneFile) into the document. On error the previous scene
    /// stays and the failure holds the one-line message.
    Outcome<> openScene(const QString &path);
    /// Writes an image atomically (QSaveFile + QImageWriter, format from the extension),
    /// 8-bit per CONTRACT §1: floor(255·v + 0.5), opaque (RGB) like phong-render's files.
    /// Forwards to ui::writeImageFile (exportdialog.h), the path File → Export Image uses.
    static Outcome<> writeImage(const core::Image &image, const QString &path);

private:
    QMenu *buildViewMenu();

    Document *m_document;
    Viewport *m_viewport;
    MaterialPanel *m_materialPanel;
    FileController *m_fileController = nullptr;
    WindowLayout *m_layout = nullptr;
    EquationPanel *m_equationPanel = nullptr;
    QLabel *m_frameLabel;
    QLabel *m_rendererLabel;
    QMenu *m_viewMenu = nullptr;
};

}  // namespace ui
