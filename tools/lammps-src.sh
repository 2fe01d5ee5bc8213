#!/usr/bin/env bash
# Fetch and cache the src/ tree (and examples) of Debian's source package for the
# *installed* lammps, without touching the system's apt configuration.
#   tools/lammps-src.sh CACHE_DIR   -> prints the path of the extracted tree (…/lammps-<ver>)
# Exit status 2 with a message on stderr when something is missing.
set -euo pipefail
cache=${1:?usage: lammps-src.sh CACHE_DIR}
die() { echo "lammps-dmp: $*" >&2; exit 2; }

command -v dpkg-query >/dev/null || die "dpkg-query not found: lammps-dmp targets Debian's lammps package"
bin_ver=$(dpkg-query -W -f='${Status} ${Version}' lammps 2>/dev/null | awk '/install ok installed/{print $4}') || true
[ -n "$bin_ver" ] || die "Debian package 'lammps' is not installed: apt-get install lammps liblammps-dev openmpi-bin libopenmpi-dev"
dpkg-query -W -f='${Status}' liblammps-dev 2>/dev/null | grep -q "install ok installed" \
  || die "Debian package 'liblammps-dev' is not installed: apt-get install liblammps-dev"
# a binNMU (+bN) shares the source version of its source package
src_ver=$(dpkg-query -W -f='${source:Version}' lammps)

tree="$cache/lammps-$src_ver"
# the upstream part of the version names the orig tarball (no epoch, no Debian revision)
up_ver=${src_ver#*:}; up_ver=${up_ver%-*}
if [ -f "$tree/.complete" ]; then echo "$tree"; exit 0; fi

mkdir -p "$cache/apt/lists/partial" "$cache/apt/cache/archives/partial" "$cache/dl"
# the suites that may hold the installed version's source: this system's release first, then
# the releases lammps-dmp supports (apt picks the exact version from whichever has it)
codename=$(. /etc/os-release 2>/dev/null && echo "${VERSION_CODENAME:-}") || codename=""
suites=""
for s in $codename bookworm trixie; do
  case " $suites " in *" $s "*) ;; *) suites="$suites $s $s-updates" ;; esac
done
cat > "$cache/apt/deb-src.sources" <<SRC
Types: deb-src
URIs: ${DMP_DEBIAN_MIRROR:-http://deb.debian.org/debian}
Suites:$suites
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
opts=(-o "Dir::Etc::SourceList=$cache/apt/deb-src.sources" -o Dir::Etc::SourceParts=/dev/null
      -o "Dir::State::Lists=$cache/apt/lists" -o "Dir::Cache=$cache/apt/cache"
      -o APT::Sandbox::User=root -qq)
if ! ls "$cache"/dl/lammps_"$up_ver".orig.tar.* >/dev/null 2>&1; then
  apt-get "${opts[@]}" update >&2 || die "cannot read Debian's deb-src index (network?)"
  # (apt-get may fail on a missing .dsc after it fetched the tarballs: judge by the files)
  (cd "$cache/dl" && apt-get "${opts[@]}" source --download-only "lammps=$src_ver" >&2) || true
  ls "$cache"/dl/lammps_"$up_ver".orig.tar.* >/dev/null 2>&1 \
    || die "no Debian source package for lammps=$src_ver in the suites$suites: lammps-dmp needs a lammps version whose source Debian still serves"
fi
orig=$(ls "$cache"/dl/lammps_"$up_ver".orig.tar.* | head -n1)
rm -rf "$tree.tmp" && mkdir -p "$tree.tmp"
tar -xf "$orig" -C "$tree.tmp" --strip-components=1 --wildcards '*/src/*' '*/examples/PACKAGES/sph/*' >&2
[ -f "$tree.tmp/src/pair.h" ] || die "source package of lammps=$src_ver has no src/pair.h"
touch "$tree.tmp/.complete"
rm -rf "$tree" && mv "$tree.tmp" "$tree"
echo "$tree"
