#!/usr/bin/env bash
# Installs what is missing, builds the release configuration and runs the whole test
# suite through ctest (GUI tests run on Qt's offscreen platform). Then, as CI does
# (.ci/run), the hardening steps:
#   scripts/run-sanitized-tests.sh   core + CLI tests under ASan/UBSan, threaded ones under TSan
#   scripts/run-fuzz.sh 30           every loader's libFuzzer target for 30 s (the same clang
#                                    build as the ASan tests: only the fuzz mains compile)
#   scripts/check-blender.sh         Blender imports and plays the skinned and morph exports
#                                    (installs Debian's blender; at most 10 minutes)
# Each step says what it does and how long it took; the first failure stops the run.
#
#   bash scripts/run-tests.sh            everything (about 41 minutes on 2 cores)
#   bash scripts/run-tests.sh --quick    the release suite only (about 6 minutes)
#   POSEMLS_FUZZ_SECONDS=N               seconds per fuzz target (default 30)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

quick=0
for argument in "$@"; do
  case "$argument" in
    --quick) quick=1 ;;
    *) echo "usage: run-tests.sh [--quick]" >&2; exit 2 ;;
  esac
done

step() { echo "== run-tests: $*"; }
begin=$(date +%s)
timed() {
  local name=$1
  shift
  local start
  start=$(date +%s)
  step "$name"
  "$@"
  step "$name: passed in $(($(date +%s) - start)) s"
}

if ((quick)); then
  bash scripts/setup.sh
else
  bash scripts/setup.sh --clang
fi
timed "configure the release preset" cmake --preset release
timed "build the release preset" cmake --build --preset release
timed "run the release test suite" ctest --preset release -j "$(nproc)"
if ((!quick)); then
  timed "sanitizers (ASan + UBSan, TSan)" env POSEMLS_SANITIZE_SKIP_SETUP=1 bash scripts/run-sanitized-tests.sh
  timed "fuzzing" env POSEMLS_FUZZ_SKIP_SETUP=1 bash scripts/run-fuzz.sh "${POSEMLS_FUZZ_SECONDS:-30}"
  timed "Blender plays the exports" timeout 600 bash scripts/check-blender.sh
fi
step "all passed in $(($(date +%s) - begin)) s"
