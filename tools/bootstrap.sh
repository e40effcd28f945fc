#!/usr/bin/env bash
# tumbler set-up on a fresh Debian 12 machine, in one command:
#   bash tools/bootstrap.sh run    install what is missing, build, run the default scene
#   bash tools/bootstrap.sh test   install what is missing, build, run the whole test suite
#   bash tools/bootstrap.sh build  install what is missing and build
# Environment: BUILD_DIR (default build), JOBS (default: all cores).
set -euo pipefail
mode=${1:-run}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$here/build}
jobs=${JOBS:-$(nproc)}

packages=(build-essential cmake pkg-config git petsc-dev libeigen3-dev catch2 libhdf5-openmpi-dev openmpi-bin
          python3 python3-numpy python3-matplotlib python3-h5py clang-format-14)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd=sudo
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"

case "$mode" in
  build) ;;
  run)
    cd "$here"
    "$build/tumbler" -output_dir tumbler-output
    echo "outputs in $here/tumbler-output (timeseries.csv, summary.json, particles.xdmf for ParaView)"
    ;;
  test)
    cd "$build"
    ctest -j "$jobs" --output-on-failure --timeout 600
    ;;
  *) echo "usage: $0 run|test|build" >&2; exit 2 ;;
esac
