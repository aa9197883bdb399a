#pragma once
// `phong-bench interact`: the editor's real frame. Opens the real MainWindow, drives an α
// slider drag and a camera orbit through real input events and times the frames at the swap.

/// Runs `phong-bench interact [SCENE] [--size WxH] [--maximized] [--gesture alpha|orbit|both|light|undo|all]
/// [--seconds S] [--warmup S] [--input-hz N]` with the arguments of main() (argv[0] the program,
/// argv[1] "interact"). SCENE is a phong-scene v1 file or :default (the default). Each gesture is
/// a mouse drag sent through Qt's window-system entry point (QTest on the QWindow, the path
/// the xcb platform's own events take) at `input-hz` moves a second: on the Material panel's α
/// slider handle, a left drag in the viewport (an orbit), a drag of the first light gizmo in view
/// (light: its shadow maps redrawn every frame), and Ctrl+Z after a light move (undo: the time
/// from the key to the swap of the first frame after it). Every frame is timed when its
/// buffer swap returns (the viewport's frameSwapped), and every move's latency is the time from
/// its delivery to the swap of the first frame after it. Prints one JSON line:
///   {"window":"WxH","view":"WxH","viewport":"widget","alpha":{...},"orbit":{...}}
/// with per gesture frames, interval_ms_median, interval_ms_p95, latency_ms_median,
/// latency_ms_p95, inputs, and what the gesture changed (alpha_from/alpha_to, orbit_deg).
/// Exit status: 0 success, 1 a gesture drew no frame or changed nothing, 2 bad input or
/// arguments, 3 no OpenGL 3.3 context (e.g. no display).
int runInteractBench(int argc, char **argv);
