#pragma once
// The "Equation" dock: CONTRACT §1 with the current values substituted at the probe point,
// term by term and light by light, as the lecture writes it:
//
//     I = Σ_ambient k_a ⊙ I + Σ_others f_att · f_spot · (k_d ⊙ I · max(n·l, 0)
//                                                       + [n·l > 0] · k_s ⊙ I · max(r·v, 0)^α)
//
// Per light: d and f_att = 1/(a + b·d + c·d²) with its numbers, f_spot (cos γ, cutoff,
// exponent), n·l, r·v (or n·h under Blinn-Phong), then the diffuse and specular products and
// their values; the sum at the end, before and after clamping. The material's k_m is listed
// with the other coefficients; under the global model (CONTRACT §5) the header adds the
// integral and mirror terms and says that the Global view path traces them. Every coefficient
// in it (k_a, k_d, k_s, k_m per channel, α, each light's I, a, b, c, the spot exponent and cutoff) can be
// dragged left/right like a slider, as in Nate Robins' tutors: one drag is one undo step
// (Document::beginInteraction). It follows the probe (Viewport::probeChanged) and every
// document change. With no probe it shows the equation with the selected object's
// coefficients and says how to place one (Ctrl+click).
//
// The numbers come from the loop the probe runs too (core::evaluateLights: core::incidentLight
// and core::shadeLight, as the CPU renderer), so the panel agrees with the Probe dock.
#include "core/model/lightevaluation.h"
#include "core/model/scene.h"

#include <QWidget>

#include <functional>
#include <vector>

class QLabel;

namespace ui {

class Document;
class Viewport;

/// One light's factors at the probe point (what the panel prints): core::LightEvaluation.
using EquationLight = core::LightEvaluation;

/// The factors for every enabled light of `scene` at the surface point p with unit normal n
/// (already turned towards v) and unit view vector v, for `material`: core::evaluateLights,
/// the loop the Probe dock runs too.
std::vector<EquationLight> equationLights(const core::Scene &scene, const core::Material &material,
                                          const glm::dvec3 &p, const glm::dvec3 &n, const glm::dvec3 &v);

class EquationView;

class EquationPanel : public QWidget
{
    Q_OBJECT
public:
    EquationPanel(Document *document, Viewport *viewport, QWidget *parent = nullptr);

    /// The text as shown, one entry per line (for tests and accessibility).
    QStringList lines() const;
    /// The widget that draws the equation (mouse drags go there).
    EquationView *view() const { return m_view; }
    /// Where the draggable number `key` is drawn (view coordinates), e.g. "material:alpha",
    /// "material:kd:0", "light:1:attenuation:2", "light:1:intensity:0"; empty when not shown.
    QRectF numberRect(const QString &key) const;

private:
    void refresh();

    Document *m_document;
    Viewport *m_viewport;
    EquationView *m_view;
};

/// The drawing of the equation: lines of tokens, some of them draggable numbers.
class EquationView : public QWidget
{
    Q_OBJECT
public:
    struct Token
    {
        QString text;
        QString key;  ///< non-empty: a draggable number
        double value = 0.0;
        double lo = 0.0, hi = 1e6;
        double step = 0.005;                               ///< value change per pixel of drag (linear)
        bool multiplicative = false;                       ///< α: ×e^(0.01·dx), so a drag spans decades
        std::function<bool(double, const QString &)> set;  ///< applies the value (merge key)
        QColor colour;                                     ///< invalid: the palette's text colour
        bool strong = false;
        QRectF rect;  ///< laid out by setLines
    };
    using Line = std::vector<Token>;

    explicit EquationView(Document *document, QWidget *parent = nullptr);
    void setLines(std::vector<Line> lines);
    const std::vector<Line> &tokenLines() const { return m_lines; }
    QStringList text() const;
    QSize sizeHint() const override { return m_size; }
    QSize minimumSizeHint() const override { return {120, 40}; }

protected:
    void paintEvent(QPaintEvent *event) override;
    void mousePressEvent(QMouseEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;

private:
    const Token *tokenAt(const QPointF &pos) const;

    Document *m_document;
    std::vector<Line> m_lines;
    QSize m_size {200, 100};
    // The drag: the number's key, its value and the x where it began, and its setter (kept:
    // the tokens are rebuilt after every change the drag makes).
    QString m_dragKey;
    double m_dragStart = 0.0;
    double m_dragX = 0.0;
    Token m_dragToken;
};

}  // namespace ui
