#include "ui/panels/materialpanel.h"

#include "ui/editing/document.h"
#include "ui/panels/texturemapslots.h"
#include "ui/widgets/colorbutton.h"
#include "ui/widgets/colorfield.h"
#include "ui/widgets/numberslider.h"

#include <QGridLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPainter>
#include <QSlider>
#include <QStyle>
#include <QStyleOptionSlider>

#include <algorithm>
#include <cmath>

namespace ui {

namespace {

const char *const kRowNames[] = {"k_a (ambient)", "k_d (diffuse)", "k_s (specular)", "k_m (mirror)"};
const char *const kRowKeys[] = {"ka", "kd", "ks", "km"};

double maxChannel(const core::Color &c)
{
    return std::max({c.r, c.g, c.b});
}

QColor toQColor(const core::Color &c)
{
    return QColor::fromRgbF(float(std::clamp(c.r, 0.0, 1.0)), float(std::clamp(c.g, 0.0, 1.0)),
                            float(std::clamp(c.b, 0.0, 1.0)));
}

core::Color &coefficient(core::Material &m, int row)
{
    return row == 0 ? m.ka : row == 1 ? m.kd : row == 2 ? m.ks : m.km;
}

/// The lecture's two shininess bands drawn under alpha's log slider, aligned with the slider's
/// handle positions: plastic (5–10) and metal (100–200).
class AlphaMarks : public QWidget
{
public:
    AlphaMarks(QSlider *slider, QWidget *parent) : QWidget(parent), m_slider(slider)
    {
        setMinimumHeight(fontMetrics().height() + 6);
        setToolTip(tr("α bands of the lecture: 5–10 looks like plastic, 100–200 like metal"));
    }

protected:
    void paintEvent(QPaintEvent *) override
    {
        QPainter p(this);
        QStyleOptionSlider opt;
        opt.initFrom(m_slider);
        opt.orientation = Qt::Horizontal;
        opt.minimum = m_slider->minimum();
        opt.maximum = m_slider->maximum();
        const int handle = m_slider->style()->pixelMetric(QStyle::PM_SliderLength, &opt, m_slider);
        const int left = m_slider->mapTo(parentWidget(), QPoint(0, 0)).x() - x() + handle / 2;
        const int span = std::max(m_slider->width() - handle, 1);
        const auto xOf = [&](double alpha) {
            return left + QStyle::sliderPositionFromValue(opt.minimum, opt.maximum,
                                                          MaterialPanel::sliderFromAlpha(alpha), span);
        };
        const struct
        {
            double lo, hi;
            QColor colour;
            const char *label;
        } bands[] = {{5.0, 10.0, QColor(80, 160, 255), "plastic"},
                     {100.0, 200.0, QColor(255, 170, 40), "metal"}};
        // Each label is centred under its band unless the two would touch (a narrow dock): then
        // they are pushed apart about the point between the bands, and kept inside the widget.
        const QFontMetrics fm = fontMetrics();
        const int gap = 2 * fm.horizontalAdvance(QLatin1Char('M'));  // two words, not one run together
        int labelLeft[2], labelWidth[2];
        for (int i = 0; i < 2; ++i) {
            const int x0 = xOf(bands[i].lo), x1 = std::max(xOf(bands[i].hi), x0 + 2);
            p.fillRect(QRect(x0, 0, x1 - x0, 4), bands[i].colour);
            labelWidth[i] = fm.horizontalAdvance(QString::fromLatin1(bands[i].label));
            labelLeft[i] = (x0 + x1) / 2 - labelWidth[i] / 2;
        }
        const int overlap = labelLeft[0] + labelWidth[0] + gap - labelLeft[1];
        if (overlap > 0) {
            labelLeft[0] -= (overlap + 1) / 2;
            labelLeft[1] += overlap / 2;
        }
        labelLeft[0] = std::max(labelLeft[0], 0);
        labelLeft[1] =
            std::max(std::min(labelLeft[1], width() - labelWidth[1]), labelLeft[0] + labelWidth[0] + gap);
        p.setPen(palette().color(QPalette::WindowText));
        for (int i = 0; i < 2; ++i)
            p.drawText(QRect(labelLeft[i], 4, labelWidth[i] + 1, height() - 4), Qt::AlignLeft | Qt::AlignTop,
                       QString::fromLatin1(bands[i].label));
    }

private:
    QSlider *m_slider;
};

}  // namespace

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
    const QString tips[kCoefficientRows] = {
        tr("k_a — ambient reflectance: Σ_ambient k_a ⊙ I"),
        tr("k_d — diffuse reflectance: f_att · f_spot · k_d ⊙ I · max(n·l, 0)"),
        tr("k_s — specular reflectance: f_att · f_spot · k_s ⊙ I · max(r·v, 0)^α (Blinn-Phong: max(n·h, 0)^α)"),
        tr("k_m — mirror reflectance: + k_m ⊙ L_in(p, 2(n·v)n − v), the perfect mirror of the global "
           "model (Scene → Illumination); the local model leaves it out")};
    auto *grid = new QGridLayout(this);
    m_objectLabel = new QLabel(this);
    grid->addWidget(m_objectLabel, 0, 0, 1, 3);
    m_name = new QLineEdit(this);
    m_name->setToolTip(tr("The material's name (saved in the scene file)"));
    grid->addWidget(new QLabel(tr("name"), this), 1, 0);
    grid->addWidget(m_name, 1, 1, 1, 2);
    connect(m_name, &QLineEdit::editingFinished, this, &MaterialPanel::applyName);
    for (int row = 0; row < kCoefficientRows; ++row) {
        CoefficientRow &r = m_rows[size_t(row)];
        r.colorButton = new ColorButton(this);
        r.colorButton->setToolTip(tr("Colour of %1").arg(tips[row]));
        r.colorButton->setDialogTitle(tr("Colour of %1").arg(QLatin1String(kRowNames[row])));
        r.strength = new NumberSlider(0.0, 1.0, 0.0, 1e6, 3, this);
        r.strength->setTermToolTip(tr("Strength (largest channel) of %1").arg(tips[row]));
        grid->addWidget(new QLabel(QLatin1String(kRowNames[row]), this), 2 + 2 * row, 0);
        grid->addWidget(r.colorButton, 2 + 2 * row, 1);
        grid->addWidget(r.strength, 2 + 2 * row, 2);
        // The coefficient as three floats, beside the swatch (under it in the grid).
        r.field = new ColorField(this);
        r.field->setToolTip(tr("%1 as red, green, blue (linear floats); Enter applies").arg(tips[row]));
        grid->addWidget(r.field, 3 + 2 * row, 1, 1, 2);
        connect(r.field, &ColorField::colorEdited, this, [this, row](const core::Color &k) {
            const auto &objects = m_document->scene().objects;
            if (m_objectIndex < 0 || size_t(m_objectIndex) >= objects.size())
                return;
            core::Material m = objects[size_t(m_objectIndex)].material;
            coefficient(m, row) = k;
            m_document->endInteraction();  // a typed colour is a step of its own
            m_document->setMaterial(m_objectIndex, m, mergeKey(kRowKeys[row]));
            m_document->endInteraction();
        });
        connect(r.colorButton, &ColorButton::colorChosen, this, [this, row](const QColor &chosen) {
            const core::Color c(chosen.redF(), chosen.greenF(), chosen.blueF());
            const double top = maxChannel(c);
            if (!(top > 0.0))
                return;  // black carries no hue: use strength 0 instead
            m_rows[size_t(row)].color = c / top;
            m_document->endInteraction();  // a picked colour is a step of its own
            applyCoefficient(row, m_rows[size_t(row)].strength->value());
            m_document->endInteraction();
        });
        connect(r.strength, &NumberSlider::valueEdited, this,
                [this, row](double v) { applyCoefficient(row, v); });
        connect(r.strength, &NumberSlider::interactionStarted, this,
                [this, row] { m_document->beginInteraction(mergeKey(kRowKeys[row])); });
        connect(r.strength, &NumberSlider::interactionFinished, m_document, &Document::endInteraction);
    }
    m_alpha = new NumberSlider(0.0, kAlphaSliderMax, 0.0, 1e9, 3, this);
    m_alpha->setMapping(&MaterialPanel::alphaFromSlider, &MaterialPanel::sliderFromAlpha, kAlphaSteps);
    m_alpha->setLabel(tr("α"));
    m_alpha->setTermToolTip(tr("α — shininess, the exponent of max(r·v, 0)^α (Blinn-Phong: max(n·h, 0)^α); "
                               "logarithmic slider: 5–10 looks like plastic, 100–200 like metal"));
    const int alphaRow = 2 + 2 * kCoefficientRows;
    grid->addWidget(new QLabel(tr("α (shininess)"), this), alphaRow, 0);
    grid->addWidget(m_alpha, alphaRow, 1, 1, 2);
    grid->addWidget(new AlphaMarks(m_alpha->slider(), this), alphaRow + 1, 1, 1, 2);
    grid->setRowStretch(alphaRow + 2, 1);
    connect(m_alpha, &NumberSlider::valueEdited, this, &MaterialPanel::applyAlpha);
    connect(m_alpha, &NumberSlider::interactionStarted, this,
            [this] { m_document->beginInteraction(mergeKey("alpha")); });
    connect(m_alpha, &NumberSlider::interactionFinished, m_document, &Document::endInteraction);
    grid->addWidget(new TextureMapSlots(document, this), grid->rowCount(), 0, 1, 3);  // CONTRACT §6
    connect(m_document, &Document::changed, this, &MaterialPanel::refresh);
    connect(m_document, &Document::selectedObjectChanged, this, &MaterialPanel::setObjectIndex);
    m_objectIndex = m_document->selectedObject();
    refresh();
}

