#!/usr/bin/env bash
# Idempotent setup on Debian 12: installs the missing packages with apt-get,
# configures and builds Ossa into build/ (or $OSSA_BUILD_DIR).
#   scripts/setup.sh            install + configure + build
#   OSSA_SANITIZE=ON scripts/setup.sh   the same with ASan+UBSan (build-asan/)
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  cmake ninja-build g++ pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools
  libglm-dev libglfw3-dev libpugixml-dev libpng-dev libjpeg62-turbo-dev libopenimageio-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libspdlog-dev libimgui-dev
  libmeshoptimizer-dev
  xvfb xauth openbox x11-utils libx11-dev
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "ossa setup: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

BUILD_DIR=${OSSA_BUILD_DIR:-build}
ARGS=(-G Ninja -DCMAKE_BUILD_TYPE=${OSSA_BUILD_TYPE:-RelWithDebInfo})
if [ "${CI:-}" = "true" ]; then ARGS+=(-DOSSA_WERROR=ON); fi
if [ "${OSSA_SANITIZE:-OFF}" = "ON" ]; then
  BUILD_DIR=${OSSA_BUILD_DIR:-build-asan}
  ARGS+=(-DOSSA_SANITIZE=ON -DOSSA_BUILD_BENCH=OFF)
fi
cmake -S . -B "$BUILD_DIR" "${ARGS[@]}" >&2
cmake --build "$BUILD_DIR" -j"$(nproc)" >&2
echo "$BUILD_DIR"
