#!/usr/bin/env bash
# The billion-color run (docs/performance.md, "A billion colors"): a 1M-quad torus
# (bench/make_torus.py 1024, with UVs) at R = 32: 1,073,741,824 colors (R^2 per face of a
# closed quad cage) in u8 RGB, 3.22 GB, through every stage of the CLI, each under
# /usr/bin/time -v, with its wall time, peak RSS and exit status in a Markdown table
# (DIR/table.md, appended to on every run).
#
#   bench/billion.sh [--out DIR] [--faces N] [--resolution R] [--limit GIB] [STAGE...]
#     --out DIR        where everything goes (default out/billion)
#     --faces N        torus of N x N quads (default 1024)
#     --resolution R   mesh color resolution (default 32)
#     --texture N      the procedural texture's size (default 16384)
#     --limit GIB      address-space limit of every stage (prlimit --as; default 12): what
#                      the process may map, so its peak RSS stays below it too, and the
#                      stages' memory checks (core/memory.hpp) see it as their budget
#     STAGE...         only these stages (default all, in this order): cage texture new
#                      info sample edit paint pack gl embree crackcheck bake (all but
#                      bake read new's colors; bake writes its own); also newlimit (not
#                      in the default list: `new --scheme catmark`, the fill on the limit
#                      surface, into DIR/newlimit.mcol)
# The environment variable BILLION_GL_OPTIONS adds options to the gl stage's render (e.g.
# "--scheme none": the cage's polygons, for colors of the natural division; "--cells N"),
# BILLION_EMBREE_OPTIONS to the embree stage's (e.g. "--filter trilinear": the mip chain).
# Needs build/bin/meshcolors (scripts/build.sh; the environment variable MESHCOLORS names
# another binary, e.g. a copy that a rebuild cannot change under a long run), oiiotool
# (OpenImageIO's tools) and GNU time. Stages that fail are recorded with their exit status and last message line;
# the script goes on with the others.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

out=out/billion
faces=1024
resolution=32
texture_size=16384
limit_gib=12
stages=()
while [[ $# -gt 0 ]]; do
    case "$1" in
        --out) out=$2; shift 2 ;;
        --faces) faces=$2; shift 2 ;;
        --resolution) resolution=$2; shift 2 ;;
        --texture) texture_size=$2; shift 2 ;;
        --limit) limit_gib=$2; shift 2 ;;
        -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
        -*) echo "billion.sh: unknown option '$1'" >&2; exit 2 ;;
        *) stages+=("$1"); shift ;;
    esac
done
if [[ ${#stages[@]} -eq 0 ]]; then
    stages=(cage texture new info sample edit paint pack gl embree crackcheck bake)
fi
mc=${MESHCOLORS:-build/bin/meshcolors}
[[ -x $mc ]] || { echo "billion.sh: $mc is missing (scripts/build.sh)" >&2; exit 2; }
mkdir -p "$out"
table=$out/table.md
if [[ ! -f $table ]]; then
    {
        echo "| stage | exit | wall | peak RSS | CPU (user + sys) | command |"
        echo "| --- | ---: | ---: | ---: | ---: | --- |"
    } >"$table"
fi
limit=$((limit_gib * 1024 * 1024 * 1024))

# run NAME COMMAND...: under time -v and the address-space limit; a row of the table.
run() {
    local name=$1
    shift
    echo "billion: $name: $*" >&2
    /usr/bin/time -v -o "$out/$name.time" prlimit --as=$limit -- "$@" \
        >"$out/$name.stdout" 2>"$out/$name.stderr"
    local status=$?
    local wall rss user sys
    wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$out/$name.time")
    rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$out/$name.time")
    user=$(sed -n 's/.*User time (seconds): //p' "$out/$name.time")
    sys=$(sed -n 's/.*System time (seconds): //p' "$out/$name.time")
    local note=""
    if [[ $status -ne 0 ]]; then
        note=" — $(grep -v '%$' "$out/$name.stderr" | tail -n 1 | sed 's/|/\\|/g')"
    fi
    printf '| %s | %s | %s | %s MiB | %.0f s | `%s`%s |\n' "$name" "$status" "$wall" \
        "$((rss / 1024))" "$(echo "${user:-0} + ${sys:-0}" | bc)" "$*" "$note" >>"$table"
    echo "billion: $name: exit $status, $wall, peak RSS $((rss / 1024)) MiB" >&2
    return 0
}

cage=$out/torus.obj
tex=$out/texture.tx
colors=$out/new.mcol
baked=$out/baked.mcol
for stage in "${stages[@]}"; do
    case "$stage" in
        cage) run cage python3 bench/make_torus.py "$faces" "$cage" --uvs ;;
        # A cheap procedural texture: oiiotool's checker pattern, written as a tiled,
        # mip-mapped 8-bit texture (what OIIO's TextureSystem reads best).
        texture)
            run texture oiiotool --pattern "checker:width=512:height=512:color1=0.9,0.35,0.1:color2=0.1,0.45,0.8" \
                "${texture_size}x${texture_size}" 3 -d uint8 -otex "$tex" ;;
        new)
            run new "$mc" new "$cage" --resolution "$resolution" --fill checker --out "$colors" ;;
        # The fill on the Catmull-Clark limit surface (positions chunk by chunk): 'quads'
        # colors, deleted once measured (3.2 GB).
        newlimit)
            run newlimit "$mc" new "$cage" --scheme catmark --resolution "$resolution" \
                --fill checker --out "$out/newlimit.mcol"
            rm -f "$out/newlimit.mcol" ;;
        info) run info "$mc" info "$cage" --colors "$colors" ;;
        sample)
            python3 - "$faces" "$out/points.txt" <<'PY'
