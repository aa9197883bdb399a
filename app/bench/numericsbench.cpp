#include "app/bench/numericsbench.h"

#include "app/common/commandline.h"

#include "core/analysis/precisionsweep.h"
#include "core/cpu/cpurenderer.h"
#include "core/io/sceneio.h"
#include "ui/gl/glrenderer.h"
#include "ui/gl/offscreencontext.h"

#include <QBuffer>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace bench {

namespace {

using D3 = glm::dvec3;

constexpr int kExitWriteFailed = 4;

/// A scene for one sweep value and the pixels to leave out (the surface point on a decision
/// boundary, see nearCone); `onBoundary` may be empty.
struct GlCase
{
    core::Scene scene;
    std::function<bool(const D3 &)> onBoundary;
};

core::Light makeLight(core::LightType type, D3 intensity = D3(1.0))
{
    core::Light l;
    l.type = type;
    l.intensity = intensity;
    return l;
}

D3 fromZenith(double theta, double phi = 0.0)
{
    return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

/// A floor (y = 0, normal +y), material as the C++ sweeps use (ka 0, kd 0.7, ks 0.3, α 8),
/// seen from above at an angle.
core::Scene floorScene()
{
    core::Scene s;
    s.camera.eye = {0.35, 2.3, 2.6};
    s.camera.target = {0.0, 0.0, 0.1};
    s.camera.fovYDeg = 50.0;
    core::Object plane;
    plane.geometry.kind = core::GeometryKind::Plane;
    plane.transform.scale = {1.5, 1.0, 1.5};
    plane.material.ka = D3(0.0);
    plane.material.kd = D3(0.7);
    plane.material.ks = D3(0.3);
    plane.material.shininess = 8.0;
    s.objects = {plane};
    return s;
}

/// Camera straight above `centre` (up = −z), the view ±halfHeight at the floor, the floor
/// moved under it and scaled to 3·halfHeight.
void lookDownAt(core::Scene &s, D3 centre, double height, double halfHeight)
{
    s.camera.eye = centre + D3(0.0, height, 0.0);
    s.camera.target = centre;
    s.camera.up = {0.0, 0.0, -1.0};
    s.camera.fovYDeg = glm::degrees(2.0 * std::atan(halfHeight / height));
    s.objects[0].transform.translate = {centre.x, 0.0, centre.z};
    s.objects[0].transform.scale = {3.0 * halfHeight, 1.0, 3.0 * halfHeight};
}

/// Surface points whose angle from the spot's axis is within 1 % of the cutoff (for cutoff
/// > 90°, of 180° − cutoff): the contract's decision, taken either way by any precision.
std::function<bool(const D3 &)> nearCone(const core::Light &spot)
{
    return [spot](const D3 &p) {
        const double c = glm::dot(glm::normalize(p - spot.position), glm::normalize(spot.direction));
        const double gamma = std::acos(std::clamp(c, -1.0, 1.0));
        const double theta = glm::radians(spot.cutoffDeg);
        return std::abs(gamma - theta) <= 0.01 * std::min(theta, std::numbers::pi - theta);
    };
}

/// The GL scene for sweep `name` at `value`, one per reflection model where it matters.
std::vector<GlCase> glCases(const std::string &name, double value)
{
    std::vector<GlCase> out;
    if (name == "alpha") {
        // Directional light at 0.7 rad from the zenith, the eye in its mirror direction, the
        // view ±3 lobe widths (1/√α): the highlight fills the picture (as the C++ samples).
        for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
            core::Scene s = floorScene();
            const D3 l = fromZenith(0.7, 0.3);
            core::Light sun = makeLight(core::LightType::Directional);
            sun.direction = -l;
            s.lights = {sun};
            s.shading.reflection = refl;
            s.objects[0].material.kd = D3(0.0);
            s.objects[0].material.ks = D3(1.0);
            s.objects[0].material.shininess = value;
            const double width = std::min(3.0 / std::sqrt(value), 0.4);
            s.camera.eye = 3.0 * D3(-l.x, l.y, -l.z);
            s.camera.target = D3(0.0);
            s.camera.fovYDeg = glm::degrees(2.0 * width);
            const double extent = 9.0 * std::tan(width) / std::cos(0.7);
            s.objects[0].transform.scale = {extent, 1.0, extent};
            out.push_back({s, {}});
        }
    } else if (name == "distance" || name == "distance_c_scaled") {
        for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
            core::Scene s = floorScene();
            s.shading.reflection = refl;
            core::Light p = makeLight(core::LightType::Point);
            p.position = value * glm::normalize(D3(0.3, 1.0, 0.2));
            if (name == "distance_c_scaled") {
                p.attenuation = {1.0, 0.0, 1.0 / (value * value)};
                p.intensity = D3(2.0);
            }
            s.lights = {p};
            out.push_back({s, {}});
        }
    } else if (name == "intensity") {
        core::Scene s = floorScene();
        s.objects[0].material.ka = D3(0.1);
        s.objects[0].material.kd = D3(0.6);
        s.objects[0].material.ks = D3(0.4);
        s.objects[0].material.shininess = 32.0;
        core::Light sun = makeLight(core::LightType::Directional, D3(value));
        sun.direction = -glm::normalize(D3(0.4, 1.0, 0.3));
        s.lights = {sun};
        out.push_back({s, {}});
    } else if (name == "cutoff" || name == "exponent") {
        // A spot 1 above the floor, its axis tilted; the camera looks down on the axis' foot.
        const bool cutoff = name == "cutoff";
        core::Scene s = floorScene();
        core::Light spot = makeLight(core::LightType::Spot);
        spot.position = {0.0, 1.0, 0.0};
        spot.direction = {0.1, -1.0, 0.05};
        spot.cutoffDeg = cutoff ? value : 90.0;
        spot.exponent = cutoff ? 0.0 : value;
        s.lights = {spot};
        s.objects[0].material.ks = D3(0.0);
        const double axisLength = glm::length(spot.direction) / -spot.direction.y;
        const double half =
            cutoff ? 2.0 * axisLength * std::tan(glm::radians(value)) : std::min(3.0 / std::sqrt(value), 1.0);
        lookDownAt(s, D3(0.1, 0.0, 0.05), 2.0, half);
        out.push_back({s, cutoff ? nearCone(spot) : std::function<bool(const D3 &)> {}});
    } else if (name == "cutoff_180_minus") {
        // The spot 1 above the floor points up (tilted): the dark cone of 180° − cutoff around
        // −s meets the floor in a small disc; exponent 0 lights everything else (0^0 = 1).
        core::Scene s = floorScene();
        core::Light spot = makeLight(core::LightType::Spot);
        spot.position = {0.0, 1.0, 0.0};
        spot.direction = {-0.1, 1.0, -0.05};
        spot.cutoffDeg = 180.0 - value;
        s.lights = {spot};
        s.objects[0].material.ks = D3(0.0);
        const double axisLength = glm::length(spot.direction) / spot.direction.y;
        lookDownAt(s, D3(0.1, 0.0, 0.05), 2.0, 2.0 * axisLength * std::tan(glm::radians(value)));
        out.push_back({s, nearCone(spot)});
    } else if (name == "grazing_light") {
        for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
            core::Scene s = floorScene();
            s.shading.reflection = refl;
            s.objects[0].material.shininess = 4.0;
            core::Light sun = makeLight(core::LightType::Directional);
            sun.direction = -glm::normalize(D3(std::cos(value), std::sin(value), 0.2 * std::cos(value)));
            s.lights = {sun};
            out.push_back({s, {}});
        }
    } else if (name == "grazing_view") {
        for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
            core::Scene s = floorScene();
            s.shading.reflection = refl;
            s.objects[0].material.shininess = 4.0;
            s.objects[0].transform.scale = D3(1.0);
            core::Light p = makeLight(core::LightType::Point);
            p.position = {0.2, 1.0, 0.4};
            s.lights = {p};
            s.camera.eye = {0.0, 3.0 * std::sin(value), 3.0 * std::cos(value)};
            s.camera.target = D3(0.0);
            s.camera.fovYDeg = glm::degrees(1.6 * value);
            out.push_back({s, {}});
        }
    }
    return out;
}

