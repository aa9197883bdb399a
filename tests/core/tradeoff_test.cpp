// The trade-off sweep's pure parts: configurations as data, Pareto front, timing repetition,
// the sweep with fake renderers, and the CSV/JSON text.
#include "core/analysis/tradeoff.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#ifdef PHONG_HAVE_RAPIDCHECK
#include <rapidcheck/gtest.h>
#endif

using namespace core;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

Image constantImage(int w, int h, float v)
{
    Image img(w, h);
    for (size_t k = 0; k < img.rgba.size(); k += 4) {
        img.rgba[k] = img.rgba[k + 1] = img.rgba[k + 2] = v;
        img.rgba[k + 3] = 1.0f;
    }
    return img;
}

std::vector<std::string> splitCsv(const std::string &line)
{
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ','))
        fields.push_back(field);
    if (!line.empty() && line.back() == ',')
        fields.push_back("");
    return fields;
}

TradeoffRow cpuRow()
{
    TradeoffRow row;
    row.config.backend = TradeoffBackend::Cpu;
    row.config.samples = 4;
    row.config.precision = TradeoffPrecision::Float;
    row.frameMs = 12.5;
    row.reference = "point";
    row.metrics.all.rmse = 0.0;
    row.metrics.all.psnrDb = std::numeric_limits<double>::infinity();
    row.metrics.all.maxError = 0.0;
    row.metrics.all.fracOver1 = 0.0;
    row.metrics.all.fracOver2 = 0.0;
    return row;
}

}  // namespace

TEST(Tradeoff, csvHeaderIsExactlyTheAgreedColumns)
{
    EXPECT_EQ(tradeoffCsvHeader(),
              "backend,interpolation,reflection,segments,samples,precision,frame_ms,gpu_ms,rmse,"
              "psnr_db,max_err,frac_over_1,frac_over_2,reference");
    const std::string csv = tradeoffCsv({});
    EXPECT_EQ(csv, tradeoffCsvHeader() + "\n");
}

TEST(Tradeoff, cpuRowLeavesGpuTimeAndSegmentsEmptyAndWritesInfinitePsnrAsInf)
{
    const std::string line = tradeoffCsvRow(cpuRow());
    EXPECT_EQ(line, "cpu,phong,phong,,4,float,12.5,,0,inf,0,0,0,point");
    EXPECT_EQ(splitCsv(line).size(), splitCsv(tradeoffCsvHeader()).size());
}

TEST(Tradeoff, glRowWritesEveryColumnInHeaderOrder)
{
    TradeoffRow row;
    row.config.backend = TradeoffBackend::Gl;
    row.config.interpolation = Interpolation::Gouraud;
    row.config.reflection = Reflection::BlinnPhong;
    row.config.segments = 32;
    row.config.samples = 4;
    row.config.precision = TradeoffPrecision::Float;
    row.frameMs = 3.25;
    row.gpuMs = 1.5;
    row.reference = "area";
    row.metrics.all.rmse = 0.01;
    row.metrics.all.psnrDb = 40.0;
    row.metrics.all.maxError = 0.25;
    row.metrics.all.fracOver1 = 0.125;
    row.metrics.all.fracOver2 = 0.0625;
    EXPECT_EQ(tradeoffCsvRow(row),
              "gl,gouraud,blinn-phong,32,4,float,3.25,1.5,0.01,40,0.25,0.125,0.0625,area");
}

TEST(Tradeoff, numbersRoundTripAndNonFiniteValuesHaveFixedSpellings)
{
    EXPECT_EQ(formatTradeoffNumber(kNaN), "");
    EXPECT_EQ(formatTradeoffNumber(std::numeric_limits<double>::infinity()), "inf");
    EXPECT_EQ(formatTradeoffNumber(-std::numeric_limits<double>::infinity()), "-inf");
    EXPECT_EQ(formatTradeoffNumber(0.1), "0.1");
    const double x = 1.0 / 3.0;
    EXPECT_EQ(std::stod(formatTradeoffNumber(x)), x);
}

TEST(Tradeoff, paretoFrontOfAKnownPointSet)
{
    const std::vector<TradeoffPoint> pts = {
        {1.0, 10.0},  // 0: front
        {2.0, 5.0},   // 1: front
        {3.0, 6.0},   // 2: dominated by 1
        {4.0, 1.0},   // 3: front
        {5.0, 1.0},   // 4: dominated by 3 (slower, same error)
        {0.5, 20.0},  // 5: front (fastest)
        {2.0, 5.0},   // 6: equal to 1: kept
        {1.0, 12.0},  // 7: dominated by 0 (same time, more error)
        {kNaN, 0.0},  // 8: never on the front
        {6.0, 0.5},   // 9: front (most accurate)
    };
    EXPECT_EQ(paretoFront(pts), (std::vector<size_t> {5, 0, 1, 6, 3, 9}));
    EXPECT_TRUE(paretoFront({}).empty());
    EXPECT_EQ(paretoFront({{3.0, 3.0}}), (std::vector<size_t> {0}));
}

