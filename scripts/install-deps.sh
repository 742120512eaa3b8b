#!/usr/bin/env bash
# Installs every Debian package itmnav needs to build, test and benchmark.
# Idempotent and non-interactive. Usage: scripts/install-deps.sh [--no-peers]
#   --no-peers  skip the benchmark/oracle peers (VTK, CGAL, OpenMesh, meshoptimizer, Open3D)
set -euo pipefail

core=(
  build-essential cmake pkg-config git
  libeigen3-dev libnanoflann-dev libembree-dev libgdal-dev gdal-bin libsqlite3-dev
  libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev libyaml-cpp-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  slurm-wlm munge
  libcpp-httplib-dev nodejs chromium
  clang libclang-rt-14-dev
)
peers=(libvtk9-dev libcgal-dev libgmp-dev libmpfr-dev libopenmesh-dev libmeshoptimizer-dev libopen3d-dev)

want=("${core[@]}")
if [[ "${1:-}" != "--no-peers" ]]; then want+=("${peers[@]}"); fi

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The console's page needs npm: part of the nodejs package where that comes from NodeSource, a
# package of its own in Debian.
if ! command -v npm > /dev/null; then missing+=(npm); fi
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#want[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
