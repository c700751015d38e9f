#!/usr/bin/env bash
# Installs what is missing, builds the release configuration and runs the whole
# test suite through ctest (GUI tests run on Qt's offscreen platform).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release
ctest --preset release -j "$(nproc)"