/// The point where the ray through pixel (i, j)'s centre meets the floor y = 0.
D3 pixelOnGround(const core::Scene &s, int w, int h, int i, int j)
{
    const glm::dmat4 inv =
        glm::inverse(core::projectionMatrix(s.camera, double(w) / h, 1.0, 2.0) * core::viewMatrix(s.camera));
    const double x = 2.0 * (i + 0.5) / w - 1.0, y = 1.0 - 2.0 * (j + 0.5) / h;
    const glm::dvec4 a = inv * glm::dvec4(x, y, -1.0, 1.0), b = inv * glm::dvec4(x, y, 1.0, 1.0);
    const D3 o = D3(a) / a.w, d = D3(b) / b.w - o;
    return o - d * (o.y / d.y);
}

/// Largest per-channel |GL − double| over pixels of equal coverage (boundary pixels left
/// out); a GL value that is not finite or outside [0, 1] counts 1. Negative: GL failed.
double glDeviation(ui::GlRenderer &renderer, const GlCase &c, int w, int h)
{
    const core::Image gl = renderer.renderToImage(c.scene, w, h);
    if (gl.width != w || gl.height != h)
        return -1.0;
    core::CpuRenderOptions options;
    options.width = w;
    options.height = h;
    const core::Image cpu = core::renderCpu(c.scene, options);
    double dev = 0.0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const float *g = gl.pixel(i, j);
            const float *r = cpu.pixel(i, j);
            for (int k = 0; k < 4; ++k)
                if (!std::isfinite(g[k]) || g[k] < 0.0f || g[k] > 1.0f)
                    return 1.0;
            if (g[3] != r[3])
                continue;  // silhouette: coverage, not shading
            if (c.onBoundary && r[3] > 0.5f && c.onBoundary(pixelOnGround(c.scene, w, h, i, j)))
                continue;
            for (int k = 0; k < 3; ++k)
                dev = std::max(dev, double(std::abs(g[k] - r[k])));
        }
    return dev;
}

