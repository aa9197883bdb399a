#pragma once
// The "Lights" dock: the scene's lights as a list (add ambient/point/directional/spot, remove,
// duplicate, enable by the check box, rename by double-click) and the selected light's
// controls: type, intensity as colour × strength, position (point, spot), direction
// (directional, spot), cutoff and exponent (spot), attenuation a, b, c with a plot of
// 1/(a + b·d + c·d²) (point, spot). Controls a type does not use are hidden. Every edit goes
// through the Document (one undo step per slider drag); the selection is the Document's.
#include "core/model/lighttypes.h"
#include "core/model/scene.h"

#include <QWidget>

#include <array>
#include <functional>

class QAction;
class QCheckBox;
class QComboBox;
class QGroupBox;
class QPushButton;
class QToolButton;
class QTreeWidget;
class QTreeWidgetItem;

namespace ui {

class AttenuationPlot;
class ColorButton;
class ColorField;
class Document;
class NumberSlider;

class LightsPanel : public QWidget
{
    Q_OBJECT
public:
    /// The most rows the light list shows before it scrolls (it shows at least 3).
    static constexpr int kMaxShownLights = 8;

    explicit LightsPanel(Document *document, QWidget *parent = nullptr);

    // The controls, for tests.
    QTreeWidget *list() const { return m_list; }
    /// The "add" action of the Add menu for `type`.
    QAction *addAction(core::LightType type) const { return m_addActions[size_t(type)]; }
    QPushButton *removeButton() const { return m_remove; }
    QPushButton *duplicateButton() const { return m_duplicate; }
    QComboBox *typeControl() const { return m_type; }
    NumberSlider *intensityControl() const { return m_intensity; }
    ColorButton *intensityColorControl() const { return m_intensityColor; }
    ColorField *intensityFieldControl() const { return m_intensityField; }
    NumberSlider *positionControl(int axis) const { return m_position[size_t(axis)]; }
    NumberSlider *directionControl(int axis) const { return m_direction[size_t(axis)]; }
    NumberSlider *cutoffControl() const { return m_cutoff; }
    NumberSlider *exponentControl() const { return m_exponent; }
    /// 0: a (constant), 1: b (linear), 2: c (quadratic).
    NumberSlider *attenuationControl(int term) const { return m_attenuation[size_t(term)]; }
    AttenuationPlot *attenuationPlot() const { return m_plot; }
    QGroupBox *positionGroup() const { return m_positionGroup; }
    QGroupBox *directionGroup() const { return m_directionGroup; }
    QComboBox *aimAtControl() const { return m_aimAt; }
    QGroupBox *spotGroup() const { return m_spotGroup; }
    QGroupBox *attenuationGroup() const { return m_attenuationGroup; }
    /// CONTRACT §4: shadows on/off, the sphere light's radius R, the sun's angular diameter θ
    /// (both on logarithmic sliders; the light-type table says which a type uses).
    QGroupBox *shadowGroup() const { return m_shadowGroup; }
    QCheckBox *shadowsControl() const { return m_shadows; }
    NumberSlider *radiusControl() const { return m_radius; }
    NumberSlider *angularDiameterControl() const { return m_angularDiameter; }
    /// The logarithmic slider of a size: position 0 is 0, positions 1…steps run from `lo` to
    /// `hi` geometrically.
    static double logSliderValue(int position, int steps, double lo, double hi);
    static int logSliderPosition(double value, int steps, double lo, double hi);

    /// Which groups a light type shows: position (point, spot), direction (directional,
    /// spot), spot cone (spot), attenuation (point, spot).
    static bool usesPosition(core::LightType t);
    static bool usesDirection(core::LightType t);
    static bool usesCone(core::LightType t);
    static bool usesAttenuation(core::LightType t);

private:
    void refreshList();
    void refreshDetails();
    /// The "aim at" row: shown for spots, listing the named objects and the point.
    void refreshAimAt(const core::Light &l);
    void onItemChanged(QTreeWidgetItem *item, int column);
    /// Applies `edit` to a copy of the selected light and sends it with merge key
    /// "light:<i>:<control>"; a rejected value (CONTRACT §2) puts the controls back.
    template<typename Edit>
    void editLight(const char *control, Edit edit, bool keepRejected = false);
    void connectNumber(NumberSlider *control, const QString &controlKey,
                       std::function<void(core::Light &, double)> apply);
    QString mergeKey(const QString &control) const;

    Document *m_document;
    bool m_refreshing = false;
    QTreeWidget *m_list;
    std::array<QAction *, core::kLightTypeCount> m_addActions {};
    QToolButton *m_add;
    QPushButton *m_remove;
    QPushButton *m_duplicate;
    QWidget *m_details;
    QComboBox *m_type;
    ColorButton *m_intensityColor;
    ColorField *m_intensityField = nullptr;
    NumberSlider *m_intensity;
    core::Color m_unitIntensity {1.0, 1.0, 1.0};
    QGroupBox *m_positionGroup;
    std::array<NumberSlider *, 3> m_position {};
    QGroupBox *m_directionGroup;
    QComboBox *m_aimAt;  ///< a spot's lookAt (kAimFree, kAimPoint or an object index)
    static constexpr int kAimFree = -1;
    static constexpr int kAimPoint = -2;
    std::array<NumberSlider *, 3> m_direction {};
    QGroupBox *m_spotGroup;
    NumberSlider *m_cutoff;
    NumberSlider *m_exponent;
    QGroupBox *m_attenuationGroup;
    std::array<NumberSlider *, 3> m_attenuation {};
    AttenuationPlot *m_plot;
    QGroupBox *m_shadowGroup = nullptr;
    QCheckBox *m_shadows = nullptr;
    QWidget *m_radiusRow = nullptr;
    QWidget *m_angularRow = nullptr;
    NumberSlider *m_radius = nullptr;
    NumberSlider *m_angularDiameter = nullptr;
};

}  // namespace ui
