#!/usr/bin/env python3
"""How much of a specular highlight each interpolation keeps (docs/tradeoff.md).

Renders a specular-only sphere (ka = kd = 0, ks = 1, black background, one point light, the
default scene's camera and light) with phong-render's GL backend at several sphere segments
and interpolations, and the exact CPU renderer once, then compares the 8-bit images:
  energy kept  = sum of the GL image's red channel / the reference's (the highlight's light),
  peak kept    = brightest GL pixel / brightest reference pixel,
  max_err      = largest |GL - reference| in 8-bit steps,
  over2        = share of the reference's highlight pixels (> 10 % of its peak) off by > 2 steps.
Usage (under Xvfb): app/bench/scripts/tradeoff-highlight.py BUILD/bin/phong-render [ALPHA] [WxH]
Needs only the Python standard library (a minimal PNG reader below)."""
import json, os, struct, subprocess, sys, tempfile, zlib

def read_png(path):
    data = open(path, 'rb').read()
    assert data[:8] == b'\x89PNG\r\n\x1a\n', path
    pos, idat, w = 8, b'', 0
    while pos < len(data):
        n, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b'IHDR':
            w, h, depth, ctype = struct.unpack('>IIBB', body[:10])
            assert depth == 8 and ctype in (2, 6), 'only 8-bit RGB/RGBA'
            bpp = 3 if ctype == 2 else 4
        elif kind == b'IDAT':
            idat += body
        pos += 12 + n
    raw, stride = zlib.decompress(idat), w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], (prev[i - bpp] if i >= bpp else 0)
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line[0::bpp]); prev = line  # red channel (the highlight is white)
    return [v for r in rows for v in r]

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
