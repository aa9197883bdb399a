#pragma once
// phong-bench numerics --out DIR [--samples N] [--size WxH]
// The GLSL measured against double (issue 6, docs/numerics.md "GLSL"): for each sweep of
// core::precisionSweeps (alpha, distance, distance_c_scaled, intensity, cutoff,
// cutoff_180_minus, exponent, grazing_light, grazing_view) and each of its values, a small
// scene that puts the parameter's effect in every pixel is drawn by ui::GlRenderer
// (renderToImage, float framebuffer) and by core::renderCpu in double; the largest per-channel
// difference over the pixels both cover (pixels within 1 % of a cone's edge left out, as in the
// C++ sweep) is the GLSL deviation. The C++ float deviation of the same sweep value
// (core::runFloatSweep, N samples, default 256) is recorded next to it.
// Writes DIR/numerics-gl.csv:
//   parameter,value,max_abs_dev_glsl_vs_double,max_abs_dev_cpp_float_vs_double
// then a blank line and
//   parameter,glsl_first_over_1_255,glsl_first_over_2_255,cpp_first_over_1_255,cpp_first_over_2_255
// ("none" if never), and DIR/numerics.png (one panel per sweep, log-log, both curves, the
// 1/255 and 2/255 lines). Exit 0 on success, 2 usage, 3 no GL context, 4 cannot write.

namespace bench {

/// argv[1] is "numerics"; parses the rest itself.
int runNumericsBench(int argc, char **argv);

}  // namespace bench
