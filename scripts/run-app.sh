#!/usr/bin/env bash
# Installs what is missing, builds the release configuration and starts the GUI
# on the bundled example (extra arguments are passed to the application).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
exec ./build/release/app/posemls "$@"
