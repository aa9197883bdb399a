#pragma once
// The ABI between phong-render (which links no Qt and no GL) and the phong_glbackend module
// that it dlopen()s for `--backend gl`. Both are built together, so C++ types may cross.
#include "core/model/image.h"
#include "core/model/scene.h"

#include <string>

/// Exit-status style results, as CONTRACT §3.
enum PhongGlStatus { PhongGlOk = 0, PhongGlBadInput = 2, PhongGlNoContext = 3 };

extern "C" {
/// Can an OpenGL 3.3 core context be made here? (Creates a QGuiApplication on first use.)
int phongGlAvailable(std::string *rendererName);
/// Renders `scene` (its files relative to `sceneDir`) at width×height with `samples`× MSAA
/// through the editor's renderer into an offscreen framebuffer; fills `out`.
int phongGlRender(const core::Scene *scene, const char *sceneDir, int width, int height, int samples,
                  core::Image *out, std::string *error);
}
using PhongGlAvailableFn = int (*)(std::string *);
using PhongGlRenderFn = int (*)(const core::Scene *, const char *, int, int, int, core::Image *,
                                std::string *);
