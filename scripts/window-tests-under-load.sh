#!/usr/bin/env bash
# Runs the window tests RUNS times (default 20) while a CPU-bound process
# occupies every core, and reports the slowest run of each test against its
# unloaded time (docs/reliability.md, "Window tests under load").
#   scripts/window-tests-under-load.sh [RUNS] [BUILD_DIR]
# Exit status 1 when any run fails or is slower than 3x its unloaded time.
# Needs a built tree (scripts/setup.sh); each window test starts its own X
# server (tests/support/x-session.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-20}
BUILD=${2:-build}
# Every test that opens a window or starts its own X server and window manager.
FILTER=${OSSA_WINDOW_TESTS:-'^(ViewWindow|ViewCli|XSession)\.|^GpuFailureCli\.FailedSwapchainRecreation'}
[ -f "$BUILD/CTestTestfile.cmake" ] || { echo "window-tests-under-load: no build in $BUILD (run scripts/setup.sh)" >&2; exit 1; }
work=$(mktemp -d)
hogs=()
cleanup() {
  if ((${#hogs[@]})); then kill "${hogs[@]}" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# One ctest pass; appends "test<TAB>seconds<TAB>passed|failed" lines to $2.
run_pass() {
  local log=$1 table=$2
  ctest --test-dir "$BUILD" -R "$FILTER" -j2 --output-on-failure >"$log" 2>&1 || true
  sed -n 's/^ *[0-9]*\/[0-9]* Test *#[0-9]*: \([^ ]*\) \.*\** *\(Passed\|Failed\|\*\*\*Failed\|\*\*\*Timeout\|\*\*\*Exception\)[^0-9]*\([0-9.]*\) sec$/\1\t\3\t\2/p' \
    "$log" | sed 's/\*\*\*//' >>"$table"
}

echo "window-tests-under-load: unloaded reference pass" >&2
run_pass "$work/unloaded.log" "$work/unloaded.tsv"
[ -s "$work/unloaded.tsv" ] || { echo "window-tests-under-load: no test matched '$FILTER'" >&2; cat "$work/unloaded.log" >&2; exit 1; }

for _ in $(seq "$(nproc)"); do
  sh -c 'while :; do :; done' &
  hogs+=($!)
done
echo "window-tests-under-load: $RUNS passes with ${#hogs[@]} CPU-bound processes beside them" >&2
: >"$work/loaded.tsv"
for i in $(seq "$RUNS"); do
  before=$(wc -l <"$work/loaded.tsv")
  run_pass "$work/loaded_$i.log" "$work/loaded.tsv"
  # Keep the log of a pass that had a failure.
  if tail -n +"$((before + 1))" "$work/loaded.tsv" | cut -f3 | grep -qvx Passed; then
    cp "$work/loaded_$i.log" "$BUILD/window-tests-failure-$i.log"
  fi
  echo "  pass $i/$RUNS done" >&2
done
kill "${hogs[@]}" 2>/dev/null || true
hogs=()

awk -F'\t' -v runs="$RUNS" '
  FNR == NR { base[$1] = $2; next }
  { n[$1]++; if ($3 != "Passed") bad[$1]++; if ($2 > worst[$1]) worst[$1] = $2 }
  END {
    printf "%-62s %9s %9s %6s %s\n", "test", "unloaded", "slowest", "ratio", "passed"
    status = 0
    for (t in n) {
      r = base[t] > 0 ? worst[t] / base[t] : 0
      ok = n[t] - bad[t]
      printf "%-62s %8.2fs %8.2fs %5.1fx %d/%d\n", t, base[t], worst[t], r, ok, n[t]
      if (bad[t] > 0 || n[t] != runs) status = 1
      # Below a second, a ratio measures process start-up noise, not the test.
      if (r > 3.0 && worst[t] > 1.0) status = 1
    }
    exit status
  }' "$work/unloaded.tsv" "$work/loaded.tsv" | tee "$BUILD/window-tests-under-load.txt"
