#!/usr/bin/env bash
# Install what lammps-dmp needs on Debian 12 or 13, if it is missing: LAMMPS and its -dev
# package, Open MPI, python3-lammps, python3-matplotlib (for tests/plot_*.py and the plots of
# examples/nasg_cavity), for the packaging (tools/build-deb.sh) and its tests dpkg-dev and
# cmake, and valgrind (tests/test_valgrind.py). Rust crates are fetched by cargo itself.
set -euo pipefail
need=()
for p in lammps liblammps-dev openmpi-bin libopenmpi-dev python3-lammps python3-matplotlib dpkg-dev cmake valgrind; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "lammps-dmp setup: installing ${need[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
fi
if ! command -v cargo >/dev/null; then
  echo "lammps-dmp setup: cargo not found; install a Rust toolchain (https://rustup.rs, Rust >= 1.80)" >&2
  exit 2
fi
