#!/usr/bin/env bash
# Builds the libFuzzer target for the COLLADA importer into build-fuzz/ (clang++,
# ASan + UBSan) and runs it for SECONDS (default 60) with one worker.
#   scripts/fuzz.sh 120
# Seeds: ../shared/corpus/**/*.dae, tests/fuzz/seeds/, tests/hostile/*.dae.
# The growing corpus is kept in build-fuzz/corpus/ (not in git); crashes, hangs
# and OOMs are written to tests/fuzz/crashes/ and the script exits non-zero.
# Environment: OSSA_FUZZ_BUILD_DIR (build-fuzz), OSSA_FUZZ_JOBS (build -j, 2),
# OSSA_FUZZ_ARGS (extra libFuzzer flags).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TO_RUN=${1:-60}
build_start=$SECONDS
BUILD=${OSSA_FUZZ_BUILD_DIR:-build-fuzz}
# Debian 12's default clang++ is 14, whose libstdc++ 12 headers lack
# std::source_location (it needs __builtin_source_location, clang >= 15), so
# the engine does not compile with it: use clang++-16 (installed when missing).
# Prints the first usable compiler, or nothing; always returns 0 (under set -e a
# failing last test would end the script before the install branch below).
pick_cxx() {
  local c
  for c in "${OSSA_FUZZ_CXX:-}" clang++-16 clang++-19 clang++-18 clang++-17 clang++-15; do
    if [ -n "$c" ] && command -v "$c" >/dev/null; then
      command -v "$c"
      return 0
    fi
  done
  return 0
}
CXX_BIN=$(pick_cxx)
if [ -z "$CXX_BIN" ]; then
  echo "ossa fuzz: installing clang-16 and libclang-rt-16-dev (libFuzzer)" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang-16 libclang-rt-16-dev >&2
  CXX_BIN=$(pick_cxx)
  if [ -z "$CXX_BIN" ]; then
    echo "ossa fuzz: error: clang++-16 is still missing after installing clang-16" >&2
    exit 1
  fi
fi
# Sanitize everything (coverage for libFuzzer, ASan/UBSan for bugs), but only
# the fuzz executable links the libFuzzer main (tests/fuzz/CMakeLists.txt).
FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -Wno-unknown-warning-option"
GEN=()
command -v ninja >/dev/null && GEN=(-G Ninja)
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD" "${GEN[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER="$CXX_BIN" -DCMAKE_CXX_FLAGS="$FLAGS" \
    -DOSSA_FUZZ=ON -DOSSA_BUILD_APP=OFF -DOSSA_BUILD_TESTS=OFF -DOSSA_BUILD_BENCH=OFF >&2
fi
cmake --build "$BUILD" --target fuzz_collada -j"${OSSA_FUZZ_JOBS:-2}" >&2
echo "ossa fuzz: toolchain and build took $((SECONDS - build_start)) s" >&2

SEEDS="$BUILD/seeds"
CORPUS="$BUILD/corpus"
CRASHES=tests/fuzz/crashes
rm -rf "$SEEDS"
mkdir -p "$SEEDS" "$CORPUS" "$CRASHES"
i=0
while IFS= read -r -d '' f; do
  cp "$f" "$SEEDS/$(printf '%04d' $i)-$(basename "$f")"
  i=$((i + 1))
done < <(find ../shared/corpus tests/fuzz/seeds tests/hostile -type f \( -iname '*.dae' -o -iname '*.xml' \) -size -256k -print0 2>/dev/null)
echo "ossa fuzz: $i seed files, running $SECONDS_TO_RUN s" >&2

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
set +e
# shellcheck disable=SC2086
"$BUILD/tests/fuzz/fuzz_collada" "$CORPUS" "$SEEDS" \
  -max_total_time="$SECONDS_TO_RUN" -max_len=262144 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$CRASHES/" ${OSSA_FUZZ_ARGS:-} 2>&1 | tee "$BUILD/last-run.log" >&2
rc=${PIPESTATUS[0]}
set -e
# One line per run (date, seconds asked, executions, exit status) for docs/reliability.md.
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$BUILD/last-run.log" | tail -1)
printf '%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$SECONDS_TO_RUN" "${execs:-?}" "$rc" >> "$BUILD/runs.tsv"
if [ "$rc" -ne 0 ]; then
  echo "ossa fuzz: the fuzzer found a problem (exit $rc); see $CRASHES/ and $BUILD/last-run.log" >&2
  exit "$rc"
fi
echo "ossa fuzz: no crash in $SECONDS_TO_RUN s" >&2
