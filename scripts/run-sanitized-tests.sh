#!/usr/bin/env bash
# The test suite under sanitizers:
#   1. the "fuzz" build (clang 14 at -O1, AddressSanitizer + UndefinedBehaviorSanitizer,
#      coverage-instrumented): the core and CLI tests (ctest labels core and cli; the GUI
#      and benchmark are left out to fit CI's time, as are the template fits into whole
#      real meshes and the rigidity report, and the long soak and 3,000,000-vertex cases
#      stay off). The same build then serves scripts/run-fuzz.sh, so core is compiled with
#      ASan once, not twice (the "dev" preset, GCC -O0, stays for debugging by hand);
#   2. the "tsan" preset (clang 14 with libomp and its Archer tool, ThreadSanitizer): the
#      tests of the threaded evaluation (Deformer::deform, computeWeights, bakeClip, the
#      morph-target compression, the export, the figure's thread pool).
# Each step says what it does; any failure fails the script.
#
#   bash scripts/run-sanitized-tests.sh [asan|tsan]...   (default: both)
#   POSEMLS_SANITIZE_SKIP_SETUP=1   do not run scripts/setup.sh --clang first
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

steps=("$@")
((${#steps[@]})) || steps=(asan tsan)
jobs=${POSEMLS_JOBS:-$(nproc)}
step() { echo "== run-sanitized-tests: $*"; }
elapsed() { echo "$(($(date +%s) - $1)) s"; }

if [ -z "${POSEMLS_SANITIZE_SKIP_SETUP:-}" ]; then
  step "setup (compilers, sanitizer runtimes, libomp)"
  bash scripts/setup.sh --clang
fi

for s in "${steps[@]}"; do
  start=$(date +%s)
  case "$s" in
    asan)
      step "configure the fuzz preset (clang -O1, ASan + UBSan, build/fuzz)"
      cmake --preset fuzz >/dev/null
      step "build the core and CLI tests"
      cmake --build --preset asan -j "$jobs"
      step "run the core and CLI tests under ASan + UBSan"
      # The asan test preset: halt_on_error, so any report fails its test; leaks too.
      # Left to the release suite: fitting templates into whole real meshes and their hard
      # variants (the character corpus' 69 fits among them), the rigidity report's bends, the skin fits of the 25,958-vertex
      # figure_wave and the skinned exports that repeat a fit in other settings (minutes
      # of the same loops under ASan; their loaders, fits and exports are exercised here
      # by the smaller tests: SkinnedExport's small figure, with and without correctives).
      # Also left to it (the CI budget): the up axis and the template fits on every turned
      # shared mesh, the quadruped fit end to end, and the per-frame twins of the examples'
      # export (the compressed ones run here through the same bake and writer). And the
      # 43k-vertex weight comparisons of the touching pieces and the welded soup, the
      # proxy's orientation at 43k and the BVH import's template fit (their code runs here
      # in the small cases: PieceBridges.Touching..., Weld.ASoup..., Bvh.*, MotionRetarget).
      ctest --preset asan \
        -E '^(FitTemplate|HardMeshCorpus|RigidityReport)\.|CharacterCorpus|FigureWave|^SkinnedExport\.(EightInfluences|EveryClip|AnUnmeetableBound|AFigureInMillimetres)|^UpAxis\.DetectedOnMeshesTurnedEveryWay|^CliUpAxis\.|^Shipped/RigTemplate\.|^CliFitRig\.TheQuadruped|CliExportExamples.*per_frame|^PieceBridges\.(AFlap|ASplit)|^Weld\.TopologicalAndHeat|^Decimate\.TheProxyFaces|^CliImportMotion\.|^MotionExportInThree\.|^GltfSkinInThree\.|^FootPlant\.TheCmu|^PoseEvaluation\.BakingALongClip' \
        -j "$jobs"
      ;;
    tsan)
      step "configure the tsan preset (clang, ThreadSanitizer, build/tsan)"
      cmake --preset tsan >/dev/null
      step "build the core tests"
      cmake --build --preset tsan -j "$jobs"
      step "run the threaded evaluation tests under ThreadSanitizer"
      ctest --preset tsan -j "$jobs"
      ;;
    *)
      echo "run-sanitized-tests: unknown step '$s' (known: asan tsan)" >&2
      exit 2
      ;;
  esac
  step "$s passed in $(elapsed "$start")"
done
