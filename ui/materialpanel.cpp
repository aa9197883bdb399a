#include "ui/materialpanel.h"

#include "ui/document.h"

#include <QColorDialog>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ui {

namespace {

constexpr int kStrengthSteps = 1000;  // slider covers strength [0, 1]; the spin box goes beyond
const char *const kRowNames[3] = {"ka (ambient)", "kd (diffuse)", "ks (specular)"};

double maxChannel(const core::Color &c)
{
    return std::max({c.r, c.g, c.b});
}

QColor toQColor(const core::Color &c)
{
    return QColor::fromRgbF(float(std::clamp(c.r, 0.0, 1.0)), float(std::clamp(c.g, 0.0, 1.0)),
                            float(std::clamp(c.b, 0.0, 1.0)));
}

} // namespace

double MaterialPanel::alphaFromSlider(int position)
{
    const double t = double(std::clamp(position, 0, kAlphaSteps)) / kAlphaSteps;
    return std::pow(kAlphaSliderMax + 1.0, t) - 1.0;
}

int MaterialPanel::sliderFromAlpha(double alpha)
{
    const double t = std::log(std::max(alpha, 0.0) + 1.0) / std::log(kAlphaSliderMax + 1.0);
    return std::clamp(int(std::lround(t * kAlphaSteps)), 0, kAlphaSteps);
}

MaterialPanel::MaterialPanel(Document *document, QWidget *parent) : QWidget(parent), m_document(document)
{
    auto *grid = new QGridLayout(this);
    for (int row = 0; row < 3; ++row) {
        CoefficientRow &r = m_rows[size_t(row)];
        r.colorButton = new QPushButton(this);
        r.colorButton->setToolTip(tr("Colour of %1").arg(QLatin1String(kRowNames[row])));
        r.colorButton->setFixedWidth(40);
        r.slider = new QSlider(Qt::Horizontal, this);
        r.slider->setRange(0, kStrengthSteps);
        r.spin = new QDoubleSpinBox(this);
        r.spin->setRange(0.0, 1e6);
        r.spin->setDecimals(3);
        r.spin->setSingleStep(0.01);
        r.spin->setMaximumWidth(110);  // the size hint would fit the text of the maximum
        grid->addWidget(new QLabel(QLatin1String(kRowNames[row]), this), row, 0);
        grid->addWidget(r.colorButton, row, 1);
        grid->addWidget(r.slider, row, 2);
        grid->addWidget(r.spin, row, 3);
        connect(r.colorButton, &QPushButton::clicked, this, [this, row] { chooseColor(row); });
        connect(r.slider, &QSlider::valueChanged, this,
                [this, row](int v) { applyCoefficient(row, double(v) / kStrengthSteps); });
        connect(r.spin, &QDoubleSpinBox::valueChanged, this, [this, row](double v) { applyCoefficient(row, v); });
    }
    m_alphaSlider = new QSlider(Qt::Horizontal, this);
    m_alphaSlider->setRange(0, kAlphaSteps);
    m_alphaSpin = new QDoubleSpinBox(this);
    m_alphaSpin->setRange(0.0, std::numeric_limits<double>::max());
    m_alphaSpin->setDecimals(3);
    m_alphaSpin->setMaximumWidth(110);
    m_alphaSpin->setToolTip(tr("Shininess alpha: 5–10 plastic, 100–200 metal"));
    grid->addWidget(new QLabel(tr("alpha (shininess)"), this), 3, 0);
    grid->addWidget(m_alphaSlider, 3, 2);
    grid->addWidget(m_alphaSpin, 3, 3);
    grid->setRowStretch(4, 1);
    connect(m_alphaSlider, &QSlider::valueChanged, this, [this](int v) { applyAlpha(alphaFromSlider(v)); });
    connect(m_alphaSpin, &QDoubleSpinBox::valueChanged, this, [this](double v) { applyAlpha(v); });
    connect(m_document, &Document::changed, this, &MaterialPanel::refresh);
    refresh();
}

void MaterialPanel::setObjectIndex(int index)
{
    m_objectIndex = index;
    refresh();
}

core::Color MaterialPanel::coefficient(const core::Material &m, int row) const
{
    return row == 0 ? m.ka : row == 1 ? m.kd : m.ks;
}

void MaterialPanel::updateButton(int row)
{
    CoefficientRow &r = m_rows[size_t(row)];
    r.colorButton->setStyleSheet(QStringLiteral("background-color: %1").arg(toQColor(r.color).name()));
}

void MaterialPanel::refresh()
{
    const auto &objects = m_document->scene().objects;
    const bool valid = m_objectIndex >= 0 && size_t(m_objectIndex) < objects.size();
    setEnabled(valid);
    if (!valid)
        return;
    const core::Material &m = objects[size_t(m_objectIndex)].material;
    for (int row = 0; row < 3; ++row) {
        CoefficientRow &r = m_rows[size_t(row)];
        const core::Color k = coefficient(m, row);
        const double strength = maxChannel(k);
        if (strength > 0.0)
            r.color = k / strength;  // a zero coefficient keeps the last colour
        const QSignalBlocker b1(r.slider), b2(r.spin);
        r.slider->setValue(int(std::lround(std::min(strength, 1.0) * kStrengthSteps)));
        r.spin->setValue(strength);
        updateButton(row);
    }
    const QSignalBlocker b1(m_alphaSlider), b2(m_alphaSpin);
    m_alphaSlider->setValue(sliderFromAlpha(m.shininess));
    m_alphaSpin->setValue(m.shininess);
}

void MaterialPanel::applyCoefficient(int row, double strength)
{
    const auto &objects = m_document->scene().objects;
    if (m_objectIndex < 0 || size_t(m_objectIndex) >= objects.size())
        return;
    core::Material m = objects[size_t(m_objectIndex)].material;
    const core::Color k = m_rows[size_t(row)].color * std::max(strength, 0.0);
    (row == 0 ? m.ka : row == 1 ? m.kd : m.ks) = k;
    m_document->setMaterial(m_objectIndex, m);
}

void MaterialPanel::chooseColor(int row)
{
    CoefficientRow &r = m_rows[size_t(row)];
    const QColor chosen = QColorDialog::getColor(toQColor(r.color), this, tr("Colour of %1").arg(QLatin1String(kRowNames[row])));
    if (!chosen.isValid())
        return;
    const core::Color c(chosen.redF(), chosen.greenF(), chosen.blueF());
    const double top = maxChannel(c);
    if (!(top > 0.0))
        return;  // black carries no hue: use strength 0 instead
    r.color = c / top;
    updateButton(row);
    applyCoefficient(row, r.spin->value());
}

void MaterialPanel::applyAlpha(double alpha)
{
    const auto &objects = m_document->scene().objects;
    if (m_objectIndex < 0 || size_t(m_objectIndex) >= objects.size())
        return;
    core::Material m = objects[size_t(m_objectIndex)].material;
    m.shininess = std::max(alpha, 0.0);
    m_document->setMaterial(m_objectIndex, m);
}

} // namespace ui