std::string fmt(double x)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

std::string fmtLimit(const std::optional<double> &x)
{
    return x ? fmt(*x) : std::string("none");
}

struct Curve
{
    std::string name;
    std::vector<core::SweepPoint> glsl, cpp;
};

/// Axis label of a sweep's parameter.
QString axisLabel(const std::string &name)
{
    static const std::map<std::string, QString> labels = {
        {"alpha", "shininess α"},
        {"distance", "light distance, attenuation [1,0,0]"},
        {"distance_c_scaled", "light distance, c = 1/d²"},
        {"intensity", "intensity"},
        {"cutoff", "spot cutoff (°)"},
        {"cutoff_180_minus", "180° − spot cutoff (°)"},
        {"exponent", "spot exponent"},
        {"grazing_light", "light angle above the surface (rad)"},
        {"grazing_view", "view angle above the surface (rad)"},
    };
    const auto it = labels.find(name);
    return it == labels.end() ? QString::fromStdString(name) : it->second;
}

/// One panel per sweep: deviation (log, 1e-9 … 1; 0 drawn at 1e-9) against the parameter
/// (log), the C++ float and the GLSL curves, the 1/255 and 2/255 lines.
QImage plotCurves(const std::vector<Curve> &curves)
{
    const int cols = 3, rows = int((curves.size() + cols - 1) / cols);
    const int pw = 520, ph = 340, top = 50;
    QImage img(cols * pw, top + rows * ph, QImage::Format_RGB32);
    img.fill(Qt::white);
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    QFont font = p.font();
    font.setPixelSize(18);
    p.setFont(font);
    p.drawText(QRect(0, 0, img.width(), top), Qt::AlignCenter,
               "Float against double: largest deviation of the clamped output (C++ float, GLSL read back)");
    font.setPixelSize(13);
    p.setFont(font);
    const double yLo = -9.0, yHi = 0.0;
    for (size_t c = 0; c < curves.size(); ++c) {
        const Curve &cv = curves[c];
        const QRect frame(int(c % cols) * pw + 70, top + int(c / cols) * ph + 25, pw - 100, ph - 85);
        double xLo = 1e300, xHi = -1e300;
        for (const core::SweepPoint &s : cv.cpp) {
            xLo = std::min(xLo, std::log10(s.value));
            xHi = std::max(xHi, std::log10(s.value));
        }
        if (!(xHi > xLo))
            xHi = xLo + 1.0;
        const auto X = [&](double v) {
            return frame.left() + (std::log10(v) - xLo) / (xHi - xLo) * frame.width();
        };
        const auto Y = [&](double d) {
            const double l = std::clamp(std::log10(std::max(d, 1e-9)), yLo, yHi);
            return frame.bottom() - (l - yLo) / (yHi - yLo) * frame.height();
        };
        p.setPen(QColor(225, 225, 225));
        for (int e = int(std::ceil(xLo)); e <= int(std::floor(xHi)); ++e) {
            const double x = frame.left() + (e - xLo) / (xHi - xLo) * frame.width();
            p.drawLine(QPointF(x, frame.top()), QPointF(x, frame.bottom()));
        }
        for (int e = int(yLo); e <= int(yHi); e += 3)
            p.drawLine(QPointF(frame.left(), Y(std::pow(10.0, e))),
                       QPointF(frame.right(), Y(std::pow(10.0, e))));
        p.setPen(Qt::black);
        p.drawRect(frame);
        const int step = std::max(1, int((xHi - xLo) / 6.0 + 0.999));
        for (int e = int(std::ceil(xLo)); e <= int(std::floor(xHi)); e += step) {
            const double x = frame.left() + (e - xLo) / (xHi - xLo) * frame.width();
            p.drawText(QRectF(x - 30, frame.bottom() + 2, 60, 16), Qt::AlignCenter, QString("1e%1").arg(e));
        }
        for (int e = int(yLo); e <= int(yHi); e += 3)
            p.drawText(QRectF(frame.left() - 62, Y(std::pow(10.0, e)) - 8, 58, 16),
                       Qt::AlignRight | Qt::AlignVCenter, e == 0 ? QString("1") : QString("1e%1").arg(e));
        p.drawText(QRectF(frame.left(), frame.bottom() + 18, frame.width(), 18), Qt::AlignCenter,
                   axisLabel(cv.name));
        for (const auto &[level, label] :
             {std::pair {1.0 / 255.0, "1/255"}, std::pair {2.0 / 255.0, "2/255"}}) {
            p.setPen(QPen(QColor(120, 120, 120), 1, Qt::DashLine));
            p.drawLine(QPointF(frame.left(), Y(level)), QPointF(frame.right(), Y(level)));
            p.drawText(QRectF(frame.right() - 50, Y(level) - (level < 0.005 ? -1 : 16), 48, 15),
                       Qt::AlignRight, label);
        }
        const auto draw = [&](const std::vector<core::SweepPoint> &pts, QColor colour) {
            QPainterPath path;
            bool first = true;
            for (const core::SweepPoint &s : pts) {
                if (s.maxDeviation < 0.0)
                    continue;
                const QPointF q(X(s.value), Y(s.maxDeviation));
                if (first)
                    path.moveTo(q);
                else
                    path.lineTo(q);
                first = false;
            }
            p.setPen(QPen(colour, 2));
            p.drawPath(path);
        };
        p.save();
        p.setClipRect(frame.adjusted(-2, -2, 2, 2));
        draw(cv.cpp, QColor(30, 90, 200));
        draw(cv.glsl, QColor(210, 50, 40));
        p.restore();
        p.setPen(QColor(30, 90, 200));
        p.drawText(QPointF(frame.left() + 6, frame.top() + 16), "C++ float");
        p.setPen(QColor(210, 50, 40));
        p.drawText(QPointF(frame.left() + 86, frame.top() + 16), "GLSL");
    }
    return img;
}

