#!/usr/bin/env bash
# The main job: installs what is missing, builds (scripts/build.sh), then runs the
# `meshcolors` command on a bundled cage and writes its results and a report under out/.
#
#   scripts/main.sh [--cage FILE] [--resolution R] [--quiet]
#     --cage FILE       cage to work on (default data/opensubdiv-shapes/catmark_car.obj)
#     --resolution R    face resolution (default 8)
#     --quiet           less output
#
# Writes (NAME = the cage's file name without extension and scheme prefix, e.g. car):
#   out/NAME-info.json       meshcolors info CAGE --resolution R --json
#   out/NAME.mcol            meshcolors new CAGE --resolution R --fill checker --out ...
#   out/NAME-new.txt         what `new` printed
#   out/NAME-colors.txt      meshcolors info CAGE --colors out/NAME.mcol
#   out/NAME-points.txt      the sample points (face u v)
#   out/NAME-samples.txt     meshcolors sample out/NAME.mcol --cage CAGE --at out/NAME-points.txt
#   out/NAME-edge-*.txt      points on shared edges seen from both faces, sampled from
#                            out/NAME-position.mcol (--fill position): continuity check
#   out/cow.mcol, out/cow-bake.json      the spot cow's texture baked (cage UVs)
#   out/cow-unbaked.png, out/cow-diff.png  baked back into a texture, and |difference| x 4
#   out/cow-loop*.{mcol,json,png}        the same through the Loop limit surface's UVs
#   out/cow-atlas/, out/cow-pack.json     mesh color texture levels and statistics
#   out/cow-export/cow.{obj,mtl,png,glb}, out/cow-export-{obj,glb}.json  the same mesh colors
#                                        as OBJ + MTL + PNG and glTF binary (export)
#   out/cow-gl-{meshcolors,texture}-{close,far}.png  GL renders, mesh colors vs 2D texture
#   out/cow-height.{mcol,exr}           a height field: noise mesh colors, and unbaked
#   out/cow-noise-height.{exr,mcol}     another: a noise texture, and baked
#   out/righthanded-height.mcol         noise mesh colors on catmark_righthanded
#   out/cracks-{cow,cow-noise}-{meshcolors,texture}.{json,png},
#   out/cracks-righthanded-meshcolors.{json,png}  crack reports and images
#                                        (crackcheck exit 1 on mesh colors fails the job)
#   out/cow-embree-displaced.png         Embree render, displaced by mesh colors
#   out/cow-painted.mcol, out/cow-paint.json  data/paint/cow-strokes.txt painted onto the
#                                        baked cow (Loop limit surface)
#   out/cow-gl-painted-close.png         GL render of it (before: cow-gl-meshcolors-close)
#   out/nurbs-*                          NURBS (data/nurbs: sphere, torus, bracket): info,
#                                        the torus baked from its unbaked texture, GL and
#                                        Embree renders, crack checks of all three (the
#                                        open bracket: the geometric test on its shared edges)
#   out/report.md            all of the above, with the commands and timings, and the
#                            command that made each picture
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

cage=data/opensubdiv-shapes/catmark_car.obj
resolution=8
quiet=0
while [[ $# -gt 0 ]]; do
    case "$1" in
        --cage) cage=${2:?--cage needs a file}; shift ;;
        --resolution) resolution=${2:?--resolution needs a value}; shift ;;
        --quiet) quiet=1 ;;
        -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "scripts/${0##*/}"; exit 0 ;;
        *) echo "main.sh: unknown option '$1'" >&2; exit 2 ;;
    esac
    shift
done
say() { if [[ $quiet == 0 ]]; then echo "main: $*"; fi; }

build_args=()
if [[ $quiet == 1 ]]; then build_args=(--quiet); fi
scripts/build.sh "${build_args[@]}"

cli=build/bin/meshcolors
if [[ ! -x $cli ]]; then
    echo "main.sh: $cli was not built (is MESHCOLORS_BUILD_CLI off?)" >&2
    exit 1
fi
if [[ ! -f $cage ]]; then
    echo "main.sh: no cage at $cage" >&2
    exit 1
