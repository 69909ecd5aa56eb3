#!/usr/bin/env bash
# Instruction-level profile of one import (docs/performance.md, "The importer"):
#   scripts/callgrind_import.sh [MODEL] [BUILD_DIR]
# Runs `ossa inspect MODEL --json` under callgrind, counting only inside
# ColladaImporter::import, and prints the top functions. Build with symbols for
# line-level annotation: cmake -B build-perf -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g
# valgrind cannot decode `rdtscp`, which libhwy (loaded through OpenImageIO, only
# when a model has a texture that is not PNG) executes in its static initialisers:
# a tiny preloaded library answers its two timer queries with constants instead.
set -euo pipefail
cd "$(dirname "$0")/.."
MODEL=${1:-../shared/corpus/SaschaWillems_Vulkan/data/models/astroboy/astroBoy_walk.dae}
BUILD=${2:-build-bench}
command -v valgrind >/dev/null || { echo "callgrind_import: valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
cmake --build "$BUILD" --target ossa >&2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/hwyshim.cpp" <<'CPP'
#include <cstdint>
namespace hwy { namespace platform {
std::uint64_t TimerResolution() { return 1; }
double InvariantTicksPerSecond() { return 1e9; }
} }
CPP
g++ -shared -fPIC -O2 -o "$tmp/hwyshim.so" "$tmp/hwyshim.cpp"
LD_PRELOAD="$tmp/hwyshim.so" valgrind --tool=callgrind --branch-sim=yes --callgrind-out-file="$tmp/cg.out" \
  "--toggle-collect=ossa::ColladaImporter::import*" "$BUILD/app/ossa" inspect "$MODEL" --json >/dev/null 2>"$tmp/valgrind.log" ||
  { cat "$tmp/valgrind.log" >&2; exit 1; }
cp "$tmp/cg.out" callgrind.import.out
callgrind_annotate callgrind.import.out | sed -n '/PROGRAM TOTALS/p;/file:function/,$p' | head -40
echo "full profile: callgrind.import.out (callgrind_annotate --auto=yes callgrind.import.out)" >&2