const char *const kNumericsUsage = "usage: phong-bench numerics --out DIR [--samples N] [--size WxH]";

}  // namespace

int runNumericsBench(int argc, char **argv)
{
    std::string outDir;
    int samples = 256, width = 64, height = 48;
    cli::Command command("phong-bench numerics", kNumericsUsage);
    command
        .help([] {
            std::cout << kNumericsUsage << "\n"
                      << "GLSL and C++ float against double at each parameter's extreme; writes\n"
                         "DIR/numerics-gl.csv and DIR/numerics.png (docs/numerics.md).\n";
        })
        .option("-o,--out",
                [&](const std::string &v) -> std::optional<std::string> {
                    if (v.empty())
                        return "empty output folder";
                    outDir = v;
                    return std::nullopt;
                })
        .integer("--samples", samples, 1, 1000000)
        .option("--size", [&](const std::string &v) -> std::optional<std::string> {
            // The sweep's plot: small on purpose, every pixel is a GL draw of its own.
            const auto s = core::parseCliSize(v, 4096, cli::kMaxDigits);
            if (!s || s->width < 4 || s->height < 4)
                return "bad --size '" + v + "': expected WxH, 4 to 4096 a side";
            width = s->width;
            height = s->height;
            return std::nullopt;
        });
    if (const std::optional<int> status = command.parse(argc, argv, 2))
        return *status;
    if (outDir.empty())
        return command.usageError("no output folder given (--out DIR)");

    QSurfaceFormat::setDefaultFormat(ui::glSurfaceFormat());
    QGuiApplication app(argc, argv);
    ui::OffscreenContext context;
    if (const ui::Outcome<> created = context.create(); !created) {
        std::cerr << "phong-bench numerics: " << created.error().toStdString()
                  << " (run under a display, e.g. xvfb-run)\n";
        return cli::kExitNoContext;
    }
    ui::GlRenderer renderer;
    if (const ui::Outcome<> initialized = renderer.initialize(); !initialized) {
        std::cerr << "phong-bench numerics: " << initialized.error().toStdString() << "\n";
        return cli::kExitNoContext;
    }

    std::vector<Curve> curves;
    for (const core::PrecisionSweep &sw : core::precisionSweeps()) {
        Curve cv {sw.name, {}, core::runFloatSweep(sw, samples)};
        for (double value : sw.values) {
            double dev = 0.0;
            for (const GlCase &c : glCases(sw.name, value)) {
                const double d = glDeviation(renderer, c, width, height);
                if (d < 0.0) {
                    std::cerr << "phong-bench numerics: " << sw.name << " = " << value
                              << ": GL rendering failed: " << renderer.lastError().toStdString() << "\n";
                    renderer.releaseResources();
                    return kExitWriteFailed;
                }
                dev = std::max(dev, d);
            }
            cv.glsl.push_back({value, dev});
        }
        std::cerr << "phong-bench numerics: " << sw.name << " done\n";
        curves.push_back(std::move(cv));
    }
    renderer.releaseResources();
    context.doneCurrent();

    std::string csv = "parameter,value,max_abs_dev_glsl_vs_double,max_abs_dev_cpp_float_vs_double\n";
    for (const Curve &cv : curves)
        for (size_t i = 0; i < cv.glsl.size(); ++i)
            csv += cv.name + "," + fmt(cv.glsl[i].value) + "," + fmt(cv.glsl[i].maxDeviation) + "," +
                   fmt(cv.cpp[i].maxDeviation) + "\n";
    csv +=
        "\nparameter,glsl_first_over_1_255,glsl_first_over_2_255,cpp_first_over_1_255,cpp_first_over_2_255\n";
    for (const Curve &cv : curves) {
        const core::SweepLimits g = core::firstValuesOver(cv.glsl), c = core::firstValuesOver(cv.cpp);
        csv += cv.name + "," + fmtLimit(g.over1) + "," + fmtLimit(g.over2) + "," + fmtLimit(c.over1) + "," +
               fmtLimit(c.over2) + "\n";
    }

    std::error_code ec;
    std::filesystem::create_directories(outDir, ec);
    const std::filesystem::path dir(outDir);
    const std::string csvPath = (dir / "numerics-gl.csv").string();
    const std::string pngPath = (dir / "numerics.png").string();
    const core::Result<void> written = core::writeFileAtomically(csvPath, csv);
    if (!written) {
        std::cerr << "phong-bench numerics: " << written.error().message() << "\n";
        return kExitWriteFailed;
    }
    QByteArray png;
    {
        QBuffer buffer(&png);
        buffer.open(QIODevice::WriteOnly);
        plotCurves(curves).save(&buffer, "PNG");
    }
    const core::Result<void> pngWritten = core::writeFileAtomically(pngPath, png.toStdString());
    if (png.isEmpty() || !pngWritten) {
        std::cerr << "phong-bench numerics: " << pngPath << ": cannot write the plot\n";
        return kExitWriteFailed;
    }
    std::cout << csv;
    std::cerr << "phong-bench numerics: wrote " << csvPath << ", " << pngPath << "\n";
    return cli::kExitOk;
}

}  // namespace bench
