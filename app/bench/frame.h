#pragma once
// `phong-bench frame`: the GPU frame time of one scene through the editor's GlRenderer.

/// Runs `phong-bench frame SCENE [--size WxH] [--frames N] [--warmup N] [--uber]
/// [--uber-lights N] [--turn DEG] [--target rgba8|rgba32f]` with the arguments of main()
/// (argv[0] the program, argv[1] "frame"). Draws SCENE into an offscreen framebuffer of
/// --size (default 800x600) with an OpenGL 3.3 core context (Qt xcb platform), `warmup`
/// untimed frames (default 20, which also compile the program), then `frames` timed frames
/// (default 200), each bracketed by a GL_TIME_ELAPSED query and by the wall clock up to the end
/// of glFinish. Prints one JSON line
///   {"frames":N,"gpu_ms_median":G,"wall_ms_median":W,"variant":"NAME"}
/// with the medians over the timed frames and core::VariantKey::name() of the program used.
/// Exit status: 0 success, 1 a frame failed to render, 2 bad input or arguments (one line on
/// stderr), 3 no OpenGL 3.3 context (e.g. no display).
int runFrameBench(int argc, char **argv);
