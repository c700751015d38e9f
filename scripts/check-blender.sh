#!/usr/bin/env bash
# Blender as a real client: Debian 12's Blender (3.4, its own glTF importer) imports the
# bundled example figure_wave exported as a skin with correctives and as compressed morph
# targets, and plays them: tools/blender-check.py writes what Blender made of each file
# and its evaluated mesh at five frames, tools/blender-compare.py checks it against
# posemls-cli sample (within the export's bound; the rig's bones, a vertex group per
# joint, the shape keys). Then Blender's automatic weights beside PoseMLS's deformation
# (posemls_bench_quality --quick --blender). Installs blender and python3-numpy when missing. Needs the
# release build (scripts/run-tests.sh builds it first).
#
#   bash scripts/check-blender.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
step() { echo "== check-blender: $*"; }

if ! command -v blender >/dev/null 2>&1 || ! python3 -c "import numpy" 2>/dev/null; then
  step "installing blender and python3-numpy"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends blender python3-numpy >&2
fi
cli=build/release/app/posemls-cli
[ -x "$cli" ] || { echo "check-blender: $cli is missing: build the release preset first" >&2; exit 2; }

project=examples/01_figure_wave/figure_wave.posemls
work=build/release/check-blender
rm -rf "$work" && mkdir -p "$work"
frames=(0 15 30 45 60)
objs=()
for frame in "${frames[@]}"; do
  "$cli" sample "$project" --frame "$frame" -o "$work/frame$frame.obj" >/dev/null
  objs+=("$work/frame$frame.obj")
done
# The project's own rig: the names the skin's joints must keep.
bones=$(python3 -c "
import json, sys
handles = json.load(open(sys.argv[1]))['rig']['handles']
print(','.join(h['name'] + '=' + (h['parent'] or '') for h in handles))" "$project")

status=0
# One export: its file, the bound it reports (mesh units) and its target count.
check_file() {
  local name=$1 shape_keys bound targets
  shift
  step "$name: export"
  "$cli" export "$project" -o "$work/$name.glb" "$@" | tee "$work/$name.txt"
  bound=$(sed -n 's/.*bound \([0-9.e+-]*\)).*/\1/p' "$work/$name.txt")
  targets=$(sed -n 's/^ *targets *\([0-9]*\).*/\1/p' "$work/$name.txt")
  shape_keys=$((targets > 0 ? targets + 1 : 0))
  step "$name: Blender imports and plays it"
  blender -b --factory-startup --python tools/blender-check.py -- "$work/$name.glb" "$work/$name.json" "${frames[@]}" \
    >"$work/$name.blender.log" 2>&1 || { tail -20 "$work/$name.blender.log" >&2; status=1; return; }
  # 1% over the bound for float rounding in Blender's own evaluation
  python3 tools/blender-compare.py "$work/$name.json" --bound "$(python3 -c "print($bound * 1.01)")" \
    --shape-keys "$shape_keys" ${bones_arg:+--bones "$bones_arg"} "${objs[@]}" || status=1
}
bones_arg=$bones check_file skin --skin --correctives compressed
bones_arg="" check_file morph --targets compressed

# A rigged glTF brought in (issue 35): the shared CesiumMan's skin as the rig and its walk
# as a clip, posed by PoseMLS, beside Blender's own import playing the same file with its
# weights (tools/blender-compare-pose.py: per frame, distances over the height).
cesium=../shared/anim/CesiumMan.gltf
if [ -f "$cesium" ]; then
  step "rigged glTF: CesiumMan's skin and walk, against Blender's playback of the file"
  "$cli" new-project "$cesium" --rig skin -o "$work/cesium.posemls" >"$work/cesium.txt"
  poses=()
  for frame in 0 15 30 45; do
    "$cli" sample "$work/cesium.posemls" --frame "$frame" -o "$work/cesium$frame.obj" >/dev/null
    poses+=("$work/cesium$frame.obj")
  done
  blender -b --factory-startup --python tools/blender-check.py -- "$cesium" "$work/cesium.json" 0 15 30 45 \
    >"$work/cesium.blender.log" 2>&1 || { tail -20 "$work/cesium.blender.log" >&2; status=1; }
  python3 tools/blender-compare-pose.py "$work/cesium.json" --mean 0.03 --p95 0.06 "${poses[@]}" || status=1
else
  step "rigged glTF: $cesium missing, skipped"
fi

# Motion capture out (issue 35): the shared CMU walk with planted feet on the biped template
# fitted to the shared human, exported as a skin at 30 fps; Blender imports and plays it
# (its frame f at the scene's 30 fps is the clip's frame 4f at 120) within the export's bound.
walk=../shared/anim/cmu_12_01_walk.bvh
man=../shared/meshes/human_man.obj
if [ -f "$walk" ] && [ -f "$man" ]; then
  step "motion capture: the CMU walk planted on the biped, exported as a skin, played in Blender"
  "$cli" fit-rig "$man" --template rigs/biped.json -o "$work/walk_rig.json" >/dev/null
  "$cli" new-project "$man" --rig "$work/walk_rig.json" -o "$work/walk.posemls" >/dev/null
  "$cli" import-motion "$work/walk.posemls" "$walk" --name walk --plant-feet >"$work/walk_import.txt"
  "$cli" export "$work/walk.posemls" -o "$work/walk.glb" --skin --correctives compressed --frame-step 4 | tee "$work/walk_export.txt"
  bound=$(sed -n 's/.*bound \([0-9.e+-]*\)).*/\1/p' "$work/walk_export.txt" | head -1)
  walk_objs=()
  for frame in 0 30 60 90 120; do
    "$cli" sample "$work/walk.posemls" --clip walk --frame $((frame * 4)) -o "$work/walk$frame.obj" >/dev/null
    walk_objs+=("$work/walk$frame.obj")
  done
  blender -b --factory-startup --python tools/blender-check.py -- "$work/walk.glb" "$work/walk.json" 0 30 60 90 120 \
    >"$work/walk.blender.log" 2>&1 || { tail -20 "$work/walk.blender.log" >&2; status=1; }
  python3 tools/blender-compare.py "$work/walk.json" --bound "$(python3 -c "print($bound * 1.01)")" "${walk_objs[@]}" || status=1
else
  step "motion capture: $walk or $man missing, skipped"
fi

# Blender's automatic weights as the deformation's anchor (issue 33): the quality bench
# builds Blender's armature from the rig, parents with automatic weights, poses it as
# PoseMLS does and prints both side by side (the figure and the human; the full table
# is `posemls_bench_quality` without --quick).
step "automatic weights: posemls_bench_quality --quick --blender --compared-only"
(cd "$work" && "$here/build/release/tests/bench/posemls_bench_quality" --quick --blender --compared-only) \
  >"$work/quality.txt" 2>"$work/quality.log" || { tail -20 "$work/quality.log" >&2; status=1; }
if ! grep -q "^| human | elbow 60 | Blender DQS |" "$work/quality.txt"; then
  step "automatic weights: no Blender rows in $work/quality.txt"
  status=1
fi
sed -n '/^| setting | poses at least/,$p' "$work/quality.txt"
if ((status)); then step "FAILED (files and logs in $work)"; else step "passed"; fi
exit $status
