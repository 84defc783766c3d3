#!/usr/bin/env bash
# Installs the Debian 12 packages spatialpin builds against. Idempotent: when
# everything is present it prints nothing and touches nothing.
set -euo pipefail

packages=(
  cmake ninja-build pkg-config g++ make libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libopencv-videoio-dev libopencv-photo-dev libopencv-dnn-dev
  libompl-dev libboost-filesystem-dev libcgal-dev
  libcurl4-openssl-dev libssl-dev nlohmann-json3-dev libcpp-httplib-dev
  libcli11-dev libspdlog-dev libtinygltf-dev libstb-dev libassimp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtorch-dev libopenblas0-pthread
  pybind11-dev python3-dev python3-numpy python3-pytest python3-setuptools python3-venv
)
# The opt-in browser test renders report.html in headless Chromium; the
# package is large, so only `SPATIALPIN_BROWSER_TESTS=1 make test` asks for it.
if [ "${SPATIALPIN_BROWSER_TESTS:-}" = "1" ]; then
  packages+=(chromium)
fi
# `make fuzz` builds with clang and libFuzzer.
if [ "${SPATIALPIN_FUZZ:-}" = "1" ]; then
  packages+=(clang-14 libfuzzer-14-dev libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "spatialpin: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "spatialpin: run as root or install sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "spatialpin: packages installed"
