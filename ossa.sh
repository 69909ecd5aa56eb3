#!/usr/bin/env bash
# The two quick-start commands (see README):
#   ./ossa.sh run    set up, then show the sample character walking: in a window
#                    when there is a display, otherwise PNG frames in ./frames
#   ./ossa.sh test   set up, then run the whole test suite
set -euo pipefail
cd "$(dirname "$0")"
cmd=${1:-run}
shift || true
build=$(scripts/setup.sh)
case "$cmd" in
  run)
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      exec "$build/app/ossa" view assets/character.dae --clip walk "$@"
    else
      out=${OSSA_FRAMES:-frames}
      "$build/app/ossa" render assets/character.dae --clip walk --frames 30 --out "$out" "$@"
      echo "ossa: no display; wrote 30 frames of the walk to $(cd "$out" && pwd)/"
    fi
    ;;
  test)
    # Window tests need a display: run the suite under Xvfb when there is none.
    runner=()
    if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then runner=(xvfb-run -a -s "-screen 0 1280x1024x24"); fi
    "${runner[@]}" ctest --test-dir "$build" --output-on-failure -j2 "$@"
    ;;
  *)
    echo "usage: ./ossa.sh run|test [args...]" >&2
    exit 2
    ;;
esac
