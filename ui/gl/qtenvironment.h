#pragma once
// Process set-up shared by every executable that starts a Qt GUI application
// (phong-editor, the phong_glbackend module of phong-render, phong-bench).

namespace ui {

/// Gives Qt a private XDG_RUNTIME_DIR (/tmp/runtime-UID, mode 0700) when the environment has
/// none, as under xvfb-run or CI. Without it Qt prints "XDG_RUNTIME_DIR not set" on stderr,
/// which would break the commands' one-line-on-stderr rule. Also fixes glibc's malloc
/// thresholds at their maxima (mmap 32 MiB, trim 64 MiB), so llvmpipe's per-frame buffers do
/// not become mmap/munmap pairs (see qtenvironment.cpp). Call before the QGuiApplication.
void prepareQtEnvironment();

}  // namespace ui
