#!/usr/bin/env bash
# Builds armadillo_pose.posemls: ../shared/meshes/armadillo.obj with rigs/armadillo.json in a
# pose like the paper's Fig. 7 (arms raised and bent, a knee lifted, the head and tail turned).
# Usage: make_project.sh [POSEMLS_CLI]   (default: the release build's posemls-cli)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cli=${1:-$here/../../build/release/app/posemls-cli}
project=$here/armadillo_pose.posemls

"$cli" new-project "$here/../../../shared/meshes/armadillo.obj" --rig "$here/../../rigs/armadillo.json" -o "$project"
"$cli" clip "$project" --fps 30 --start 0 --end 30
key() { "$cli" key "$project" "$@" >/dev/null; }
for f in 0 30; do
  # Frame 0 is the rest pose, frame 30 the posed one: sampling in between shows the motion.
  s=$([ $f = 0 ] && echo 0 || echo 1)
  key --handle upper_arm.L --frame $f --rotate-deg 0 0 $((s * 50))
  key --handle forearm.L --frame $f --rotate-deg $((s * -60)) 0 0
  key --handle upper_arm.R --frame $f --rotate-deg 0 0 $((s * -35))
  key --handle forearm.R --frame $f --rotate-deg $((s * -45)) 0 0
  key --handle thigh.L --frame $f --rotate-deg $((s * -50)) 0 0
  key --handle shin.L --frame $f --rotate-deg $((s * 60)) 0 0
  key --handle head --frame $f --rotate-deg $((s * 15)) $((s * 30)) 0
  key --handle tail --frame $f --rotate-deg 0 $((s * 40)) 0
done
echo "wrote $project"