#ifdef PHONG_HAVE_RAPIDCHECK
RC_GTEST_PROP(Tradeoff, everyPointOffTheFrontIsDominatedByAFrontPoint, ())
{
    const auto raw = *rc::gen::container<std::vector<std::pair<int, int>>>(
        rc::gen::pair(rc::gen::inRange(0, 20), rc::gen::inRange(0, 20)));
    std::vector<TradeoffPoint> pts;
    for (const auto &[t, e] : raw)
        pts.push_back({double(t), double(e)});
    const std::vector<size_t> front = paretoFront(pts);
    const std::set<size_t> on(front.begin(), front.end());
    auto dominates = [](const TradeoffPoint &q, const TradeoffPoint &p) {
        return q.time <= p.time && q.error <= p.error && (q.time < p.time || q.error < p.error);
    };
    for (size_t i = 0; i < pts.size(); ++i) {
        bool dominatedByFront = false;
        for (size_t f : front)
            dominatedByFront = dominatedByFront || dominates(pts[f], pts[i]);
        const bool isOnFront = on.count(i) == 1;
        RC_ASSERT(isOnFront != dominatedByFront);
    }
    for (size_t k = 1; k < front.size(); ++k)
        RC_ASSERT(pts[front[k - 1]].time <= pts[front[k]].time);
}
#endif

TEST(Tradeoff, medianOfOddAndEvenCounts)
{
    EXPECT_EQ(median({5.0, 1.0, 3.0}), 3.0);
    EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
    EXPECT_EQ(median({7.0}), 7.0);
    EXPECT_TRUE(std::isnan(median({})));
}

TEST(Tradeoff, timeRepeatedRunsWarmupThenUntilTheBudgetOrMaxRuns)
{
    int calls = 0;
    auto render = [&] {
        ++calls;
        return constantImage(2, 2, float(calls) / 10.0f);
    };
    TimingPolicy unlimited {1, 2, 5, 1e12};
    TimedRender t = timeRepeated(render, unlimited);
    EXPECT_EQ(calls, 6);  // 1 warm-up + 5 timed
    EXPECT_EQ(t.runs, 5);
    EXPECT_FLOAT_EQ(t.image.rgba[0], 0.6f);  // the last image
    EXPECT_GE(t.frameMs, 0.0);
    EXPECT_TRUE(std::isnan(t.gpuMs));

    calls = 0;
    TimingPolicy noBudget {0, 2, 5, 0.0};
    t = timeRepeated(render, noBudget);
    EXPECT_EQ(calls, 2);  // the minimum, the (zero) budget being spent
    EXPECT_EQ(t.runs, 2);
}

TEST(Tradeoff, cpuConfigurationsAreSamplesTimesPrecision)
{
    const auto cpu = cpuTradeoffConfigs(Reflection::BlinnPhong, Interpolation::Gouraud);
    ASSERT_EQ(cpu.size(), 6u);
    std::set<std::pair<int, TradeoffPrecision>> seen;
    for (const TradeoffConfig &c : cpu) {
        EXPECT_EQ(c.backend, TradeoffBackend::Cpu);
        EXPECT_EQ(c.reflection, Reflection::BlinnPhong);
        EXPECT_EQ(c.interpolation, Interpolation::Gouraud);
        EXPECT_EQ(c.segments, 0);
        seen.insert({c.samples, c.precision});
    }
    EXPECT_EQ(seen.size(), 6u);
    EXPECT_TRUE(seen.count({16, TradeoffPrecision::Float}));
    EXPECT_EQ(cpu[2].label(), "cpu 4spp float");
}

TEST(Tradeoff, glConfigurationsCoverTheFullGrid)
{
    const auto gl = glTradeoffConfigs();
    EXPECT_EQ(gl.size(), 3u * 2u * 6u * 2u);
    std::set<std::string> labels;
    for (const TradeoffConfig &c : gl) {
        EXPECT_EQ(c.backend, TradeoffBackend::Gl);
        labels.insert(c.label());
    }
    EXPECT_EQ(labels.size(), gl.size());  // all distinct
    EXPECT_TRUE(labels.count("gl gouraud/blinn-phong s256 msaa4"));
    EXPECT_TRUE(labels.count("gl flat/phong s8 msaa1"));
}

