#pragma once
// The "Material" dock's content: edits the material of one object of the Document.
// ka, kd, ks each as a colour (QColorDialog) times a strength (slider + spin box), so
// k = colour · strength with strength = the largest channel; alpha (shininess) with a
// logarithmic slider over [0, 1e4] and a spin box that takes any value ≥ 0.
#include "core/model/scene.h"

#include <QWidget>

#include <array>

class QDoubleSpinBox;
class QPushButton;
class QSlider;

namespace ui {

class Document;

class MaterialPanel : public QWidget
{
    Q_OBJECT
public:
    explicit MaterialPanel(Document *document, QWidget *parent = nullptr);
    /// Which object the panel edits (the first one for now).
    void setObjectIndex(int index);

    /// Slider position (0..kAlphaSteps) ↔ alpha: alpha = (1e4 + 1)^(t / kAlphaSteps) − 1,
    /// so 0 ↦ 0, the top ↦ 1e4, and each step is the same ratio for alpha ≫ 1.
    static double alphaFromSlider(int position);
    static int sliderFromAlpha(double alpha);
    static constexpr int kAlphaSteps = 1000;
    static constexpr double kAlphaSliderMax = 1e4;

private:
    struct CoefficientRow
    {
        QPushButton *colorButton = nullptr;
        QSlider *slider = nullptr;
        QDoubleSpinBox *spin = nullptr;
        core::Color color{1.0, 1.0, 1.0};  // unit colour (largest channel 1)
    };
    void refresh();
    void applyCoefficient(int row, double strength);
    void chooseColor(int row);
    void applyAlpha(double alpha);
    core::Color coefficient(const core::Material &m, int row) const;
    void updateButton(int row);

    Document *m_document;
    int m_objectIndex = 0;
    std::array<CoefficientRow, 3> m_rows;  // ka, kd, ks
    QSlider *m_alphaSlider = nullptr;
    QDoubleSpinBox *m_alphaSpin = nullptr;
};

} // namespace ui
