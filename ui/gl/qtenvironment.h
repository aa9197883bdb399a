#pragma once
// Process set-up shared by every executable that starts a Qt GUI application
// (phong-editor, the phong_glbackend module of phong-render, phong-bench).

namespace ui {

/// Gives Qt a private XDG_RUNTIME_DIR (/tmp/runtime-UID, mode 0700) when the environment has
/// none, as under xvfb-run or CI. Without it Qt prints "XDG_RUNTIME_DIR not set" on stderr,
/// which would break the commands' one-line-on-stderr rule. Call before the QGuiApplication.
void prepareQtEnvironment();

} // namespace ui