void MaterialPanel::setObjectIndex(int index)
{
    m_objectIndex = index;
    refresh();
}

QString MaterialPanel::mergeKey(const char *control) const
{
    return QStringLiteral("material:%1:%2").arg(m_objectIndex).arg(QLatin1String(control));
}

void MaterialPanel::refresh()
{
    const auto &objects = m_document->scene().objects;
    const bool valid = m_objectIndex >= 0 && size_t(m_objectIndex) < objects.size();
    setEnabled(valid);
    if (!valid) {
        m_objectLabel->setText(tr("No object selected"));
        return;
    }
    const core::Object &o = objects[size_t(m_objectIndex)];
    m_objectLabel->setText(tr("Object: %1").arg(QString::fromStdString(o.name)));
    const core::Material &m = o.material;
    if (!m_name->hasFocus())
        m_name->setText(QString::fromStdString(m.name));
    for (int row = 0; row < kCoefficientRows; ++row) {
        CoefficientRow &r = m_rows[size_t(row)];
        core::Material copy = m;
        const core::Color k = coefficient(copy, row);
        const double strength = maxChannel(k);
        if (strength > 0.0)
            r.color = k / strength;  // a zero coefficient keeps the last colour
        r.strength->setValue(strength);
        r.colorButton->setColor(toQColor(r.color));
        r.colorButton->setToolTip(tr("Colour of %1\nnow %2 — click to pick a colour")
                                      .arg(QLatin1String(kRowNames[row]), ColorField::format(k)));
        r.field->setColor(k);
    }
    m_alpha->setValue(m.shininess);
}