TEST(Tradeoff, sweepMeasuresEveryConfigurationAgainstEveryReferenceAndCachesReferences)
{
    // Fake renderers: reference "point" is 0.5 grey, "area" 0.54; a configuration renders
    // 0.5 + 0.01·samples.
    std::vector<TradeoffConfig> configs = cpuTradeoffConfigs(Reflection::Phong, Interpolation::Phong);
    TradeoffConfig blinn = configs[0];
    blinn.reflection = Reflection::BlinnPhong;
    configs.push_back(blinn);
    int referenceRenders = 0;
    auto reference = [&](const TradeoffConfig &, const TradeoffReference &r) {
        ++referenceRenders;
        return constantImage(4, 3, r.samples == 1 ? 0.5f : 0.54f);
    };
    auto render = [&](const TradeoffConfig &c) {
        TimedRender t;
        t.image = constantImage(4, 3, 0.5f + 0.01f * float(c.samples));
        t.frameMs = double(c.samples);
        t.runs = 1;
        return t;
    };
    std::vector<std::string> progress;
    const auto rows = runTradeoff(configs, defaultTradeoffReferences(), render, reference, MetricsMode::Float,
                                  [&](const std::string &s) { progress.push_back(s); });
    ASSERT_EQ(rows.size(), configs.size() * 2);
    EXPECT_EQ(referenceRenders, 4);  // 2 references × 2 reflections
    for (size_t k = 0; k < rows.size(); ++k) {
        EXPECT_EQ(rows[k].config, configs[k / 2]);
        EXPECT_EQ(rows[k].reference, k % 2 == 0 ? "point" : "area");
        const double s = 0.01 * rows[k].config.samples;
        EXPECT_NEAR(rows[k].metrics.all.rmse, k % 2 == 0 ? s : std::abs(s - 0.04), 1e-6);
        EXPECT_EQ(rows[k].frameMs, double(rows[k].config.samples));
        EXPECT_TRUE(std::isnan(rows[k].gpuMs));
    }
    EXPECT_FALSE(progress.empty());
    EXPECT_NE(progress.back().find("[7/7]"), std::string::npos);
}

TEST(Tradeoff, sweepGivesNaNMetricsWhenTheSizesDiffer)
{
    auto reference = [](const TradeoffConfig &, const TradeoffReference &) {
        return constantImage(4, 3, 0.5f);
    };
    auto render = [](const TradeoffConfig &) {
        TimedRender t;
        t.image = constantImage(3, 3, 0.5f);
        return t;
    };
    const auto rows = runTradeoff({TradeoffConfig {}}, {{"point", 1}}, render, reference);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_TRUE(std::isnan(rows[0].metrics.all.rmse));
    EXPECT_EQ(splitCsv(tradeoffCsvRow(rows[0]))[8], "");
}

TEST(Tradeoff, paretoFrontOfRowsIsPerReference)
{
    std::vector<TradeoffRow> rows;
    auto add = [&](double ms, double rmse, const char *ref) {
        TradeoffRow r = cpuRow();
        r.frameMs = ms;
        r.metrics.all.rmse = rmse;
        r.reference = ref;
        rows.push_back(r);
    };
    add(1.0, 0.1, "point");   // 0
    add(2.0, 0.2, "point");   // 1: dominated by 0
    add(10.0, 0.5, "area");   // 2: front of "area" though "point" rows beat it
    add(20.0, 0.05, "area");  // 3
    EXPECT_EQ(paretoFrontOf(rows, "point"), (std::vector<size_t> {0}));
    EXPECT_EQ(paretoFrontOf(rows, "area"), (std::vector<size_t> {2, 3}));
    EXPECT_TRUE(paretoFrontOf(rows, "none").empty());
}

TEST(Tradeoff, jsonIsValidAndCarriesTheCsvColumns)
{
    TradeoffRow exact = cpuRow();
    TradeoffRow slow = cpuRow();
    slow.frameMs = 50.0;
    slow.metrics.all.rmse = 0.5;
    slow.metrics.all.psnrDb = 20.0 * std::log10(2.0);
    slow.metrics.silhouette.rmse = kNaN;
    TradeoffRunInfo info {"scenes/a \"b\".json", 400, 300, MetricsMode::Quantized8};
    const auto j = nlohmann::json::parse(tradeoffJson({exact, slow}, info));
    EXPECT_EQ(j["format"], "phong-tradeoff");
    EXPECT_EQ(j["scene"], "scenes/a \"b\".json");
    EXPECT_EQ(j["width"], 400);
    EXPECT_EQ(j["metrics"], "8-bit");
    ASSERT_EQ(j["rows"].size(), 2u);
    const auto &r0 = j["rows"][0];
    for (const std::string &column : splitCsv(tradeoffCsvHeader()))
        EXPECT_TRUE(r0.contains(column)) << column;
    EXPECT_EQ(r0["backend"], "cpu");
    EXPECT_TRUE(r0["gpu_ms"].is_null());
    EXPECT_TRUE(r0["segments"].is_null());
    EXPECT_EQ(r0["psnr_db"], "inf");
    EXPECT_EQ(r0["frame_ms"], 12.5);
    EXPECT_EQ(r0["pareto"], true);
    EXPECT_EQ(j["rows"][1]["pareto"], false);  // slower and worse
    EXPECT_TRUE(j["rows"][1]["silhouette"]["rmse"].is_null());
    EXPECT_EQ(j["rows"][1]["label"], "cpu 4spp float");
}
