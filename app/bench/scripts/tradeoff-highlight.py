#!/usr/bin/env python3
"""tradeoff-highlight.py PHONG_RENDER [ALPHA] [WxH] — how much of a specular highlight each
interpolation keeps (docs/tradeoff.md), run by `make bench-tradeoff` (needs a display for the GL
backend). A specular-only sphere (ka = kd = 0, ks = 1, black background, the default scene's
camera and light) through `--backend gl` at 16–128 segments, flat, Gouraud and Phong, against
the exact `--backend cpu`; prints per case, as CSV: energy kept (Σ GL / Σ reference, red
channel), peak kept, the largest error in 8-bit steps, and the share of the reference's
highlight pixels (> 10 % of its peak) off by more than 2 steps."""
import json, os, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peerscenes  # noqa: E402  (its PNG reader)


def read_png(path):
    """The red channel in 8-bit steps (the highlight is white)."""
    return [int(round(255 * v)) for v in peerscenes.read_png(path)[2][0::3]]

def scene(alpha, interp, segments):
    return {"format": "phong-scene", "version": 1,
            "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovYDeg": 45},
            "background": [0, 0, 0], "shading": {"reflection": "phong", "interpolation": interp},
            "output": {"encoding": "direct"},
            "lights": [{"type": "point", "name": "key", "intensity": [1, 1, 1], "position": [2, 2, 3]}],
            "objects": [{"name": "ball", "geometry": {"builtin": "sphere", "segments": segments},
                         "material": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [1, 1, 1], "shininess": alpha}}]}

def render(exe, alpha, interp, segments, backend, size, tmp):
    sp, out = os.path.join(tmp, 's.json'), os.path.join(tmp, 'o.png')
    json.dump(scene(alpha, interp, segments), open(sp, 'w'))
    subprocess.run([exe, sp, '-o', out, '--size', size, '--backend', backend], check=True,
                   stderr=subprocess.DEVNULL)
    return read_png(out)

def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) >= 2 else 2)
    exe = sys.argv[1]
    alpha = float(sys.argv[2]) if len(sys.argv) > 2 else 100.0
    size = sys.argv[3] if len(sys.argv) > 3 else '800x600'
    with tempfile.TemporaryDirectory() as tmp:
        ref = render(exe, alpha, 'phong', 64, 'cpu', size, tmp)
        peak = max(ref)
        hl = [i for i, v in enumerate(ref) if v > 0.1 * peak]
        print(f'alpha {alpha}, {size}: reference peak {peak}/255, {len(hl)} highlight pixels')
        print('interpolation,segments,energy_kept_pct,peak_kept_pct,max_err_steps,over2_of_highlight_pct')
        for interp in ('flat', 'gouraud', 'phong'):
            for seg in (16, 32, 64, 128):
                img = render(exe, alpha, interp, seg, 'gl', size, tmp)
                energy = 100.0 * sum(img) / sum(ref)
                over2 = 100.0 * sum(1 for i in hl if abs(img[i] - ref[i]) > 2) / len(hl)
                maxerr = max(abs(a - b) for a, b in zip(img, ref))
                print(f'{interp},{seg},{energy:.1f},{100.0 * max(img) / peak:.1f},{maxerr},{over2:.1f}')

main()
