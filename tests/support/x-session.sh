#!/bin/sh
# Runs a command on a private X display that is ready for it.
#   tests/support/x-session.sh [--wm] [--] COMMAND [ARGS...]
# - Starts Xvfb on a random display number (1000-30999) with -displayfd: the
#   server writes the number only once it accepts connections (no race between
#   start-up and the first client), and a number in use makes it exit at once
#   (the next attempt draws another). Random, not the lowest free number: parallel
#   sessions start and stop servers all the time, and a number just given up by
#   one is the one the lowest-free rule would hand out next, while the old
#   server may still be removing its socket file.
# - A client (xprop) must then reach the server before anything else starts.
# - -noreset: by default Xvfb resets itself whenever its last client disconnects.
#   Each poll below (xprop) is a client; one that left before openbox connected
#   reset the server under openbox's connection ("Failed to open the display"),
#   and openbox exited.
# - With --wm, starts openbox and waits until it has mapped a probe window (xev):
#   _NET_SUPPORTING_WM_CHECK is set early in openbox's start-up, before it
#   handles map requests, and a window mapped in that gap may never be shown.
# - Runs COMMAND with DISPLAY set, then stops openbox and Xvfb; exits with
#   COMMAND's status. Each wait is bounded by OSSA_X_READY_SECONDS (default 30,
#   wall-clock). A server that is not ready in time, or exits, is stopped and the
#   window system started afresh, up to OSSA_X_ATTEMPTS times (default 3): a
#   loaded machine or a window manager stuck in its start-up does not fail the
#   command it was started for. Each failed attempt is one line on stderr, with
#   the tail of the server's log; after the last, exit status 125.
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
attempts=${OSSA_X_ATTEMPTS:-3}
dir=$(mktemp -d)
xvfb=""
wmpid=""
probe=""
cmd=""
stop() {
  for p in "$@"; do kill "$p" 2>/dev/null || true; done
  for p in "$@"; do wait "$p" 2>/dev/null || true; done
}
cleanup() {
  stop $cmd $probe $wmpid $xvfb
  rm -rf "$dir"
}
# A signal (a caller's alarm or timeout) stops the command and the servers too.
trap cleanup EXIT
trap 'exit 124' ALRM
trap 'exit 130' INT TERM HUP

# wait_for WHAT PID LOG CHECK...: polls CHECK in 0.05 s steps until it succeeds
# (status 0), the process PID has exited, or $limit seconds of wall-clock time
# have passed (status 1, one line on stderr with the tail of LOG).
wait_for() {
  what=$1 pid=$2 log=$3
  shift 3
  deadline=$(($(date +%s) + limit))
  until "$@"; do
    if ! kill -0 "$pid" 2>/dev/null; then
      why="exited"
    elif [ "$(date +%s)" -ge "$deadline" ]; then
      why="not ready after $limit s"
    else
      sleep 0.05
      continue
    fi
    echo "x-session: attempt $attempt of $attempts: $what $why; its log: $(tail -n 3 "$log" 2>/dev/null | tr '\n' ' ')" >&2
    return 1
  done
}

has_display() { [ -s "$dir/display" ] && grep -q '^[0-9]' "$dir/display"; }
has_client() { xprop -root -len 0 >/dev/null 2>&1; }
has_wm() { xprop -root _NET_SUPPORTING_WM_CHECK 2>/dev/null | grep -q 'window id'; }
probe_mapped() { grep -q '^MapNotify' "$dir/probe.log"; }

# Starts Xvfb (and openbox with --wm) and waits until they are ready; status 1,
# with everything it started stopped again, when one of them is not.
start_window_system() {
  : >"$dir/display"
  number=$(($(od -An -N2 -tu2 /dev/urandom) % 30000 + 1000))
  Xvfb ":$number" -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset 3>"$dir/display" >"$dir/xvfb.log" 2>&1 &
  xvfb=$!
  wait_for "the X server (Xvfb)" "$xvfb" "$dir/xvfb.log" has_display || return 1
  DISPLAY=:$(head -n1 "$dir/display")
  export DISPLAY
  wait_for "the X server (Xvfb, a client connecting)" "$xvfb" "$dir/xvfb.log" has_client || return 1
  [ "$wm" = 1 ] || return 0
  openbox >"$dir/openbox.log" 2>&1 &
  wmpid=$!
  wait_for "the window manager (openbox)" "$wmpid" "$dir/openbox.log" has_wm || return 1
  : >"$dir/probe.log"
  xev -geometry 16x16 -name ossa-wm-probe >"$dir/probe.log" 2>&1 &
  probe=$!
  wait_for "the window manager (openbox mapping a window)" "$probe" "$dir/openbox.log" probe_mapped || return 1
  stop "$probe"
  probe=""
}

attempt=1
until start_window_system; do
  stop $probe $wmpid $xvfb
  probe="" wmpid="" xvfb=""
  if [ "$attempt" -ge "$attempts" ]; then
    echo "x-session: the window system was not ready in $attempts attempts" >&2
    exit 125
  fi
  attempt=$((attempt + 1))
done

# In the background, so that a signal interrupts the wait and reaches cleanup.
"$@" &
cmd=$!
set +e
wait "$cmd"
status=$?
set -e
cmd=""
exit "$status"
