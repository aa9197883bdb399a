#pragma once
// The "Material" dock's content: edits the material of the Document's selected object.
// ka, kd, ks and km (CONTRACT §5's mirror, used by the global model) each as a colour
// (QColorDialog) times a strength (slider + spin box) and an r, g, b float field, so
// k = colour · strength with strength = the largest channel; alpha (shininess) on a
// logarithmic slider over [0, 1e4] with marks for plastic (5–10) and metal (100–200), and a
// spin box that takes any value ≥ 0; the material's name. Each slider drag is one undo step.
#include "core/model/scene.h"

#include <QWidget>

#include <array>

class QLabel;
class QLineEdit;

namespace ui {

class ColorButton;
class ColorField;
class Document;
class NumberSlider;

class MaterialPanel : public QWidget
{
    Q_OBJECT
public:
    explicit MaterialPanel(Document *document, QWidget *parent = nullptr);
    /// Which object the panel edits; it follows Document::selectedObject() on its own.
    void setObjectIndex(int index);
    int objectIndex() const { return m_objectIndex; }

    /// Slider position (0..kAlphaSteps) ↔ alpha: alpha = (1e4 + 1)^(t / kAlphaSteps) − 1,
    /// so 0 ↦ 0, the top ↦ 1e4, and each step is the same ratio for alpha ≫ 1.
    static double alphaFromSlider(int position);
    static int sliderFromAlpha(double alpha);
    static constexpr int kAlphaSteps = 1000;
    static constexpr double kAlphaSliderMax = 1e4;

    /// The coefficient rows: 0 ka, 1 kd, 2 ks, 3 km.
    static constexpr int kCoefficientRows = 4;
    /// The controls, for tests and for other panels' layouts: row 0 ka, 1 kd, 2 ks, 3 km.
    NumberSlider *strengthControl(int row) const { return m_rows[size_t(row)].strength; }
    ColorButton *colorControl(int row) const { return m_rows[size_t(row)].colorButton; }
    ColorField *colorFieldControl(int row) const { return m_rows[size_t(row)].field; }
    NumberSlider *alphaControl() const { return m_alpha; }
    QLineEdit *nameControl() const { return m_name; }

private:
    struct CoefficientRow
    {
        ColorButton *colorButton = nullptr;
        ColorField *field = nullptr;
        NumberSlider *strength = nullptr;
        core::Color color {1.0, 1.0, 1.0};  // unit colour (largest channel 1)
    };
    void refresh();
    void applyCoefficient(int row, double strength);
    void applyAlpha(double alpha);
    void applyName();
    QString mergeKey(const char *control) const;

    Document *m_document;
    int m_objectIndex = 0;
    QLabel *m_objectLabel = nullptr;
    QLineEdit *m_name = nullptr;
    std::array<CoefficientRow, kCoefficientRows> m_rows;  // ka, kd, ks, km
    NumberSlider *m_alpha = nullptr;
};

}  // namespace ui
