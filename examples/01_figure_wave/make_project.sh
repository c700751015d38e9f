#!/usr/bin/env bash
# Builds figure_wave.posemls from the command line: the bundled figure with rigs/figure.json,
# a wave of the left arm and a step of each leg, 2 seconds at 30 fps, looping.
# Usage: make_project.sh [POSEMLS_CLI]   (default: the release build's posemls-cli)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cli=${1:-$here/../../build/release/app/posemls-cli}
project=$here/figure_wave.posemls

"$cli" new-project figure --rig "$here/../../rigs/figure.json" -o "$project"
"$cli" clip "$project" --fps 30 --start 0 --end 60 --loop on
key() { "$cli" key "$project" "$@" >/dev/null; }

# The wave: raise the left arm, swing the forearm twice, lower the arm.
key --handle upper_arm.L --frame 0 --rotate-deg 0 0 0
key --handle upper_arm.L --frame 12 --rotate-deg 0 0 75
key --handle upper_arm.L --frame 48 --rotate-deg 0 0 75
key --handle upper_arm.L --frame 60 --rotate-deg 0 0 0
key --handle forearm.L --frame 12 --rotate-deg 0 0 0
key --handle forearm.L --frame 20 --rotate-deg 0 0 40
key --handle forearm.L --frame 28 --rotate-deg 0 0 -10
key --handle forearm.L --frame 36 --rotate-deg 0 0 40
key --handle forearm.L --frame 44 --rotate-deg 0 0 -10
key --handle forearm.L --frame 52 --rotate-deg 0 0 0
key --handle head --frame 0 --rotate-deg 0 0 0
key --handle head --frame 20 --rotate-deg 0 20 -8
key --handle head --frame 44 --rotate-deg 0 20 -8
key --handle head --frame 60 --rotate-deg 0 0 0

# The step: the right leg lifts forward and back down, then the left.
for side in R L; do
  start=0; [ "$side" = L ] && start=30
  key --handle thigh.$side --frame $((start)) --rotate-deg 0 0 0
  key --handle thigh.$side --frame $((start + 15)) --rotate-deg -35 0 0
  key --handle thigh.$side --frame $((start + 30)) --rotate-deg 0 0 0
  key --handle shin.$side --frame $((start)) --rotate-deg 0 0 0
  key --handle shin.$side --frame $((start + 10)) --rotate-deg 45 0 0
  key --handle shin.$side --frame $((start + 20)) --rotate-deg 20 0 0
  key --handle shin.$side --frame $((start + 30)) --rotate-deg 0 0 0
done
# The body bobs with the steps.
for f in 0 30 60; do key --handle spine --frame $f --translate 0 0 0; done
for f in 15 45; do key --handle spine --frame $f --translate 0 0.03 0; done
# Open mid-wave, so the first look at the app shows a posed character.
"$cli" clip "$project" --current-frame 20 >/dev/null
echo "wrote $project"
