#pragma once
// The "Scene" dock: reflection model (Phong r·v / Blinn-Phong n·h) and interpolation (flat,
// Gouraud, Phong) — scene data, undoable; the term view (combined / ambient / diffuse /
// specular) — a view option of the viewport, not saved and not undone; output encoding;
// background colour; illumination (CONTRACT §5: the local or global model, bounces B and
// the environment's radiance, as a swatch and an r, g, b float field); the camera's eye,
// target, up and field of view, the six axis views,
// frame all and reset.
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <QWidget>

#include <array>
#include <vector>

class QComboBox;
class QPushButton;

namespace ui {

class ColorButton;
class ColorField;
class Document;
class NumberSlider;
class NumberSpinBox;
class Viewport;

class ScenePanel : public QWidget
{
    Q_OBJECT
public:
    /// `viewport` may be null (no term view control then).
    ScenePanel(Document *document, Viewport *viewport, QWidget *parent = nullptr);

    /// The camera that keeps `camera`'s view direction, up and field of view and looks at the
    /// centre of the objects' world bounding box from the distance r / sin(fovY / 2) · 1.05
    /// (r = half its diagonal), so the bounding sphere fits the view vertically. Builtins are
    /// [−1, 1]³ (the plane flat), File objects their mesh positions; no objects: unchanged.
    static core::Camera frameAll(const core::Scene &scene, const core::MeshList &meshes);

    // The controls, for tests.
    QComboBox *reflectionControl() const { return m_reflection; }
    QComboBox *interpolationControl() const { return m_interpolation; }
    QComboBox *termViewControl() const { return m_termView; }
    QComboBox *encodingControl() const { return m_encoding; }
    ColorButton *backgroundControl() const { return m_background; }
    NumberSlider *fovControl() const { return m_fov; }
    QComboBox *illuminationModelControl() const { return m_model; }
    NumberSlider *bouncesControl() const { return m_bounces; }
    ColorButton *environmentControl() const { return m_environment; }
    ColorField *environmentFieldControl() const { return m_environmentField; }
    QPushButton *frameAllButton() const { return m_frameAll; }
    QPushButton *resetCameraButton() const { return m_resetCamera; }
    /// The camera's vectors: row 0 eye, 1 target, 2 up; column x, y, z.
    NumberSpinBox *cameraField(int row, int axis) const { return m_cameraFields[size_t(row)][size_t(axis)]; }

    /// Document edits for the View menu's Frame All / Reset Camera actions.
    void frameAllObjects();
    void resetCamera();
    /// The View menu's axis views (core::axisView), one undo step each.
    void showAxisView(int view);

protected:
    void showEvent(QShowEvent *event) override;

private:
    void refresh();
    void syncTermView();

    Document *m_document;
    Viewport *m_viewport;
    QComboBox *m_reflection;
    QComboBox *m_interpolation;
    QComboBox *m_termView = nullptr;
    QComboBox *m_encoding;
    ColorButton *m_background;
    NumberSlider *m_fov;
    QComboBox *m_model;
    NumberSlider *m_bounces;
    ColorButton *m_environment;
    ColorField *m_environmentField;
    QPushButton *m_frameAll;
    QPushButton *m_resetCamera;
    std::array<std::array<NumberSpinBox *, 3>, 3> m_cameraFields {};
};

}  // namespace ui
