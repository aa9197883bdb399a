#pragma once
// Start-up instrumentation of the editor (docs/performance.md "editor start-up"): kept out of
// the renderer, called by the Viewport after its first frame.

namespace ui {

/// PHONG_MEASURE_STARTUP=1: after the process's first frame in a window (the editor's first
/// paintGL, after glFinish), print "startup to first frame: X ms" to stderr (the time since
/// the kernel started the process); =exit also quits the application then (so /usr/bin/time
/// -v reports the peak RSS of start-up and one frame). Unset: nothing. Only the first call
/// of a process counts.
void reportStartupOnce();

}  // namespace ui
