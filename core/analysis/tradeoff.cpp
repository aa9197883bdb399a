#include "core/analysis/tradeoff.h"

#include "core/model/names.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

namespace core {

namespace {

const char *backendName(TradeoffBackend b)
{
    return b == TradeoffBackend::Gl ? "gl" : "cpu";
}

// The scene file's words (names.h): "gouraud", "blinn-phong".
std::string interpolationName(Interpolation i)
{
    return std::string(nameOf(i));
}

std::string reflectionName(Reflection r)
{
    return std::string(nameOf(r));
}

const char *precisionName(TradeoffPrecision p)
{
    return p == TradeoffPrecision::Float ? "float" : "double";
}

/// CSV field: quoted (RFC 4180) only when it holds a comma, quote or line break.
std::string csvField(const std::string &s)
{
    if (s.find_first_of(",\"\r\n") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char c : s) {
        if (c == '"')
            q += '"';
        q += c;
    }
    return q + "\"";
}

std::string jsonString(const std::string &s)
{
    std::string out = "\"";
    for (unsigned char c : s) {
        switch (c) {
        case '"':
            out += "\\\"";
            break;
        case '\\':
            out += "\\\\";
            break;
        case '\n':
            out += "\\n";
            break;
        case '\t':
            out += "\\t";
            break;
        default:
            if (c < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(c));
                out += buf;
            } else {
                out += char(c);
            }
        }
    }
    return out + "\"";
}

/// A JSON number: null for NaN, the string "inf"/"-inf" for infinities (JSON has neither).
std::string jsonNumber(double v)
{
    if (std::isnan(v))
        return "null";
    if (std::isinf(v))
        return v > 0 ? "\"inf\"" : "\"-inf\"";
    return formatTradeoffNumber(v);
}

std::string jsonStats(const ErrorStats &s)
{
    return "{\"pixels\": " + std::to_string(s.pixels) + ", \"rmse\": " + jsonNumber(s.rmse) +
           ", \"psnr_db\": " + jsonNumber(s.psnrDb) + ", \"max_err\": " + jsonNumber(s.maxError) +
           ", \"mean_err\": " + jsonNumber(s.meanError) + ", \"frac_over_1\": " + jsonNumber(s.fracOver1) +
           ", \"frac_over_2\": " + jsonNumber(s.fracOver2) + "}";
}

ImageMetrics nanMetrics()
{
    ErrorStats s;
    s.rmse = s.psnrDb = s.maxError = s.meanError = s.fracOver1 = s.fracOver2 =
        std::numeric_limits<double>::quiet_NaN();
    ImageMetrics m;
    m.all = m.interior = m.silhouette = m.background = s;
    return m;
}

}  // namespace

std::string TradeoffConfig::label() const
{
    std::string s = backendName(backend);
    if (backend == TradeoffBackend::Cpu) {
        s += " " + std::to_string(samples) + "spp " + precisionName(precision);
        return s;
    }
    s += std::string(" ") + interpolationName(interpolation) + "/" + reflectionName(reflection);
    if (segments > 0)
        s += " s" + std::to_string(segments);
    s += " msaa" + std::to_string(samples);
    if (precision == TradeoffPrecision::Double)
        s += " double";
    return s;
}

std::vector<TradeoffConfig> cpuTradeoffConfigs(Reflection reflection, Interpolation interpolation)
{
    std::vector<TradeoffConfig> configs;
    for (int samples : {1, 4, 16}) {
        for (TradeoffPrecision p : {TradeoffPrecision::Float, TradeoffPrecision::Double}) {
            TradeoffConfig c;
            c.backend = TradeoffBackend::Cpu;
            c.interpolation = interpolation;
            c.reflection = reflection;
            c.segments = 0;
            c.samples = samples;
            c.precision = p;
            configs.push_back(c);
        }
    }
    return configs;
}

std::vector<TradeoffConfig> glTradeoffConfigs()
{
    std::vector<TradeoffConfig> configs;
    for (Interpolation i : {Interpolation::Flat, Interpolation::Gouraud, Interpolation::Phong})
        for (Reflection r : {Reflection::Phong, Reflection::BlinnPhong})
            for (int segments : {8, 16, 32, 64, 128, 256})
                for (int msaa : {1, 4}) {
                    TradeoffConfig c;
                    c.backend = TradeoffBackend::Gl;
                    c.interpolation = i;
                    c.reflection = r;
                    c.segments = segments;
                    c.samples = msaa;
                    c.precision = TradeoffPrecision::Float;
                    configs.push_back(c);
                }
    return configs;
}

std::vector<TradeoffReference> defaultTradeoffReferences()
{
    return {{"point", 1}, {"area", 64}};
}

