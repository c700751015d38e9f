#!/usr/bin/env bash
# Exports the bundled examples as glTF 2.0 morph-target animation, in both encodings, and
# checks each file with the Khronos glTF validator (installed into tools/ by setup.sh).
# Open the .glb files in https://gltf-viewer.donmccurdy.com, three.js or Blender.
# Usage: export_examples.sh [POSEMLS_CLI] [OUT_DIR]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$here/../..
cli=${1:-$root/build/release/app/posemls-cli}
out=${2:-$here/out}
mkdir -p "$out"

export_one() {  # PROJECT NAME ARGS...
  local project=$1 name=$2
  shift 2
  echo "== $name"
  "$cli" export "$project" -o "$out/$name" "$@"
  if [ -f "$root/tools/node_modules/gltf-validator/package.json" ]; then
    node "$root/tools/validate-gltf.js" "$out/$name" >/dev/null && echo "  validator: no errors, no warnings"
  fi
}

export_one "$root/examples/01_figure_wave/figure_wave.posemls" figure_wave.glb --handles
export_one "$root/examples/01_figure_wave/figure_wave.posemls" figure_wave_per_frame.glb --targets per-frame
if [ -f "$root/../shared/meshes/armadillo.obj" ]; then
  export_one "$root/examples/02_armadillo_pose/armadillo_pose.posemls" armadillo_pose.gltf --max-error 5e-4
fi
