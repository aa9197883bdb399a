// phong-numerics: how far float evaluation of the shading equation strays from double as each
// parameter is driven towards its extreme (issue 6). For every parameter it sweeps a log grid,
// evaluates a fixed set of sample configurations in both precisions through core::shade, and
// prints, as CSV:
//   parameter,value,max_abs_dev_float_vs_double      (output units: each channel clamped to [0,1])
// then a summary block
//   parameter,first_value_dev_over_1_255,first_value_dev_over_2_255   ("none" if never)
// The sweeps are core::precisionSweeps (core/analysis/precisionsweep.h, shared with `phong-bench
// numerics`). The samples are deterministic (fixed seed), so the output is reproducible. docs/numerics.md
// records the figures. Usage: phong-numerics [--samples N] (default 256 per value).
#include "app/common/commandline.h"
#include "core/analysis/precisionsweep.h"

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace {

const char *const kUsage = "usage: phong-numerics [--samples N]";
constexpr int kMaxSamples = 1000000;

std::string fmt(double x)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

}  // namespace

int main(int argc, char **argv)
{
    int samples = 256;
    cli::Command command("phong-numerics", kUsage);
    command
        .help([] {
            std::printf("%s\n"
                        "Prints CSV: parameter,value,max_abs_dev_float_vs_double, then the first\n"
                        "value of each sweep whose deviation passes 1/255 and 2/255.\n",
                        kUsage);
        })
        .integer("--samples", samples, 1, kMaxSamples);
    if (const std::optional<int> status = command.parse(argc, argv))
        return *status;

    std::vector<std::string> summary;
    std::printf("parameter,value,max_abs_dev_float_vs_double\n");
    for (const core::PrecisionSweep &sw : core::precisionSweeps()) {
        const std::vector<core::SweepPoint> points = core::runFloatSweep(sw, samples);
        for (const core::SweepPoint &p : points)
            std::printf("%s,%s,%s\n", sw.name.c_str(), fmt(p.value).c_str(), fmt(p.maxDeviation).c_str());
        const core::SweepLimits limits = core::firstValuesOver(points);
        summary.push_back(sw.name + "," + (limits.over1 ? fmt(*limits.over1) : "none") + "," +
                          (limits.over2 ? fmt(*limits.over2) : "none"));
    }
    std::printf("\nparameter,first_value_dev_over_1_255,first_value_dev_over_2_255\n");
    for (const std::string &line : summary)
        std::printf("%s\n", line.c_str());
    return 0;
}