fi

name=$(basename "$cage")
name=${name%.*}
for scheme in catmark_ loop_ bilinear_; do name=${name#"$scheme"}; done
out=out
mkdir -p "$out"

# step FILE COMMAND...: runs COMMAND with stdout to FILE, echoes it, and keeps the command
# line and time for the report.
steps=()
step() {
    local file=$1
    shift
    say "$* > $file"
    local start ms
    start=$(date +%s%N)
    "$@" >"$file"
    ms=$((($(date +%s%N) - start) / 1000000))
    steps+=("$(printf '%s\t%d.%03d\t%s' "$file" $((ms / 1000)) $((ms % 1000)) "$*")")
}

step "$out/$name-info.json" "$cli" info "$cage" --scheme none --resolution "$resolution" --json
step "$out/$name-new.txt" "$cli" new "$cage" --scheme none --resolution "$resolution" --fill checker \
    --out "$out/$name.mcol"
step "$out/$name-colors.txt" "$cli" info "$cage" --colors "$out/$name.mcol"

# Sample points: the four corners, the center and an off-center point of a few faces
# spread over the cage (first, middle, last). Corners are shared by several faces, so the
# same color must come back whichever face names them.
num_faces=$(grep -c '^f ' "$cage" || true)
{
    echo "# face u v"
    for face in 0 $((num_faces / 3)) $((num_faces / 2)) $((num_faces - 1)); do
        for uv in "0 0" "1 0" "1 1" "0 1" "0.5 0.5" "0.25 0.75"; do
            echo "$face $uv"
        done
    done
} >"$out/$name-points.txt"
step "$out/$name-samples.txt" "$cli" sample "$out/$name.mcol" --cage "$cage" --scheme none \
    --at "$out/$name-points.txt"

# Continuity: the same edge points seen from the two faces of each edge must give the same
# color, bit for bit (%.9g prints a float exactly). Pairs of lines, one per face, for
# every interior edge of the first faces (triangles and quads; corner k of a quad is at
# (0,0) (1,0) (1,1) (0,1), of a triangle at (0,0) (1,0) (0,1)).
awk -v max_faces=50 '
    function corner_u(n, k) { return (n == 4) ? (k == 1 || k == 2) : (k == 1) }
    function corner_v(n, k) { return (n == 4) ? (k >= 2) : (k == 2) }
    function point(f, k, t,    n, k1) {
        n = size[f]; k1 = (k + 1) % n
        return sprintf("%d %.6g %.6g", f, (1 - t) * corner_u(n, k) + t * corner_u(n, k1),
                       (1 - t) * corner_v(n, k) + t * corner_v(n, k1))
    }
    /^v / { nv++ }
    /^f / {
        n = NF - 1; size[nf] = n
        for (i = 0; i < n; i++) {
            split($(i + 2), parts, "/"); x = parts[1] + 0
            vert[nf, i] = (x < 0) ? nv + x : x - 1
        }
        nf++
    }
    END {
        print "# face u v: lines 2i and 2i+1 are one edge point seen from its two faces"
        for (f = 0; f < nf; f++)
            for (k = 0; k < size[f]; k++) owner[vert[f, k] "," vert[f, (k + 1) % size[f]]] = f "," k
        for (f = 0; f < nf && f < max_faces; f++) {
            if (size[f] != 3 && size[f] != 4) continue
            for (k = 0; k < size[f]; k++) {
                key = vert[f, (k + 1) % size[f]] "," vert[f, k]
                if (!(key in owner)) continue
                split(owner[key], o, ","); g = o[1]; m = o[2]
                if (g < f || (size[g] != 3 && size[g] != 4)) continue
                for (t = 0.125; t < 1; t += 0.25) { print point(f, k, t); print point(g, m, 1 - t) }
            }
        }
    }' "$cage" >"$out/$name-edge-points.txt"
# A smooth fill, so that every lattice point has its own color (checker is piecewise constant).
step "$out/$name-position-new.txt" "$cli" new "$cage" --scheme none --resolution "$resolution" \
    --fill position --type f32 --out "$out/$name-position.mcol"
step "$out/$name-edge-samples.txt" "$cli" sample "$out/$name-position.mcol" --cage "$cage" \
    --scheme none --at "$out/$name-edge-points.txt"
edge_pairs=0
edge_mismatches=0
while IFS= read -r first && IFS= read -r second; do
    edge_pairs=$((edge_pairs + 1))
    if [[ $first != "$second" ]]; then edge_mismatches=$((edge_mismatches + 1)); fi
done <"$out/$name-edge-samples.txt"
say "continuity: $edge_mismatches of $edge_pairs shared edge points differ between their faces"

# Texture <-> mesh colors (bake layer): the spot cow's texture baked into mesh colors at
# resolutions matched to its texel density, rasterized back through the same UVs, and
# compared with the original on the texels its faces cover.
cow=data/spot/cow.obj
cow_texture=data/spot/cow_texture.png
step "$out/cow-bake.json" "$cli" bake "$cow" --texture "$cow_texture" --out "$out/cow.mcol" \
    --json --quiet
step "$out/cow-unbake.json" "$cli" unbake "$out/cow.mcol" --cage "$cow" --size 1024 \
    --out "$out/cow-unbaked.png" --compare "$cow_texture" --diff "$out/cow-diff.png" --json --quiet
step "$out/cow-loop-bake.json" "$cli" bake "$cow" --texture "$cow_texture" --scheme loop \
    --out "$out/cow-loop.mcol" --json --quiet
step "$out/cow-loop-unbake.json" "$cli" unbake "$out/cow-loop.mcol" --cage "$cow" --scheme loop \
    --size 1024 --out "$out/cow-loop-unbaked.png" --compare "$cow_texture" \
    --diff "$out/cow-loop-diff.png" --json --quiet

# Mesh color textures (atlas and gl layers): the cow's texture baked on its Loop limit
# surface at resolution 16, packed into a mesh color texture with its mip levels, and
# rendered through headless OpenGL close and far (trilinear), next to the same views with
# the ordinary 2D texture.
step "$out/cow-loop16-bake.json" "$cli" bake "$cow" --texture "$cow_texture" --scheme loop \
    --resolution 16 --out "$out/cow-loop16.mcol" --json --quiet
step "$out/cow-pack.json" "$cli" pack "$out/cow-loop16.mcol" --cage "$cow" --out "$out/cow-atlas" \
    --json --quiet
# Exchange assets (exchange layer): the same mesh colors as an ordinary textured OBJ (the
# cage, one vt per face corner, the level-0 PNG) and as glTF binary (the Loop limit surface,
# every level embedded), for other tools.
mkdir -p "$out/cow-export"
step "$out/cow-export-obj.json" "$cli" export "$out/cow-loop16.mcol" --cage "$cow" --scheme loop \
    --out "$out/cow-export/cow.obj" --json
step "$out/cow-export-glb.json" "$cli" export "$out/cow-loop16.mcol" --cage "$cow" --scheme loop \
    --out "$out/cow-export/cow.glb" --levels all --json
for view in close:30,20,1.3 far:30,20,8; do
    label=${view%%:*}
    step "$out/cow-gl-meshcolors-$label.txt" "$cli" render "$cow" --scheme loop --backend gl \
        --colors "$out/cow-loop16.mcol" --size 512x512 --filter trilinear --view "${view#*:}" \
        --out "$out/cow-gl-meshcolors-$label.png" --quiet
    step "$out/cow-gl-texture-$label.txt" "$cli" render "$cow" --scheme loop --backend gl \
        --texture "$cow_texture" --size 512x512 --filter trilinear --view "${view#*:}" \
        --out "$out/cow-gl-texture-$label.png" --quiet
done

# Painting (issue 11): the strokes of data/paint/cow-strokes.txt painted onto the baked cow
# at the colors' Loop limit positions, and rendered in the close view above (the render
# before painting is cow-gl-meshcolors-close.png).
step "$out/cow-paint.json" "$cli" paint "$out/cow-loop16.mcol" --cage "$cow" --scheme loop \
    --strokes data/paint/cow-strokes.txt --out "$out/cow-painted.mcol" --json --quiet
step "$out/cow-gl-painted-close.txt" "$cli" render "$cow" --scheme loop --backend gl \
    --colors "$out/cow-painted.mcol" --size 512x512 --filter trilinear --view 30,20,1.3 \
    --out "$out/cow-gl-painted-close.png" --quiet

# Displacement and cracks (rt layer): one height field, once as mesh colors and once as a
# 2D texture, both ways round, on the spot cow (Loop limit surface, real UV seams):
#   cow-*:       mesh colors filled from 3D noise, and those colors unbaked into a
#                1024x1024 texture through the limit UVs;
#   cow-noise-*: a smooth noise texture over the UV square (oiiotool), and that texture
#                baked into mesh colors (`bake`): the README's pictures.
# catmark_righthanded (Catmull-Clark, UV seams) with noise mesh colors: watertight too (its
# UVs have a zero-area face, which bake and unbake refuse, so it has no texture twin).
# crackcheck exits 0 when watertight and 1 when it finds cracks: mesh colors must give 0
# (exit 1 fails the main job); a texture may crack (1).
crack_step() {  # crack_step ALLOWED FILE COMMAND...: like step; ALLOWED: accepted exit statuses
    local allowed=$1 file=$2 status=0 start ms
    shift 2
    say "$* > $file"
    start=$(date +%s%N)
    "$@" >"$file" || status=$?
    if [[ " $allowed " != *" $status "* ]]; then
        if [[ $status == 1 ]]; then
            echo "main.sh: '$*' found cracks (exit 1) where there must be none; see $file" >&2
        else
            echo "main.sh: '$*' failed (exit $status)" >&2
        fi
        exit 1
    fi
    ms=$((($(date +%s%N) - start) / 1000000))
    steps+=("$(printf '%s\t%d.%03d\t%s' "$file" $((ms / 1000)) $((ms % 1000)) "$*")")
    crack_status+=("$file: exit $status")
}
crack_status=()
rh=data/opensubdiv-shapes/catmark_righthanded.obj
step "$out/cow-height-new.txt" "$cli" new "$cow" --scheme loop --resolution 8 --fill noise \
    --channels 1 --type f32 --out "$out/cow-height.mcol"
step "$out/cow-height-unbake.txt" "$cli" unbake "$out/cow-height.mcol" --cage "$cow" \
    --scheme loop --size 1024 --out "$out/cow-height.exr" --quiet
crack_step 0 "$out/cracks-cow-meshcolors.json" "$cli" crackcheck "$cow" --scheme loop \
    --displacement "$out/cow-height.mcol" --scale 0.05 --views 4 --size 256 --json \
    --image "$out/cracks-cow-meshcolors.png" --quiet
crack_step "0 1" "$out/cracks-cow-texture.json" "$cli" crackcheck "$cow" --scheme loop \
    --displacement-texture "$out/cow-height.exr" --scale 0.05 --views 4 --size 256 --json \
    --image "$out/cracks-cow-texture.png" --quiet
step "$out/cow-noise-oiiotool.txt" oiiotool --pattern "noise:type=uniform:min=0:max=1" 8x8 1 \
    --resize:filter=catmull-rom 1024x1024 -d float -o "$out/cow-noise-height.exr"
step "$out/cow-noise-bake.json" "$cli" bake "$cow" --texture "$out/cow-noise-height.exr" \
    --scheme loop --resolution 8 --channels 1 --type f32 --out "$out/cow-noise-height.mcol" \
    --json --quiet
crack_step 0 "$out/cracks-cow-noise-meshcolors.json" "$cli" crackcheck "$cow" --scheme loop \
    --displacement "$out/cow-noise-height.mcol" --scale 0.03 --views 4 --size 256 --json \
    --image "$out/cracks-cow-noise-meshcolors.png" --quiet
crack_step "0 1" "$out/cracks-cow-noise-texture.json" "$cli" crackcheck "$cow" --scheme loop \
    --displacement-texture "$out/cow-noise-height.exr" --scale 0.03 --views 4 --size 256 \
    --json --image "$out/cracks-cow-noise-texture.png" --quiet
step "$out/rh-height-new.txt" "$cli" new "$rh" --scheme catmark --resolution 8 --fill noise \
    --channels 1 --type f32 --out "$out/righthanded-height.mcol"
crack_step 0 "$out/cracks-righthanded-meshcolors.json" "$cli" crackcheck "$rh" --scheme catmark \
    --displacement "$out/righthanded-height.mcol" --scale 0.02 --views 4 --size 256 --json \
    --image "$out/cracks-righthanded-meshcolors.png" --quiet
# The texture at three times the scale: its seams open wider, and the horns and ears fold
# through themselves (self-intersections, told apart from cracks).
crack_step "0 1" "$out/cracks-cow-texture-s015.json" "$cli" crackcheck "$cow" --scheme loop \
    --displacement-texture "$out/cow-height.exr" --scale 0.15 --views 4 --size 256 --json \
    --image "$out/cracks-cow-texture-s015.png" --quiet
# A thin left-handed cage displaced inwards folds through itself without a crack: exit 0,
# the folds reported as self-intersection pixels (magenta in the image).
lh=data/opensubdiv-shapes/catmark_lefthanded.obj
step "$out/lh-height-new.txt" "$cli" new "$lh" --scheme catmark --resolution 8 --fill noise \
    --channels 1 --type f32 --out "$out/lefthanded-height.mcol"
crack_step 0 "$out/cracks-lefthanded-meshcolors.json" "$cli" crackcheck "$lh" --scheme catmark \
    --displacement "$out/lefthanded-height.mcol" --scale 0.05 --views 4 --size 256 --json \
    --image "$out/cracks-lefthanded-meshcolors.png" --quiet
step "$out/cow-embree.txt" "$cli" render "$cow" --scheme loop --backend embree \
    --colors "$out/cow-loop16.mcol" --displacement "$out/cow-height.mcol" --scale 0.03 \
    --size 512x512 --view 30,20,1.6 --filter bilinear --out "$out/cow-embree-displaced.png" --quiet

# NURBS (docs/nurbs.md): the exact sphere (8 patches, poles) and torus (16 patches) and the
# CAD-style bracket (6 bicubic patches, open outline); colors on the exact surface, the
# torus baked from its own unbaked texture, GL and Embree renders, and the crack test on
# all three (cracks on mesh colors fail the job; the open bracket gets the geometric test of
# its shared edges, the closed sphere and torus the image test too).
nurbs_models="sphere torus bracket"
for model in $nurbs_models; do
    step "$out/nurbs-$model-info.json" "$cli" info "data/nurbs/$model.obj" --resolution 8 --json
done
step "$out/nurbs-torus-new.txt" "$cli" new data/nurbs/torus.obj --resolution 8 --fill checker \
    --out "$out/nurbs-torus.mcol"
# Each patch's texture coordinates are its own parameters normalised to [0, 1]^2, so a
# texture repeats once per patch: a smooth color noise, baked and unbaked again.
step "$out/nurbs-noise-oiiotool.txt" oiiotool --pattern "noise:type=uniform:min=0:max=1" 6x6 3 \
    --resize:filter=catmull-rom 256x256 -o "$out/nurbs-noise.png"
step "$out/nurbs-torus-bake.json" "$cli" bake data/nurbs/torus.obj --texture "$out/nurbs-noise.png" \
    --resolution 16 --out "$out/nurbs-torus-baked.mcol" --json --quiet
step "$out/nurbs-torus-unbake-compare.json" "$cli" unbake "$out/nurbs-torus-baked.mcol" \
    --cage data/nurbs/torus.obj --size 256 --out "$out/nurbs-torus-unbaked.png" \
    --compare "$out/nurbs-noise.png" --json --quiet
step "$out/nurbs-torus-pack.json" "$cli" pack "$out/nurbs-torus-baked.mcol" --cage data/nurbs/torus.obj \
    --out "$out/nurbs-torus-atlas" --json --quiet
step "$out/nurbs-torus-gl.txt" "$cli" render --atlas "$out/nurbs-torus-atlas" \
    --size 480x360 --view 30,40,2.2 --out "$out/nurbs-torus-gl.png" --quiet
step "$out/nurbs-torus-embree.txt" "$cli" render data/nurbs/torus.obj --colors "$out/nurbs-torus-baked.mcol" \
    --backend embree --size 480x360 --view 30,40,2.2 --out "$out/nurbs-torus-embree.png" --quiet
step "$out/nurbs-bracket-new.txt" "$cli" new data/nurbs/bracket.obj --resolution 8 --fill position \
    --out "$out/nurbs-bracket.mcol"
step "$out/nurbs-bracket-pack.json" "$cli" pack "$out/nurbs-bracket.mcol" --cage data/nurbs/bracket.obj \
    --out "$out/nurbs-bracket-atlas" --json --quiet
step "$out/nurbs-bracket-gl.txt" "$cli" render --atlas "$out/nurbs-bracket-atlas" \
    --size 480x360 --view 40,30 --out "$out/nurbs-bracket-gl.png" --quiet
step "$out/nurbs-bracket-embree.txt" "$cli" render data/nurbs/bracket.obj --colors "$out/nurbs-bracket.mcol" \
    --backend embree --size 480x360 --view 40,30 --out "$out/nurbs-bracket-embree.png" --quiet
for model in sphere torus bracket; do
    step "$out/nurbs-$model-height-new.txt" "$cli" new "data/nurbs/$model.obj" --resolution 8 \
        --fill noise --channels 1 --type f32 --out "$out/nurbs-$model-height.mcol"
    crack_step 0 "$out/cracks-nurbs-$model-meshcolors.json" "$cli" crackcheck "data/nurbs/$model.obj" \
        --displacement "$out/nurbs-$model-height.mcol" --scale 0.1 --views 4 --size 256 --json \
        --image "$out/cracks-nurbs-$model-meshcolors.png" --quiet
done

# The report.
fence() {  # fence LANG FILE
    echo '```'"$1"
    cat "$2"
    [[ -z $(tail -c1 "$2") ]] || echo
    echo '```'
}
{
    echo "# meshcolors: main job report"
    echo
    echo "Cage \`$cage\` at resolution $resolution."
    echo
    commit=unknown
    if git rev-parse --git-dir >/dev/null 2>&1; then
        commit=$(git rev-parse --short HEAD)
        git diff --quiet HEAD -- || commit+=" (with local changes)"
    fi
    echo "- commit: $commit"
    echo "- machine: $(nproc) cores, $(uname -sm), $(sed -n 's/^PRETTY_NAME="\(.*\)"/\1/p' /etc/os-release 2>/dev/null)"
    echo "- compiler: $(${CXX:-clang++} --version 2>/dev/null | head -n1)"
    echo "- date: $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo
    echo "## Commands"
    echo
    echo "| output | seconds | command |"
    echo "| --- | ---: | --- |"
    for entry in "${steps[@]}"; do
        IFS=$'\t' read -r file seconds command <<<"$entry"
        echo "| \`$file\` | $seconds | \`$command\` |"
    done
    echo
    echo "## Layout (\`info --resolution $resolution --json\`)"
    echo
    fence json "$out/$name-info.json"
    echo
    echo "## Writing the colors (\`new --fill checker\`)"
    echo
    fence "" "$out/$name-new.txt"
    echo
    echo "$(stat -c %s "$out/$name.mcol") bytes in \`$out/$name.mcol\`."
    echo
    echo "## Reading them back (\`info --colors\`)"
    echo
    fence "" "$out/$name-colors.txt"
    echo
    echo "## Sampling (\`sample --at $out/$name-points.txt\`)"
    echo
    echo "| face u v | color |"
    echo "| --- | --- |"
    paste -d '\t' <(grep -v '^#' "$out/$name-points.txt") "$out/$name-samples.txt" |
        while IFS=$'\t' read -r point color; do echo "| $point | $color |"; done
    echo
    echo "## Continuity across edges"
    echo
    echo "$edge_pairs points on the interior edges of the first faces, each sampled from both"
    echo "faces of its edge (\`$out/$name-edge-points.txt\`, colors from \`--fill position\`):"
    echo "**$edge_mismatches differ**"
    echo "(compared bit for bit; mesh colors store an edge's colors once, so 0 is expected)."
    echo
    echo "## Baking the spot cow's texture (\`bake\`, \`unbake --compare\`)"
    echo
    echo "Texture \`$cow_texture\` into mesh colors on \`$cow\` (resolutions matched to the"
    echo "texture's texel density), then back into a 1024x1024 texture through the same UVs:"
    echo "\`$out/cow-unbaked.png\`, difference x4 in \`$out/cow-diff.png\` (cage UVs) and"
    echo "\`$out/cow-loop-unbaked.png\`, \`$out/cow-loop-diff.png\` (Loop limit UVs)."
    echo
    fence json "$out/cow-bake.json"
    fence json "$out/cow-unbake.json"
    fence json "$out/cow-loop-bake.json"
    fence json "$out/cow-loop-unbake.json"
    echo
    echo "## Mesh color texture (\`pack\`) and GL renders (\`render --backend gl\`)"
    echo
    echo "Levels in \`$out/cow-atlas/\`; renders (512x512, trilinear) of mesh colors"
    echo "\`$out/cow-gl-meshcolors-{close,far}.png\` and of the 2D texture"
    echo "\`$out/cow-gl-texture-{close,far}.png\`."
    echo
    fence json "$out/cow-pack.json"
    echo
    echo "## Painting (\`paint\`)"
    echo
    echo "The strokes of \`data/paint/cow-strokes.txt\` (a wave, a line, a ring and three dots)"
    echo "painted onto \`$out/cow-loop16.mcol\` at the colors' Loop limit positions:"
    echo "\`$out/cow-painted.mcol\`, rendered as \`$out/cow-gl-painted-close.png\` (before:"
    echo "\`$out/cow-gl-meshcolors-close.png\`). Every color outside the stamps keeps its bytes."
    echo
    fence json "$out/cow-paint.json"
    echo
    echo "## Exchange assets (\`export\`)"
    echo
    echo "\`$out/cow-export/cow.{obj,mtl,png}\` (the cage with one \`vt\` per face corner and the"
    echo "level-0 texture) and \`$out/cow-export/cow.glb\` (Loop limit surface, every level):"
    echo
    fence json "$out/cow-export-obj.json"
    fence json "$out/cow-export-glb.json"
    echo
    echo "## Displacement crack test (\`crackcheck\`)"
    echo
    echo "Each height field once as mesh colors and once as a 2D texture, on the spot cow's Loop"
    echo "limit surface: \`cow\`: noise mesh colors (R = 8) and their unbaked 1024x1024 texture"
    echo "(\`$out/cow-height.{mcol,exr}\`, scale 0.05); \`cow-noise\`: a smooth 1024x1024 noise"
    echo "texture over the UV square and that texture baked into mesh colors at R = 8"
    echo "(\`$out/cow-noise-height.{exr,mcol}\`, scale 0.03). \`righthanded\`: noise mesh colors"
    echo "on catmark_righthanded (Catmull-Clark, scale 0.02; its UVs have a zero-area face, which"
    echo "\`bake\` refuses, so it has no texture twin). \`cow-texture-s015\`: the cow's texture at"
    echo "scale 0.15. \`lefthanded\`: noise mesh colors on catmark_lefthanded (scale 0.05, inwards"
    echo "on this clockwise cage): the thin model folds through itself, which is reported as"
    echo "self-intersection pixels and is not a crack."
    echo
    echo "Exit status per run (0 watertight, 1 cracks found; 1 on mesh colors fails the job;"
    echo "self-intersections alone exit 0):"
    echo
    for entry in "${crack_status[@]}"; do echo "- \`$entry\`"; done
    echo
    echo "| run | max gap (relative) | max displacement mismatch | crack pixels | self-intersection pixels | pixels on surface |"
    echo "| --- | ---: | ---: | ---: | ---: | ---: |"
    for run in cow-meshcolors cow-texture cow-texture-s015 cow-noise-meshcolors \
        cow-noise-texture righthanded-meshcolors lefthanded-meshcolors; do
        json="$out/cracks-$run.json"
        field() { grep -m1 "\"$1\"" "$json" | sed 's/.*: *//; s/,$//'; }
        echo "| $run | $(field max_gap_relative) | $(field max_displacement_mismatch) | $(field crack_pixels) | $(field self_intersection_pixels) | $(field pixels_on_surface) |"
    done
    echo
    echo "## NURBS"
    echo
    echo "The exact rational sphere (8 patches) and torus (16) and the CAD-style bracket (6"
    echo "bicubic B-spline patches) of \`data/nurbs/\` ([docs/nurbs.md](../docs/nurbs.md)):"
    echo
    echo "| model | patches | span faces | joined boundaries | open boundaries | degenerate edges | closed |"
    echo "| --- | ---: | ---: | ---: | ---: | ---: | --- |"
    for model in $nurbs_models; do
        json="$out/nurbs-$model-info.json"
        field() { grep -m1 "\"$1\"" "$json" | sed 's/.*: *//; s/,$//'; }
        joins=$(grep -c '"reversed"' "$json" || true)
        opens=$(grep -c '"reason"' "$json" || true)
        echo "| $model | $(field patches) | $(field span_faces) | $joins | $opens | $(field degenerate_edges) | $(field closed) |"
    done
    echo
    echo "A smooth 256x256 color noise over each patch's own parameters (a texture repeats once"
    echo "per patch), baked into the torus's mesh colors at R = 16 and unbaked again: PSNR"
    echo "$(grep -o '"psnr_db": [^,}]*' "$out/nurbs-torus-unbake-compare.json" | sed 's/.*: //') dB on the covered texels (all 16 patches cover the whole square; along each"
    echo "joined boundary the texture has two values, at u = 1 of one patch and u = 0 of the"
    echo "next, and the shared colors keep one of them). Crack test with noise"
    echo "mesh colors (R = 8, scale 0.1) across spans, joined patches and poles:"
    echo
    echo "| run | max gap (relative) | max displacement mismatch | crack pixels | pixels on surface |"
    echo "| --- | ---: | ---: | ---: | ---: |"
    for model in sphere torus bracket; do
        json="$out/cracks-nurbs-$model-meshcolors.json"
        field() { grep -m1 "\"$1\"" "$json" | sed 's/.*: *//; s/,$//'; }
        echo "| nurbs-$model | $(field max_gap_relative) | $(field max_displacement_mismatch) | $(field crack_pixels) | $(field pixels_on_surface) |"
    done
    echo
    echo "The bracket is open (its outline is a boundary), so it gets the geometric test of its"
    echo "shared span and patch edges only (no pixels). Renders:"
    echo "\`$out/nurbs-{torus,bracket}-{gl,embree}.png\`, crack images \`$out/cracks-nurbs-{sphere,torus}-*.png\`."
    echo
    echo "Images with the cracks marked: \`$out/cracks-*.png\`; an Embree render of the cow"
    echo "displaced by its mesh color height map: \`$out/cow-embree-displaced.png\`."
    echo
    echo "## Pictures and the commands that made them"
    echo
    echo "Each image under \`$out/\`, with the command (verbatim, from the repository root) that"
    echo "wrote it; the inputs they read were made by the commands above."
    echo
    for entry in "${steps[@]}"; do
        IFS=$'\t' read -r file seconds command <<<"$entry"
        for picture in $(grep -o "$out/[^ ]*\.\(png\|exr\)" <<<"$command" | sort -u); do
            case " $command " in *" --compare $picture "*|*" --texture $picture "*|*" --displacement-texture $picture "*) continue ;; esac
            echo "- \`$picture\`: \`$command\`"
        done
    done
} >"$out/report.md"
say "wrote $out/report.md"
if [[ $edge_mismatches != 0 ]]; then
    echo "main: $edge_mismatches shared edge points differ between their two faces (see $out/report.md)" >&2
    exit 1
fi
echo "main: done; results in $out/ (report: $out/report.md)"
