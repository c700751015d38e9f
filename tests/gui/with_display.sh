#!/usr/bin/env bash
# Runs a GUI test on the display gui.xvfb started (tests/gui/xvfb.sh writes it to FILE);
# without the file (listing the tests at build time, or no Xvfb) as it is.
#   with_display.sh FILE EXECUTABLE [ARGS...]
file=$1
shift
# The OpenGL driver and D-Bus leak at exit, from libraries unloaded before LeakSanitizer
# reports, so leaks are not checked in the GUI tests (ASan's other checks still run).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0}
if [ -f "$file" ]; then
  read -r display _ <"$file"
  export DISPLAY=$display
fi
exec "$@"