double median(std::vector<double> values)
{
    if (values.empty())
        return std::numeric_limits<double>::quiet_NaN();
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

TimedRender timeRepeated(const std::function<Image()> &render, const TimingPolicy &policy)
{
    using Clock = std::chrono::steady_clock;
    TimedRender out;
    for (int k = 0; k < policy.warmup; ++k)
        out.image = render();
    std::vector<double> ms;
    double total = 0.0;
    const int maxRuns = std::max(1, policy.maxRuns);
    while (int(ms.size()) < maxRuns) {
        const Clock::time_point t0 = Clock::now();
        out.image = render();
        const Clock::time_point t1 = Clock::now();
        const double dt = std::chrono::duration<double, std::milli>(t1 - t0).count();
        ms.push_back(dt);
        total += dt;
        if (int(ms.size()) >= policy.minRuns && total >= policy.budgetMs)
            break;
    }
    out.frameMs = median(ms);
    out.gpuMs = std::numeric_limits<double>::quiet_NaN();
    out.runs = int(ms.size());
    return out;
}

std::vector<TradeoffRow> runTradeoff(const std::vector<TradeoffConfig> &configs,
                                     const std::vector<TradeoffReference> &references,
                                     const TradeoffRenderFn &render,
                                     const TradeoffReferenceFn &renderReference, MetricsMode mode,
                                     const TradeoffProgressFn &progress)
{
    // References depend only on the reflection model among the configuration's fields: the
    // exact renderer has no tessellation, multisampling or interpolation choice for builtins.
    std::map<std::pair<Reflection, size_t>, Image> cache;
    auto referenceImage = [&](const TradeoffConfig &c, size_t r) -> const Image & {
        const auto key = std::make_pair(c.reflection, r);
        auto it = cache.find(key);
        if (it == cache.end()) {
            if (progress)
                progress("reference " + references[r].name + " (" + std::to_string(references[r].samples) +
                         "spp double, " + reflectionName(c.reflection) + ")");
            it = cache.emplace(key, renderReference(c, references[r])).first;
        }
        return it->second;
    };

    std::vector<TradeoffRow> rows;
    for (size_t k = 0; k < configs.size(); ++k) {
        const TradeoffConfig &c = configs[k];
        for (size_t r = 0; r < references.size(); ++r)
            referenceImage(c, r);  // render references first so their time is not in the progress line
        const TimedRender t = render(c);
        if (progress) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "%.2f ms (median of %d)", t.frameMs, t.runs);
            // Appended piecewise: GCC 12 reports a false -Wrestrict on "[" + std::string.
            std::string line = "[";
            line += std::to_string(k + 1);
            line += '/';
            line += std::to_string(configs.size());
            line += "] ";
            line += c.label();
            line += ": ";
            line += buf;
            if (!std::isnan(t.gpuMs)) {
                std::snprintf(buf, sizeof buf, ", gpu %.2f ms", t.gpuMs);
                line += buf;
            }
            progress(line);
        }
        for (size_t r = 0; r < references.size(); ++r) {
            TradeoffRow row;
            row.config = c;
            row.frameMs = t.frameMs;
            row.gpuMs = t.gpuMs;
            row.runs = t.runs;
            row.reference = references[r].name;
            const std::optional<ImageMetrics> m = compareImages(t.image, referenceImage(c, r), mode);
            row.metrics = m ? *m : nanMetrics();
            rows.push_back(std::move(row));
        }
    }
    return rows;
}

std::vector<std::size_t> paretoFront(const std::vector<TradeoffPoint> &points)
{
    auto usable = [](const TradeoffPoint &p) { return !std::isnan(p.time) && !std::isnan(p.error); };
    std::vector<std::size_t> front;
    for (size_t i = 0; i < points.size(); ++i) {
        const TradeoffPoint &p = points[i];
        if (!usable(p))
            continue;
        bool dominated = false;
        for (size_t j = 0; j < points.size() && !dominated; ++j) {
            const TradeoffPoint &q = points[j];
            dominated = j != i && usable(q) && q.time <= p.time && q.error <= p.error &&
                        (q.time < p.time || q.error < p.error);
        }
        if (!dominated)
            front.push_back(i);
    }
    std::stable_sort(front.begin(), front.end(), [&](size_t a, size_t b) {
        return points[a].time < points[b].time ||
               (points[a].time == points[b].time && points[a].error < points[b].error);
    });
    return front;
}

std::vector<std::size_t> paretoFrontOf(const std::vector<TradeoffRow> &rows, const std::string &reference)
{
    std::vector<size_t> index;
    std::vector<TradeoffPoint> points;
    for (size_t k = 0; k < rows.size(); ++k) {
        if (rows[k].reference != reference)
            continue;
        index.push_back(k);
        points.push_back({rows[k].frameMs, rows[k].metrics.all.rmse});
    }
    std::vector<size_t> front = paretoFront(points);
    for (size_t &f : front)
        f = index[f];
    return front;
}

