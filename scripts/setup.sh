#!/usr/bin/env bash
# Installs what PoseMLS needs to build, test and run on Debian 12: only what is missing.
# Runs as root, or through sudo when it is available.
#   --clang   also clang 14 with its sanitizer and libFuzzer runtimes and LLVM's OpenMP
#             (the "fuzz" and "tsan" presets: scripts/run-fuzz.sh, run-sanitized-tests.sh)
set -euo pipefail

with_clang=0
for argument in "$@"; do
  case "$argument" in
    --clang) with_clang=1 ;;
    *) echo "setup: unknown option '$argument' (known: --clang)" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake ninja-build pkg-config git
  qt6-base-dev libqt6opengl6-dev libgl-dev libgl1-mesa-dri libglx-mesa0
  libeigen3-dev libopenmesh-dev libtinygltf-dev nlohmann-json3-dev libnanoflann-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth libxtst-dev
)
# clang-14 compiles, libclang-rt-14-dev holds libFuzzer and the sanitizer runtimes
# (libclang_rt.fuzzer-x86_64.a, .asan, .tsan), libomp-14-dev is the OpenMP clang links
# (with libarcher.so, the Archer tool that makes OpenMP barriers visible to TSan).
if ((with_clang)); then packages+=(clang-14 libclang-rt-14-dev libomp-14-dev); fi
# Node.js and npm (for the glTF validator) from Debian only where none is installed yet:
# a machine may already have a newer Node.js that Debian's npm package conflicts with.
if ! command -v npm >/dev/null 2>&1; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# The Khronos glTF validator and three.js (npm), kept inside the repository's tools/ folder.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ ! -f "$here/tools/node_modules/gltf-validator/package.json" ] || [ ! -f "$here/tools/node_modules/three/package.json" ]; then
  echo "setup: installing the Khronos glTF validator and three.js into tools/" >&2
  (cd "$here/tools" && npm install --no-audit --no-fund --silent >&2)
fi
