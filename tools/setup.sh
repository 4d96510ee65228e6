#!/usr/bin/env bash
# dexwrench set-up on Debian 12: installs the Debian packages that are missing,
# builds into build/, then runs either the main job or the test suite.
#
#   bash tools/setup.sh run     # install, build, run the default task (drawer pulling: synthesis + MuJoCo)
#   bash tools/setup.sh test    # install, build, run the test suite
#
# Environment: BUILD_DIR (default build), JOBS (default: number of cores),
# DEXWRENCH_CMAKE_ARGS (extra CMake arguments).
set -euo pipefail

mode=${1:-run}
case "$mode" in run|test|build) ;; *) echo "usage: $0 run|test|build" >&2; exit 2 ;; esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}
jobs=${JOBS:-$(nproc)}

# ---- Debian packages -------------------------------------------------------------
packages=(
  build-essential cmake ccache pkg-config
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev
  libqhull-dev libnlopt-dev liburdfdom-dev libtinyxml-dev libceres-dev libembree-dev libfcl-dev libmujoco-dev
  libopenmpi-dev openmpi-bin libopenvdb-dev libboost-dev libassimp-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)
# The test mode also bundles the viewer page (node, npm: three.js) and opens it in headless Chromium;
# a node/npm already installed from elsewhere (e.g. NodeSource, which conflicts with Debian's npm) is kept.
if [ "$mode" = test ]; then
  command -v npm > /dev/null || packages+=(nodejs npm)
  command -v chromium > /dev/null || packages+=(chromium)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# ---- build ------------------------------------------------------------------------
echo "== building in $build_dir"
mkdir -p "$build_dir"
log="$build_dir/configure.log"
# shellcheck disable=SC2086
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${DEXWRENCH_CMAKE_ARGS:-} > "$log" 2>&1 \
  || { cat "$log"; exit 1; }
grep -E "dexwrench:" "$log" || true
cmake --build "$build_dir" -j "$jobs"

# ---- run ----------------------------------------------------------------------------
cd "$root"
if [ "$mode" = test ]; then
  echo "== running the test suite"
  ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
elif [ "$mode" = run ]; then
  echo "== running the main job: synthesize 100 poses pulling a drawer, then evaluate them in MuJoCo"
  "$build_dir/dexwrench" run tasks/table3/drawer.json
fi