std::string tradeoffCsvHeader()
{
    return "backend,interpolation,reflection,segments,samples,precision,frame_ms,gpu_ms,rmse,"
           "psnr_db,max_err,frac_over_1,frac_over_2,reference";
}

std::string formatTradeoffNumber(double value)
{
    if (std::isnan(value))
        return "";
    if (std::isinf(value))
        return value > 0 ? "inf" : "-inf";
    char buf[64];
    const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, value);
    return std::string(buf, r.ptr);
}

std::string tradeoffCsvRow(const TradeoffRow &row)
{
    const TradeoffConfig &c = row.config;
    const ErrorStats &s = row.metrics.all;
    std::string line;
    line += backendName(c.backend);
    line += ',';
    line += interpolationName(c.interpolation);
    line += ',';
    line += reflectionName(c.reflection);
    line += ',';
    line += c.segments > 0 ? std::to_string(c.segments) : std::string();
    line += ',' + std::to_string(c.samples);
    line += ',';
    line += precisionName(c.precision);
    for (double v : {row.frameMs, row.gpuMs, s.rmse, s.psnrDb, s.maxError, s.fracOver1, s.fracOver2})
        line += ',' + formatTradeoffNumber(v);
    line += ',' + csvField(row.reference);
    return line;
}

std::string tradeoffCsv(const std::vector<TradeoffRow> &rows)
{
    std::string out = tradeoffCsvHeader() + "\n";
    for (const TradeoffRow &row : rows)
        out += tradeoffCsvRow(row) + "\n";
    return out;
}

std::string tradeoffJson(const std::vector<TradeoffRow> &rows, const TradeoffRunInfo &info)
{
    std::vector<bool> onFront(rows.size(), false);
    std::vector<std::string> names;
    for (const TradeoffRow &row : rows)
        if (std::find(names.begin(), names.end(), row.reference) == names.end())
            names.push_back(row.reference);
    for (const std::string &name : names)
        for (size_t k : paretoFrontOf(rows, name))
            onFront[k] = true;

    std::string out = "{\n";
    out += "  \"format\": \"phong-tradeoff\",\n  \"version\": 1,\n";
    out += "  \"scene\": " + jsonString(info.scene) + ",\n";
    out += "  \"width\": " + std::to_string(info.width) + ",\n";
    out += "  \"height\": " + std::to_string(info.height) + ",\n";
    out += std::string("  \"metrics\": \"") + (info.mode == MetricsMode::Quantized8 ? "8-bit" : "float") +
           "\",\n";
    out += "  \"rows\": [";
    for (size_t k = 0; k < rows.size(); ++k) {
        const TradeoffRow &row = rows[k];
        const TradeoffConfig &c = row.config;
        const ErrorStats &s = row.metrics.all;
        const PixelCounts &n = row.metrics.counts;
        out += k == 0 ? "\n" : ",\n";
        out += "    {";
        out += "\"backend\": " + jsonString(backendName(c.backend));
        out += ", \"interpolation\": " + jsonString(interpolationName(c.interpolation));
        out += ", \"reflection\": " + jsonString(reflectionName(c.reflection));
        out += ", \"segments\": " + (c.segments > 0 ? std::to_string(c.segments) : std::string("null"));
        out += ", \"samples\": " + std::to_string(c.samples);
        out += ", \"precision\": " + jsonString(precisionName(c.precision));
        out += ", \"frame_ms\": " + jsonNumber(row.frameMs);
        out += ", \"gpu_ms\": " + jsonNumber(row.gpuMs);
        out += ", \"rmse\": " + jsonNumber(s.rmse);
        out += ", \"psnr_db\": " + jsonNumber(s.psnrDb);
        out += ", \"max_err\": " + jsonNumber(s.maxError);
        out += ", \"frac_over_1\": " + jsonNumber(s.fracOver1);
        out += ", \"frac_over_2\": " + jsonNumber(s.fracOver2);
        out += ", \"reference\": " + jsonString(row.reference);
        out += ",\n     \"label\": " + jsonString(c.label());
        out += ", \"runs\": " + std::to_string(row.runs);
        out += std::string(", \"pareto\": ") + (onFront[k] ? "true" : "false");
        out += ",\n     \"interior\": " + jsonStats(row.metrics.interior);
        out += ",\n     \"silhouette\": " + jsonStats(row.metrics.silhouette);
        out += ",\n     \"background\": " + jsonStats(row.metrics.background);
        out += ",\n     \"counts\": {\"total\": " + std::to_string(n.total) +
               ", \"interior\": " + std::to_string(n.interior) +
               ", \"silhouette\": " + std::to_string(n.silhouette) +
               ", \"background\": " + std::to_string(n.background) +
               ", \"coverage_mismatch\": " + std::to_string(n.coverageMismatch) +
               ", \"partial\": " + std::to_string(n.partial) + "}}";
    }
    out += rows.empty() ? "]\n}\n" : "\n  ]\n}\n";
    return out;
}

}  // namespace core
