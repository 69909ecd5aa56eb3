#!/bin/sh
# Runs a command on a private X display that is ready for it.
#   tests/support/x-session.sh [--wm] [--] COMMAND [ARGS...]
# - Starts Xvfb with -displayfd: the server picks a free display number and
#   writes it only once it accepts connections (no race between parallel
#   sessions, none between start-up and the first client).
# - With --wm, starts openbox and waits until it has mapped a probe window (xev):
#   _NET_SUPPORTING_WM_CHECK is set early in openbox's start-up, before it
#   handles map requests, and a window mapped in that gap may never be shown.
# - Runs COMMAND with DISPLAY set, then stops openbox and Xvfb; exits with
#   COMMAND's status. Each wait is bounded by OSSA_X_READY_SECONDS (default 30):
#   past it, one line on stderr and exit status 125.
set -eu
wm=0
while [ $# -gt 0 ]; do
  case "$1" in
    --wm) wm=1; shift ;;
    --) shift; break ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: x-session.sh [--wm] [--] COMMAND [ARGS...]" >&2; exit 2; }
limit=${OSSA_X_READY_SECONDS:-30}
dir=$(mktemp -d)
xvfb=""
wmpid=""
probe=""
cmd=""
cleanup() {
  for p in $cmd $probe $wmpid $xvfb; do kill "$p" 2>/dev/null || true; done
  for p in $cmd $probe $wmpid $xvfb; do wait "$p" 2>/dev/null || true; done
  rm -rf "$dir"
}
# A signal (a caller's alarm or timeout) stops the command and the servers too.
trap cleanup EXIT
trap 'exit 124' ALRM
trap 'exit 130' INT TERM HUP

# Polls until "$@" succeeds, in 0.05 s steps, for at most $limit seconds.
wait_for() {
  what=$1
  shift
  steps=$(awk -v s="$limit" 'BEGIN { print int(s * 20) }')
  i=0
  until "$@"; do
    i=$((i + 1))
    if [ "$i" -ge "$steps" ]; then
      echo "x-session: $what not ready after $limit s" >&2
      exit 125
    fi
    sleep 0.05
  done
}

Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$dir/display" >"$dir/xvfb.log" 2>&1 &
xvfb=$!
has_display() { [ -s "$dir/display" ] && grep -q '^[0-9]' "$dir/display"; }
wait_for "the X server (Xvfb)" has_display
DISPLAY=:$(head -n1 "$dir/display")
export DISPLAY

if [ "$wm" = 1 ]; then
  openbox >"$dir/openbox.log" 2>&1 &
  wmpid=$!
  has_wm() { xprop -root _NET_SUPPORTING_WM_CHECK 2>/dev/null | grep -q 'window id'; }
  wait_for "the window manager (openbox)" has_wm
  xev -geometry 16x16 -name ossa-wm-probe >"$dir/probe.log" 2>&1 &
  probe=$!
  probe_mapped() { grep -q '^MapNotify' "$dir/probe.log"; }
  wait_for "the window manager (openbox mapping a window)" probe_mapped
  kill "$probe" 2>/dev/null || true
  wait "$probe" 2>/dev/null || true
  probe=""
fi

# In the background, so that a signal interrupts the wait and reaches cleanup.
"$@" &
cmd=$!
set +e
wait "$cmd"
status=$?
set -e
cmd=""
exit "$status"
