#!/usr/bin/env bash
# Builds the libFuzzer targets (the "fuzz" preset: clang, ASan + UBSan; the build that the
# ASan tests of scripts/run-sanitized-tests.sh use, so after them only the fuzz mains
# compile) and runs each for SECONDS (default 30), as many at once as there are cores
# (POSEMLS_JOBS), from the seed corpus in tests/fuzz/corpus/.
# Prints a table of executions and time per target; fails if any target crashed, leaked,
# hung (-timeout) or went past the memory limit. Crash inputs are kept in
# build/fuzz/artifacts/<target>/: fix the loader, then add the input to
# tests/data/fuzz_regressions/ (tests/core/robustness/test_fuzz_regressions.cpp replays them).
#
#   bash scripts/run-fuzz.sh [SECONDS] [TARGET...]
#   POSEMLS_FUZZ_SKIP_SETUP=1   do not run scripts/setup.sh --clang first
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

seconds=${1:-30}
shift || true
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || ((seconds < 1)); then
  echo "usage: run-fuzz.sh [SECONDS] [TARGET...]" >&2
  exit 2
fi
all_targets=(obj ply ply_binary off stl gltf glb gltf_scene rig pose project)
targets=("$@")
((${#targets[@]})) || targets=("${all_targets[@]}")

# The longest input each target tries (bytes): enough for every seed and for structure,
# small enough that each execution stays fast.
declare -A max_len=([obj]=8192 [ply]=8192 [ply_binary]=2048 [off]=8192 [stl]=8192
                    [gltf]=16384 [glb]=8192 [gltf_scene]=512 [rig]=8192 [pose]=4096 [project]=16384)
# The format's keywords (tests/fuzz/dict/), which the mutations splice in.
declare -A dictionary=([obj]=obj [ply]=ply [ply_binary]=ply [off]=off [stl]=stl
                       [gltf]=gltf [glb]=gltf [gltf_scene]=gltf_scene [rig]=json [pose]=json [project]=json)

step() { echo "== run-fuzz: $*"; }

if [ -z "${POSEMLS_FUZZ_SKIP_SETUP:-}" ]; then
  step "setup (clang, libFuzzer, libomp)"
  bash scripts/setup.sh --clang
fi
step "configure the fuzz preset (build/fuzz)"
cmake --preset fuzz >/dev/null
step "build ${targets[*]/#/fuzz_}"
cmake --build build/fuzz -j "${POSEMLS_JOBS:-2}" --target "${targets[@]/#/fuzz_}"

work=build/fuzz/run
mkdir -p "$work"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# One target: its run, its table row in $work/$target.row and its exit status in
# $work/$target.status (files, since the targets run as background jobs).
fuzz_one() {
  local target=$1 seeds corpus artifacts log start status elapsed runs rate rss units result
  seeds=tests/fuzz/corpus/$target
  corpus=$work/corpus/$target        # grows across runs; the seeds stay as they are
  artifacts=$work/artifacts/$target
  log=$work/$target.log
  mkdir -p "$corpus" "$artifacts"
  step "fuzz_$target for ${seconds}s (max_len ${max_len[$target]}, log $log)"
  start=$(date +%s.%N)
  status=0
  build/fuzz/tests/fuzz/fuzz_"$target" -max_total_time="$seconds" -max_len="${max_len[$target]}" \
    -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -dict="tests/fuzz/dict/${dictionary[$target]}.dict" -artifact_prefix="$artifacts/" "$corpus" "$seeds" >"$log" 2>&1 || status=$?
  elapsed=$(echo "$(date +%s.%N) - $start" | bc)
  stat() { sed -n "s/^stat::$1: *//p" "$log" | tail -1; }
  runs=$(stat number_of_executed_units); runs=${runs:-0}
  rate=$(stat average_exec_per_sec); rate=${rate:-0}
  rss=$(stat peak_rss_mb); rss=${rss:-?}
  units=$(find "$corpus" -type f | wc -l)
  result=ok
  if ((status != 0)); then
    result="FAILED (exit $status)"
    echo "-- fuzz_$target failed; the end of its log:" >&2
    tail -40 "$log" >&2
    ls -1 "$artifacts" >&2 || true
  fi
  printf '| %-10s | %10s | %7.1f | %8s | %6s | %7s | %s |\n' "$target" "$runs" "$elapsed" "$rate" "$units" "$rss" "$result" \
    >"$work/$target.row"
  echo "$status" >"$work/$target.status"
}

for target in "${targets[@]}"; do
  [ -n "${max_len[$target]:-}" ] || { echo "run-fuzz: unknown target '$target' (known: ${all_targets[*]})" >&2; exit 2; }
done
# A libFuzzer run uses one core: as many targets at once as there are cores (each still
# gets its full time).
parallel=${POSEMLS_JOBS:-$(nproc)}
failed=()
for target in "${targets[@]}"; do
  while (($(jobs -rp | wc -l) >= parallel)); do wait -n || true; done
  rm -f "$work/$target.row" "$work/$target.status"
  fuzz_one "$target" &
done
wait
rows=()
for target in "${targets[@]}"; do
  rows+=("$(cat "$work/$target.row" 2>/dev/null || echo "| $target | (no result) |")")
  [ "$(cat "$work/$target.status" 2>/dev/null || echo missing)" = 0 ] || failed+=("$target")
done

echo
echo "| target     | executions | seconds | exec / s | corpus | peak MB | result |"
echo "|------------|------------|---------|----------|--------|---------|--------|"
printf '%s\n' "${rows[@]}"
echo
if ((${#failed[@]})); then
  echo "run-fuzz: FAILED: ${failed[*]} (inputs in $work/artifacts/)" >&2
  exit 1
fi
echo "run-fuzz: no crash in ${#targets[@]} targets"
