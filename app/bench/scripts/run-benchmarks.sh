#!/usr/bin/env bash
# run-benchmarks.sh BUILD_DIR — the frame-time benchmarks of docs/performance.md, the first step
# of `make bench`, all under one X server (Xvfb when there is no DISPLAY), offscreen, 800x600.
# Sections: 1 glmark2 shading=phong against `phong-bench frame` on the matched cat (wall; CPU per
# frame, llvmpipe on one thread); 2 specialised variant against the uber shader; 3 1, 4 and 16
# lights against glmark2 num-lights=N; 4 compile time of a new variant; 5 the CPU renderer at 1,
# 4, 16 lights; 6 editor start-up and peak RSS; 7 the editor's real frame (phong-bench interact:
# α drag, orbit, light move, undo; widget, native, and native at full size while moving); 8
# instructions per frame (frame-instructions.py, valgrind). Prints rounds, medians and ratios.
# Environment: ROUNDS (5), FRAMES (300), GLMARK2_DURATION (4), LIGHT_ROUNDS (5), IROUNDS (3),
# ISECONDS (4), SKIP_CPU_TIME=1, SECTIONS ("1 2 3 4 5 6 7 8").
set -euo pipefail

if [[ $# -lt 1 || "$1" == "-h" || "$1" == "--help" ]]; then
    sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'
    [[ $# -lt 1 ]] && exit 2 || exit 0
fi

BUILD_DIR=$(cd "$1" && pwd)
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
BENCH="$BUILD_DIR/bin/phong-bench"
ROUNDS=${ROUNDS:-5}
FRAMES=${FRAMES:-300}
DURATION=${GLMARK2_DURATION:-4}
SIZE=800x600
# glmark2 turns the cat at 36°/s: 0° → 36·DURATION° over a run; ours sweeps the same angles.
TURN=$((36 * DURATION))

if [[ ! -x "$BENCH" ]]; then
    echo "run-benchmarks.sh: $BENCH not found (build with PHONG_BUILD_UI=ON first)" >&2
    exit 2
fi
if ! command -v glmark2 >/dev/null; then
    echo "run-benchmarks.sh: glmark2 not found (Debian packages glmark2-x11 glmark2-data)" >&2
    exit 2
fi
# One X server for every run, so both programs see the same display and the same load.
if [[ -z "${DISPLAY:-}" ]]; then
    exec xvfb-run -a -s "-screen 0 1920x1080x24" bash "$0" "$@"
fi

# median of the numbers on stdin
median() {
    sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2];
                                           else printf "%.4f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
want() { [[ " ${SECTIONS:-1 2 3 4 5 6 7 8} " == *" $1 "* ]]; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "nan" }'; }

# glmark2 frame time in ms (FrameTime = 1000 / FPS over the run); extra scene options in $1.
glmark2_ms() {
    glmark2 --off-screen --size "$SIZE" -b "shading:shading=phong${1:-}:duration=$DURATION" 2>&1 |
        grep -oE 'FrameTime: [0-9.]+' | awk '{ print $2 }'
}
# phong-bench frame: prints "WALL GPU VARIANT" (medians over the timed frames).
ours() {
    "$BENCH" frame "$@" --size "$SIZE" --frames "$FRAMES" 2>/dev/null |
        sed -E 's/.*"gpu_ms_median":([^,]*),"wall_ms_median":([^,]*),"variant":"([^"]*)".*/\2 \1 \3/'
}

echo "== machine"
echo "date:     $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "cpu:      $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
echo "gl:       $(glxinfo -B 2>/dev/null | grep -m1 'OpenGL renderer' | cut -d: -f2 | sed 's/^ //')"
echo "glmark2:  $(dpkg-query -W -f='${Version}' glmark2-x11 2>/dev/null || echo unknown)"
echo "load:     $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at start"
echo "settings: ROUNDS=$ROUNDS FRAMES=$FRAMES GLMARK2_DURATION=$DURATION (our --turn $TURN) size $SIZE"
echo

scene1="$HERE/../configs/glmark2-shading.json"

# The floor of both programs: the same draw with no lighting work. glmark2's from a copy of its
# data folder whose light-phong.frag returns a constant colour (glmark2 --data-path); ours
# from the ambient term view (the lighting compiles away, culling stays).
FLOOR_DATA=$(mktemp -d)
trap 'rm -rf "$FLOOR_DATA"' EXIT
cp -r /usr/share/glmark2/. "$FLOOR_DATA/"
cat > "$FLOOR_DATA/shaders/light-phong.frag" <<'GLSL'
varying vec3 vertex_normal;
varying vec4 vertex_position;
vec4 compute_color(vec4 light_position, vec4 diffuse_light_color) { return vec4(0.02, 0.02, 0.2, 1.0); }
void main(void)
{
$DO_LIGHTS$
}
GLSL
glmark2_floor_ms() {
    glmark2 --data-path "$FLOOR_DATA" --off-screen --size "$SIZE" -b "shading:shading=phong:duration=$DURATION" 2>&1 |
        grep -oE 'FrameTime: [0-9.]+' | awk '{ print $2 }'
}

if want 1; then
echo "== 1. glmark2 shading=phong vs phong-bench frame $(basename "$scene1"), wall clock, $ROUNDS rounds"
echo "   (floor: no lighting work at all, glmark2 with a constant-colour shader, ours the ambient term)"
g=(); gf=(); o=(); of=(); og=(); on=(); oa=(); variant=
for ((r = 1; r <= ROUNDS; ++r)); do
    # Alternate the order so that a drift in the machine's load favours neither.
    if ((r % 2)); then gm=$(glmark2_ms); gfl=$(glmark2_floor_ms); fi
    read -r w gpu variant < <(ours "$scene1" --turn "$TURN")
    read -r wf _ _ < <(ours "$scene1")
    read -r wn _ _ < <(ours "$scene1" --turn "$TURN" --no-cull)
    read -r wa _ _ < <(ours "$scene1" --turn "$TURN" --term ambient)
    if ((r % 2 == 0)); then gm=$(glmark2_ms); gfl=$(glmark2_floor_ms); fi
    g+=("$gm"); gf+=("$gfl"); o+=("$w"); og+=("$gpu"); of+=("$wf"); on+=("$wn"); oa+=("$wa")
    echo "round $r: glmark2 ${gm} ms (floor ${gfl}) | ours turning ${w} ms (gpu query ${gpu} ms) |" \
         "fixed angle ${wf} ms | no culling ${wn} ms | floor ${wa} ms"
done
gmed=$(printf '%s\n' "${g[@]}" | median)
gfmed=$(printf '%s\n' "${gf[@]}" | median)
omed=$(printf '%s\n' "${o[@]}" | median)
ofmed=$(printf '%s\n' "${of[@]}" | median)
ogmed=$(printf '%s\n' "${og[@]}" | median)
onmed=$(printf '%s\n' "${on[@]}" | median)
oamed=$(printf '%s\n' "${oa[@]}" | median)
echo "median: glmark2 $gmed ms; ours turning $omed ms (ratio $(ratio "$omed" "$gmed"), target <= 0.80);" \
     "ours fixed angle $ofmed ms (ratio $(ratio "$ofmed" "$gmed")); gpu query $ogmed ms; variant $variant"
echo "median: no culling $onmed ms (ratio $(ratio "$onmed" "$gmed")); floors: glmark2 $gfmed ms" \
     "(ratio $(ratio "$gfmed" "$gmed")), ours $oamed ms (ratio $(ratio "$oamed" "$gmed"))"
echo

if [[ "${SKIP_CPU_TIME:-0}" != 1 ]]; then
    echo "== 1b. the same pair as CPU time per frame, single-threaded llvmpipe (LP_NUM_THREADS=0)"
    echo "   (difference of a short and a long run divided by the difference in frames, so start-up"
    echo "    cancels; CPU time does not count the time a busy machine leaves a process waiting)"
    cpu_s() { local TIMEFORMAT='%U %S'; { time "$@" >/dev/null 2>&1; } 2>&1 | awk '{ print $1 + $2 }'; }
    glmark2_frames() { # duration -> "frames cpu_seconds"
        local out t
        t=$( { TIMEFORMAT='%U %S'; time LP_NUM_THREADS=0 glmark2 --off-screen --size "$SIZE" \
                 -b "shading:shading=phong:duration=$1" > /tmp/phong-bench-glmark2.$$ 2>&1; } 2>&1 |
             awk '{ print $1 + $2 }')
        out=$(grep -oE 'FPS: [0-9]+' /tmp/phong-bench-glmark2.$$ | awk '{ print $2 }')
        rm -f /tmp/phong-bench-glmark2.$$
        echo "$((out * $1)) $t"
    }
    gc=(); oc=()
    for ((r = 1; r <= 3; ++r)); do
        read -r f1 c1 < <(glmark2_frames 2)
        read -r f2 c2 < <(glmark2_frames 6)
        gcpu=$(awk -v a="$c1" -v b="$c2" -v fa="$f1" -v fb="$f2" 'BEGIN { printf "%.3f", 1000 * (b - a) / (fb - fa) }')
        c1=$(LP_NUM_THREADS=0 cpu_s "$BENCH" frame "$scene1" --size "$SIZE" --turn "$TURN" --frames 100 --warmup 5)
        c2=$(LP_NUM_THREADS=0 cpu_s "$BENCH" frame "$scene1" --size "$SIZE" --turn "$TURN" --frames 400 --warmup 5)
        ocpu=$(awk -v a="$c1" -v b="$c2" 'BEGIN { printf "%.3f", 1000 * (b - a) / 300 }')
        gc+=("$gcpu"); oc+=("$ocpu")
        echo "round $r: glmark2 $gcpu ms/frame | ours turning $ocpu ms/frame"
    done
    gcm=$(printf '%s\n' "${gc[@]}" | median)
    ocm=$(printf '%s\n' "${oc[@]}" | median)
    echo "median: glmark2 $gcm ms/frame; ours $ocm ms/frame (ratio $(ratio "$ocm" "$gcm"))"
    echo
fi

fi
if want 2; then
echo "== 2. specialised variant vs uber shader, $(basename "$scene1") (fixed angle), $ROUNDS rounds"
s=(); u=(); sv=; uv=
for ((r = 1; r <= ROUNDS; ++r)); do
    if ((r % 2)); then
        read -r ws _ sv < <(ours "$scene1"); read -r wu _ uv < <(ours "$scene1" --uber)
    else
        read -r wu _ uv < <(ours "$scene1" --uber); read -r ws _ sv < <(ours "$scene1")
    fi
    s+=("$ws"); u+=("$wu")
    echo "round $r: specialised $ws ms | uber $wu ms"
done
smed=$(printf '%s\n' "${s[@]}" | median)
umed=$(printf '%s\n' "${u[@]}" | median)
echo "median: specialised $smed ms ($sv); uber $umed ms ($uv); uber/specialised $(ratio "$umed" "$smed") (target >= 1.5)"
echo

fi
if want 3; then
L3=${LIGHT_ROUNDS:-5}
echo "== 3. lights: 1, 4, 16 point lights (glmark2 num-lights=N), turning, $L3 rounds each (100 frames)"
echo "   (ours: lights and material baked into the program as GLSL const, the default; no-bake:"
echo "   the same program reading them as uniforms; the order within a round alternates;"
echo "   paired: the median of each round's ours/glmark2, which a drift in load between rounds"
echo "   cannot move)"
declare -A GL_MED OURS_MED
for n in 1 4 16; do
    if ((n == 1)); then scene="$scene1"; else scene="$HERE/../configs/glmark2-shading-lights$n.json"; fi
    g=(); o=(); nb=(); u=(); pr=(); ov=; uv=
    for ((r = 1; r <= L3; ++r)); do
        if ((r % 2)); then
            g+=("$(glmark2_ms ":num-lights=$n")")
            read -r w _ ov < <(FRAMES=100 ours "$scene" --turn "$TURN")
            read -r wn _ _ < <(FRAMES=100 ours "$scene" --turn "$TURN" --no-bake)
        else
            read -r wn _ _ < <(FRAMES=100 ours "$scene" --turn "$TURN" --no-bake)
            read -r w _ ov < <(FRAMES=100 ours "$scene" --turn "$TURN")
            g+=("$(glmark2_ms ":num-lights=$n")")
        fi
        read -r wu _ uv < <(FRAMES=100 ours "$scene" --turn "$TURN" --uber)
        o+=("$w"); nb+=("$wn"); u+=("$wu"); pr+=("$(ratio "$w" "${g[-1]}")")
    done
    prmed=$(printf '%s\n' "${pr[@]}" | median)
    gmed=$(printf '%s\n' "${g[@]}" | median)
    omed=$(printf '%s\n' "${o[@]}" | median)
    nbmed=$(printf '%s\n' "${nb[@]}" | median)
    umed=$(printf '%s\n' "${u[@]}" | median)
    GL_MED[$n]=$gmed; OURS_MED[$n]=$omed
    echo "lights $n: glmark2 $gmed ms; ours $omed ms (ratio $(ratio "$omed" "$gmed"), target <= 1.00;" \
         "paired $prmed, rounds ${pr[*]});" \
         "no-bake $nbmed ms (ratio $(ratio "$nbmed" "$gmed")); uber $umed ms" \
         "(uber/specialised $(ratio "$umed" "$omed")); variant $ov; uber $uv"
done
# Per light: the slope from 1 to 16 lights, (t16 − t1) / 15.
gl_per=$(awk -v a="${GL_MED[16]}" -v b="${GL_MED[1]}" 'BEGIN { printf "%.4f", (a - b) / 15 }')
ours_per=$(awk -v a="${OURS_MED[16]}" -v b="${OURS_MED[1]}" 'BEGIN { printf "%.4f", (a - b) / 15 }')
echo "per light (1 -> 16): glmark2 $gl_per ms; ours $ours_per ms (ratio $(ratio "$ours_per" "$gl_per"), target <= 1.10)"
echo

fi
if want 4; then
echo "== 4. compile + first draw (llvmpipe JIT) of a new variant, ms (phong-bench frame's first frame)"
for args in "$scene1" "$scene1 --uber" "$HERE/../configs/glmark2-shading-lights16.json" "$HERE/../configs/glmark2-shading-lights16.json --uber"; do
    # shellcheck disable=SC2086
    first=$("$BENCH" frame $args --size "$SIZE" --frames 1 --warmup 0 2>&1 >/dev/null |
            grep -oE 'first frame \(compile\) [0-9.]+' | awk '{ print $4 }')
    echo "$(basename "${args%% *}")${args#*.json}: ${first} ms"
done
echo

fi
if want 5; then
echo "== 5. CPU renderer (phong-render --backend cpu), 1, 4, 16 point lights, CPU seconds, median of 3"
RENDER="$BUILD_DIR/bin/phong-render"
cpu_of() { local TIMEFORMAT='%U %S'; { time "$@" >/dev/null 2>&1; } 2>&1 | awk '{ printf "%.3f\n", $1 + $2 }'; }
for n in 1 4 16; do
    if ((n == 1)); then scene="$scene1"; else scene="$HERE/../configs/glmark2-shading-lights$n.json"; fi
    c=()
    for ((r = 1; r <= 3; ++r)); do
        c+=("$(cpu_of "$RENDER" "$scene" -o "/tmp/phong-bench-cpu.$$.png" --backend cpu)")
    done
    rm -f "/tmp/phong-bench-cpu.$$.png"
    echo "lights $n: $(printf '%s\n' "${c[@]}" | median) s CPU (user + sys, whole command)"
done
echo

fi
if want 6; then
echo "== 6. editor start-up to first frame, peak RSS, default scene (PHONG_MEASURE_STARTUP=exit), 3 runs"
EDITOR="$BUILD_DIR/bin/phong-editor"
if [[ -x /usr/bin/time && -x "$EDITOR" ]]; then
    for ((r = 1; r <= 3; ++r)); do
        PHONG_MEASURE_STARTUP=exit /usr/bin/time -v "$EDITOR" > /dev/null 2> "/tmp/phong-bench-editor.$$"
        echo "run $r: $(grep -oE 'startup to first frame: [0-9.]+ ms' "/tmp/phong-bench-editor.$$");" \
             "peak RSS $(grep -oE 'Maximum resident set size \(kbytes\): [0-9]+' "/tmp/phong-bench-editor.$$" |
                         awk '{ print $NF }') kB"
    done
    rm -f "/tmp/phong-bench-editor.$$"
else
    echo "skipped: needs /usr/bin/time (Debian package time) and $EDITOR"
fi
echo
fi
if want 7; then
IROUNDS=${IROUNDS:-3}
ISECONDS=${ISECONDS:-4}
echo "== 7. the editor's real frame: phong-bench interact --maximized (1920x1080), $IROUNDS rounds," \
     "widget, native and native-full (--reduced-while-moving off) interleaved (order flips each" \
     "round), median of the rounds' medians"
IOUT="/tmp/phong-bench-interact.$$"
: > "$IOUT"
for scene in :default "$HERE/../configs/interact-soft-spot.json" "$HERE/../configs/interact-lights16.json"; do
    gestures=both
    [[ $scene == *soft-spot* ]] && gestures=all
    for ((r = 1; r <= IROUNDS; ++r)); do
        hosts=(widget native native-full)
        ((r % 2 == 0)) && hosts=(native-full native widget)
        for h in "${hosts[@]}"; do
            reduced=on
            [[ $h == native-full ]] && reduced=off
            line=$("$BENCH" interact "$scene" --maximized --viewport "${h%-full}" --reduced-while-moving "$reduced" \
                   --seconds "$ISECONDS" --gesture "$gestures" 2>/dev/null || true)
            echo "$(basename "$scene") $h $line" >> "$IOUT"
        done
    done
done
python3 - "$IOUT" <<'PY'
import json, statistics, sys
rows, undo = {}, {}
for line in open(sys.argv[1]):
    scene, host, text = line.split(' ', 2)
    try:
        run = json.loads(text)
    except ValueError:
        print(f"{scene} {host}: a run failed"); continue
    for gesture in ('alpha', 'orbit', 'light'):
        if gesture in run:
            rows.setdefault((scene, gesture, host), []).append(run[gesture])
    if 'undo' in run:
        undo.setdefault((scene, host), []).append(run['undo'])
print(f"{'scene':<24} {'gesture':<6} {'viewport':<11} {'interval median':>15} {'p95':>7} {'latency median':>14} {'p95':>7}"
      f" {'CPU/frame':>10}  runs")
for (scene, gesture, host), runs in sorted(rows.items()):
    m = lambda k: statistics.median(g[k] for g in runs if g[k] is not None)
    print(f"{scene:<24} {gesture:<6} {host:<11} {m('interval_ms_median'):>12.1f} ms {m('interval_ms_p95'):>7.1f}"
          f" {m('latency_ms_median'):>11.1f} ms {m('latency_ms_p95'):>7.1f} {m('cpu_ms_per_frame'):>7.1f} ms  {len(runs)}")
for (scene, host), runs in sorted(undo.items()):
    m = lambda k: statistics.median(u[k] for u in runs if u[k] is not None)
    print(f"{scene:<24} undo   {host:<11} key to swap median {m('latency_ms_median'):.1f} ms, p95 {m('latency_ms_p95'):.1f},"
          f" CPU {m('cpu_ms_per_undo'):.1f} ms  {len(runs)}")
PY
rm -f "$IOUT"
echo
fi
if want 8; then
if command -v valgrind >/dev/null; then
    python3 "$HERE/frame-instructions.py" "$BUILD_DIR"
else
    echo "== 8. skipped: valgrind not found (Debian package valgrind; make bench installs it)"
fi
echo
fi
echo "load:     $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at end"
