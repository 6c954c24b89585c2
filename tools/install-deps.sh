#!/usr/bin/env bash
# Installs the Debian packages isph needs; idempotent and silent when nothing is missing.
# `install-deps.sh fuzz` adds clang with libFuzzer and its OpenMP for the fuzz preset (make fuzz).
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev libhypre-dev libmuparser-dev
  libtrilinos-zoltan-dev  # partitions of the particles over MPI ranks (src/isph/distribution/, issue 26)
  openmpi-bin procps  # mpirun/mpiexec for the runs and tests on several ranks; pgrep for one of those tests
  libhdf5-dev zlib1g-dev hdf5-tools  # checkpoints (HDF5, CRC-32); h5dump reads them
  libhdf5-openmpi-dev  # the checkpoint of a run on several MPI ranks, one file written by all (MPI-IO)
  python3-matplotlib python3-numpy
  python3-vtk9  # VTK's own reader opens the snapshots in a test, as ParaView does
  ffmpeg  # tools/animate.py writes MP4 through it (GIF through python3-pil, which python3-matplotlib needs)
)
[ "${1:-}" = fuzz ] && packages+=(clang libclang-rt-dev libomp-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "isph: installing missing Debian packages: ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
