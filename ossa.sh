#!/usr/bin/env bash
# The two quick-start commands (see README):
#   ./ossa.sh run    set up, then show the sample character walking: in a window
#                    when there is a display, otherwise PNG frames in ./frames
#   ./ossa.sh test   set up, then run the whole test suite
set -euo pipefail
cd "$(dirname "$0")"
cmd=${1:-run}
shift || true
# How long each part took, printed at the end of `test` (docs/reliability.md, "CI time").
times=()
phase_start=$SECONDS
phase_done() {
  times+=("$(printf '%-14s %5d s' "$1" $((SECONDS - phase_start)))")
  phase_start=$SECONDS
}
print_times() {
  echo "ossa.sh: time per part (total $SECONDS s):" >&2
  printf '  %s\n' "${times[@]}" >&2
}
build=$(scripts/setup.sh)
phase_done "setup+build"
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
    # Window tests start their own X server (and window manager) when they need
    # one (tests/support/x-session.sh), so the suite needs no display.
    ctest --test-dir "$build" --output-on-failure -j2 "$@"
    phase_done "tests"
    # CI (or OSSA_FULL_TESTS=1): the same suite again under ASan+UBSan with leak
    # detection, then 120 s of fuzzing, split between the COLLADA and glTF
    # importers (docs/reliability.md).
    if [ "${CI:-}" = "true" ] || [ "${OSSA_FULL_TESTS:-0}" = "1" ]; then
      asan=$(OSSA_SANITIZE=ON scripts/setup.sh)
      phase_done "asan build"
      export ASAN_OPTIONS="detect_leaks=1:detect_stack_use_after_return=0:verify_asan_link_order=0"
      # The Vulkan loader dlclose()s lavapipe at vkDestroyInstance, so its
      # process-lifetime allocations show up as leaks from "<unknown module>"
      # that no suppression can name. Preloading the driver keeps it mapped,
      # and lsan.supp can then suppress it by name (verify_asan_link_order=0:
      # libasan need not come first).
      lvp=/usr/lib/x86_64-linux-gnu/libvulkan_lvp.so
      if [ -f "$lvp" ]; then export LD_PRELOAD="$lvp${LD_PRELOAD:+:$LD_PRELOAD}"; fi
      export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
      export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitizers/ubsan.supp"
      # OSSA_ASAN_CTEST_ARGS: extra ctest arguments for this pass (e.g. -R Soak).
      asan_args_arr=()
      if [ -n "${OSSA_ASAN_CTEST_ARGS:-}" ]; then read -r -a asan_args_arr <<<"$OSSA_ASAN_CTEST_ARGS"; fi
      # --repeat until-pass:2: a test that fails is run once more, alone in its
      # process. LeakSanitizer's exit-time tracer has crashed once under load
      # ("Tracer caught signal 11") after a test had passed (docs/reliability.md);
      # a real failure fails twice.
      ctest --test-dir "$asan" --output-on-failure -j2 --timeout 900 --repeat until-pass:2 "${asan_args_arr[@]}" "$@"
      phase_done "asan tests"
      unset LD_PRELOAD ASAN_OPTIONS LSAN_OPTIONS UBSAN_OPTIONS
      scripts/fuzz.sh "${OSSA_CI_FUZZ_SECONDS:-120}"
      phase_done "fuzz"
    fi
    print_times
    ;;
  *)
    echo "usage: ./ossa.sh run|test [args...]" >&2
    exit 2
    ;;
esac
