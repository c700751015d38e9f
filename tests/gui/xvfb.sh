#!/usr/bin/env bash
# The GUI tests' X server (the ctest fixture gui.xvfb): `start FILE` starts Xvfb on a free
# display and writes ":N PID" to FILE; `stop FILE` stops it and removes FILE.
set -euo pipefail
action=$1 file=$2
case "$action" in
  start)
    if [ -f "$file" ]; then  # a run that was killed left its server: stop it first
      read -r _ pid <"$file" || true
      [ -n "${pid:-}" ] && kill "$pid" 2>/dev/null || true
      rm -f "$file"
    fi
    fifo=$(mktemp -u)
    mkfifo "$fifo"
    # Its own session, so that ctest ending this test leaves the server to the others.
    setsid Xvfb -displayfd 4 -screen 0 1280x1024x24 -nolisten tcp 4>"$fifo" >/dev/null 2>&1 </dev/null &
    pid=$!
    read -r -t 30 number <"$fifo" || { echo "xvfb.sh: Xvfb did not start" >&2; kill "$pid" 2>/dev/null; rm -f "$fifo"; exit 1; }
    rm -f "$fifo"
    echo ":$number $pid" >"$file"
    echo "xvfb.sh: Xvfb on :$number (pid $pid)"
    ;;
  stop)
    if [ -f "$file" ]; then
      read -r _ pid <"$file" || true
      [ -n "${pid:-}" ] && kill "$pid" 2>/dev/null || true
      rm -f "$file"
    fi
    ;;
  *) echo "usage: xvfb.sh start|stop FILE" >&2; exit 2 ;;
esac
