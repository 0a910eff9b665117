#!/usr/bin/env bash
# Installs every Debian package mmprint needs (non-interactive apt-get, as root) and builds
# it into build/ (Release, with tests and benchmarks). Safe to run again: packages already
# installed are not fetched again, and the build is incremental.
#
#   scripts/setup.sh            install what is missing, then build
#   scripts/setup.sh --deps     install only
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake ninja-build g++ pkg-config   # toolchain
  libeigen3-dev libfmt-dev libyaml-cpp-dev libcli11-dev libboost-dev  # libraries (Boost for Asio)
  libopencv-dev                      # the cameras (vision/, mmprint-vision); test_plot reads PNGs with it
  libcairo2-dev fonts-dejavu-core    # `mmprint plot`'s figures (PNG and SVG) and their font
  libgtest-dev libbenchmark-dev      # tests and benchmarks
  liborocos-kdl-dev                  # the peer of bench/bench_kinematics
  clang-14 libfuzzer-14-dev libclang-rt-14-dev  # fuzzing (libFuzzer) and sanitizers
  llvm-14                            # llvm-symbolizer: the sanitizers' reports with names
  python3 python3-yaml               # the independent contract checker the tests run (MMCHECK)
  gcc-avr avr-libc binutils-avr      # the bridge firmware, and the protocol codec it shares
  libsimavr-dev libelf-dev           # the firmware's image in an emulated AVR (sim --firmware)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: run as root (apt-get install needs it), or install: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
[ "${1:-}" = "--deps" ] && exit 0

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build
