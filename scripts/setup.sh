#!/usr/bin/env bash
# Installs every dependency (Debian packages, idempotent: skips what is installed), then
# configures and builds areabench in Release into build/ (or $AREABENCH_BUILD_DIR).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${AREABENCH_BUILD_DIR:-$here/build}"

packages=(build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libboost-graph-dev libompl-dev libnlopt-cxx-dev coinor-libipopt-dev libpagmo-dev
  libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libsqlite3-dev sqlite3 libopenmpi-dev openmpi-bin python3-jsonschema python3-numpy
  libnetcdf-dev netcdf-bin ferret-datasets
  chromium-headless-shell  # the report is checked in headless Chromium (tests/report)
  time  # /usr/bin/time: per-rank CPU in bench/mpi/mpi_study.sh
  clang-format-14 clang-tidy-14  # the C++ style checks (scripts/check_format.sh, check_tidy.sh; ctest style.*)
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-scipy python3-pytest)  # python/
# gnuplot without its X11/Qt recommendations: reports render SVG/PNG offline.
packages_norec=(gnuplot-nox help2man)  # help2man: the man page (cmake/Install.cmake)

missing=()
for p in "${packages[@]}" "${packages_norec[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  norec=() rec=()
  for p in "${missing[@]}"; do
    if [[ " ${packages_norec[*]} " == *" $p "* ]]; then norec+=("$p"); else rec+=("$p"); fi
  done
  ((${#rec[@]})) && $sudo apt-get install -y -qq "${rec[@]}"
  ((${#norec[@]})) && $sudo apt-get install -y -qq --no-install-recommends "${norec[@]}"
else
  echo "setup: all Debian packages present"
fi

# The HTML report's front-end (ECharts) and its browser test (puppeteer-core) come from the npm
# registry (bench/runner/web/package.json; `npm ci` runs at configure time into the build tree).
# Node.js with npm is on the machine images we use (NodeSource's nodejs package); where it is not,
# Debian's nodejs and npm.
if ! command -v npm > /dev/null; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: installing nodejs npm (the report's front-end comes from the npm registry)"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq nodejs npm
fi

jobs="${AREABENCH_JOBS:-$(nproc)}"
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"
