#!/usr/bin/env bash
# Builds the libFuzzer targets for the importers into build-fuzz/ (clang++,
# ASan + UBSan) and runs them for SECONDS in all (default 60) with one worker.
#   scripts/fuzz.sh 120            # both importers, the time split between them
#   scripts/fuzz.sh 120 gltf       # one importer: collada or gltf
# With both, COLLADA gets SECONDS/2 rounded up and glTF the rest (glTF only when
# the build has the glTF importer; otherwise COLLADA gets it all).
# Seeds: COLLADA: ../shared/corpus/**/*.dae, tests/fuzz/seeds/, tests/hostile/*.dae;
# glTF: ../shared/corpus-gltf/**/*.gl{tf,b}, tests/fuzz/seeds-gltf/, tests/hostile/gltf/.
# The growing corpus is kept in build-fuzz/corpus[-gltf]/ (not in git); crashes,
# hangs and OOMs are written to tests/fuzz/crashes/ and the script exits non-zero.
# Environment: OSSA_FUZZ_BUILD_DIR (build-fuzz), OSSA_FUZZ_JOBS (build -j, 2),
# OSSA_FUZZ_ARGS (extra libFuzzer flags).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TO_RUN=${1:-60}
WHICH=${2:-all}
case "$WHICH" in all | collada | gltf) ;; *) echo "usage: scripts/fuzz.sh [SECONDS] [all|collada|gltf]" >&2; exit 2 ;; esac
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
targets=()
[ "$WHICH" != gltf ] && targets+=(fuzz_collada)
if [ "$WHICH" != collada ]; then
  if cmake --build "$BUILD" --target help 2>/dev/null | grep -q 'fuzz_gltf'; then
    targets+=(fuzz_gltf)
  elif [ "$WHICH" = gltf ]; then
    echo "ossa fuzz: error: this build has no glTF importer (fuzz_gltf)" >&2
    exit 1
  fi
fi
cmake --build "$BUILD" --target "${targets[@]}" -j"${OSSA_FUZZ_JOBS:-2}" >&2
echo "ossa fuzz: toolchain and build took $((SECONDS - build_start)) s" >&2

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
CRASHES=tests/fuzz/crashes
mkdir -p "$CRASHES"

# fuzz TARGET SECONDS SUFFIX FIND-ARGS...: copies the seeds found by `find
# FIND-ARGS` into build-fuzz/seeds SUFFIX, runs TARGET, logs the run.
fuzz() {
  local target=$1 secs=$2 suffix=$3
  shift 3
  local seeds="$BUILD/seeds$suffix" corpus="$BUILD/corpus$suffix" i=0 rc execs
  rm -rf "$seeds"
  mkdir -p "$seeds" "$corpus"
  while IFS= read -r -d '' f; do
    cp "$f" "$seeds/$(printf '%04d' $i)-$(basename "$f")"
    i=$((i + 1))
  done < <(find "$@" -size -256k -print0 2>/dev/null)
  echo "ossa fuzz: $target: $i seed files, running $secs s" >&2
  set +e
  # shellcheck disable=SC2086
  "$BUILD/tests/fuzz/$target" "$corpus" "$seeds" \
    -max_total_time="$secs" -max_len=262144 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$CRASHES/$target-" ${OSSA_FUZZ_ARGS:-} 2>&1 | tee "$BUILD/last-run$suffix.log" >&2
  rc=${PIPESTATUS[0]}
  set -e
  # One line per run (date, seconds asked, executions, exit status, target) for docs/reliability.md.
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$BUILD/last-run$suffix.log" | tail -1)
  printf '%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$secs" "${execs:-?}" "$rc" "$target" >> "$BUILD/runs.tsv"
  if [ "$rc" -ne 0 ]; then
    echo "ossa fuzz: $target found a problem (exit $rc); see $CRASHES/ and $BUILD/last-run$suffix.log" >&2
    exit "$rc"
  fi
  echo "ossa fuzz: $target: no crash in $secs s" >&2
}

collada_secs=$SECONDS_TO_RUN
gltf_secs=0
if [ ${#targets[@]} -eq 2 ]; then
  collada_secs=$(((SECONDS_TO_RUN + 1) / 2))
  gltf_secs=$((SECONDS_TO_RUN - collada_secs))
elif [ "${targets[0]}" = fuzz_gltf ]; then
  collada_secs=0
  gltf_secs=$SECONDS_TO_RUN
fi
if [ "$collada_secs" -gt 0 ]; then
  fuzz fuzz_collada "$collada_secs" "" ../shared/corpus tests/fuzz/seeds tests/hostile -type f \
    \( -iname '*.dae' -o -iname '*.xml' \)
fi
if [ "$gltf_secs" -gt 0 ]; then
  fuzz fuzz_gltf "$gltf_secs" "-gltf" ../shared/corpus-gltf tests/fuzz/seeds-gltf tests/hostile/gltf -type f \
    \( -iname '*.gltf' -o -iname '*.glb' \)
fi
