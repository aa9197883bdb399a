#pragma once
// The "Objects" dock: the scene's objects as a list that is the Document's object selection
// (the Material dock edits the selected one), add sphere/plane/cube, remove, rename by
// double-click; for the selected object: sphere segments (4–1024, core::kMaxSphereSegments; N longitudes, N/2
// latitudes) and the transform M = T · Rz · Ry · Rx · S (CONTRACT §2).
#include <QWidget>

#include <array>
#include <functional>

class QAction;
class QCheckBox;
class QGroupBox;
class QListWidget;
class QListWidgetItem;
class QPushButton;

namespace core {
struct Object;
}

namespace ui {

class Document;
class NumberSlider;

class ObjectsPanel : public QWidget
{
    Q_OBJECT
public:
    explicit ObjectsPanel(Document *document, QWidget *parent = nullptr);

    // The controls, for tests.
    QListWidget *list() const { return m_list; }
    /// Add actions: 0 sphere, 1 plane, 2 cube.
    QAction *addAction(int kind) const { return m_addActions[size_t(kind)]; }
    QPushButton *removeButton() const { return m_remove; }
    NumberSlider *segmentsControl() const { return m_segments; }
    NumberSlider *translateControl(int axis) const { return m_translate[size_t(axis)]; }
    NumberSlider *rotateControl(int axis) const { return m_rotate[size_t(axis)]; }
    NumberSlider *scaleControl(int axis) const { return m_scale[size_t(axis)]; }
    /// CONTRACT §4 castsShadows: the object hides shadowed lights from other points.
    QCheckBox *castsShadowsControl() const { return m_castsShadows; }

private:
    void refresh();
    void connectNumber(NumberSlider *control, const QString &controlKey,
                       std::function<void(core::Object &, double)> apply);
    QString mergeKey(const QString &control) const;

    Document *m_document;
    bool m_refreshing = false;
    QListWidget *m_list;
    std::array<QAction *, 3> m_addActions {};
    QPushButton *m_remove;
    QWidget *m_details;
    QWidget *m_segmentsRow;
    NumberSlider *m_segments;
    QCheckBox *m_castsShadows = nullptr;
    std::array<NumberSlider *, 3> m_translate {};
    std::array<NumberSlider *, 3> m_rotate {};
    std::array<NumberSlider *, 3> m_scale {};
};

}  // namespace ui
