#pragma once
// Labels in the picture of the viewport: which term each four-up quadrant shows (with the
// term exposure when it is not ×1), which material each half of the A/B compare view wears,
// the term of a single term view, and a marker at the edge for each light whose gizmo is
// out of view, pointing at it ("↗ key"). Child QLabels over the GL widget (composited by Qt),
// so they never reach an exported image and need no GL state. The Viewport calls refresh()
// whenever the layout, term view, exposure, compare material, scene or size changes.
#include <QObject>

#include <vector>

class QLabel;

namespace ui {

class Document;
class Viewport;

class ViewLabels : public QObject
{
    Q_OBJECT
public:
    ViewLabels(Viewport *viewport, Document *document);
    void refresh();
    /// The view labels shown now (terms, materials), top-left first (for tests).
    std::vector<QLabel *> visibleLabels() const;
    /// The markers of lights whose gizmo is out of view (none while the gizmos are hidden).
    std::vector<QLabel *> lightMarkers() const;
    /// What a click on a light's marker does: selects light `light` and moves the camera back
    /// along its view direction until the light's gizmo and the objects (but the floor) fit.
    void bringLightIntoView(int light);

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    QLabel *label(size_t i);

    Viewport *m_viewport;
    Document *m_document;
    std::vector<QLabel *> m_labels;
};

}  // namespace ui