void MaterialPanel::applyCoefficient(int row, double strength)
{
    const auto &objects = m_document->scene().objects;
    if (m_objectIndex < 0 || size_t(m_objectIndex) >= objects.size())
        return;
    core::Material m = objects[size_t(m_objectIndex)].material;
    coefficient(m, row) = m_rows[size_t(row)].color * std::max(strength, 0.0);
    m_document->setMaterial(m_objectIndex, m, mergeKey(kRowKeys[row]));
}

void MaterialPanel::applyAlpha(double alpha)
{
    const auto &objects = m_document->scene().objects;
    if (m_objectIndex < 0 || size_t(m_objectIndex) >= objects.size())
        return;
    core::Material m = objects[size_t(m_objectIndex)].material;
    m.shininess = std::max(alpha, 0.0);
    m_document->setMaterial(m_objectIndex, m, mergeKey("alpha"));
}

void MaterialPanel::applyName()
{
    const auto &objects = m_document->scene().objects;
    if (m_objectIndex < 0 || size_t(m_objectIndex) >= objects.size())
        return;
    core::Material m = objects[size_t(m_objectIndex)].material;
    m.name = m_name->text().toStdString();
    if (m_document->setMaterial(m_objectIndex, m, mergeKey("name")))
        m_document->endInteraction();
}

}  // namespace ui