import random, sys
n, path = int(sys.argv[1]), sys.argv[2]
random.seed(1)
with open(path, "w") as f:
    for _ in range(100000):
        f.write(f"{random.randrange(n * n)} {random.random():.6f} {random.random():.6f}\n")
PY
            run sample "$mc" sample "$colors" --cage "$cage" --at "$out/points.txt" ;;
        edit)
            run edit "$mc" edit "$colors" --cage "$cage" --op subdivide-faces --faces 0-15 \
                --out-cage "$out/edited.obj" --out "$out/edited.mcol" ;;
        paint)
            # One stamp and a stroke of 30 stamps along the outer equator (radius 3);
            # the JSON report (stdout) has the index's and the painting's times.
            printf '%s\n' "stamp 3 0 0 0.05 1 1 0" \
                "stroke 0.05 0.5 0 1 0 : 3 0 0  2.906737 0.742212 0" >"$out/strokes.txt"
            run paint "$mc" paint "$colors" --cage "$cage" --scheme none \
                --strokes "$out/strokes.txt" --out "$out/painted.mcol" --json ;;
        bake)
            run bake "$mc" bake "$cage" --texture "$tex" --resolution "$resolution" \
                --max-colors 4000000000 --out "$baked" ;;
        pack) run pack "$mc" pack "$colors" --cage "$cage" --out "$out/atlas" ;;
        gl)
            # shellcheck disable=SC2086 # BILLION_GL_OPTIONS: words of options
            run gl "$mc" render "$cage" --colors "$colors" --backend gl --size 1024x1024 \
                --filter trilinear ${BILLION_GL_OPTIONS:-} --out "$out/gl.png" ;;
        # Embree's subdivision geometry tessellates every face as it builds the scene, about
        # 1.3 kB per face and 32-48 bytes per grid point: at the default level 16 (289 points
        # a face) 11-16 GB for 1M faces, which does not fit (render refuses it before
        # building). Level 2 (9 points, 1.8 GB) is finer than the image: 1M faces on 1024^2
        # pixels.
        embree)
            # shellcheck disable=SC2086 # BILLION_EMBREE_OPTIONS: words of options
            run embree "$mc" render "$cage" --scheme catmark --colors "$colors" --size 1024x1024 \
                --tessellation 2 ${BILLION_EMBREE_OPTIONS:-} --out "$out/embree.png" ;;
        # The displacement: the colors' first channel, the geometric test of the 2M edges
        # and 4 views at 256² of a scene tessellated at level 2 per cage edge.
        crackcheck)
            run crackcheck "$mc" crackcheck "$cage" --scheme catmark --displacement "$colors" \
                --scale 0.01 --tessellation 2 --views 4 --size 256 --json ;;
        *) echo "billion.sh: unknown stage '$stage'" >&2; exit 2 ;;
    esac
done
cat "$table"
