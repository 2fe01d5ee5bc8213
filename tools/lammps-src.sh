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
# the releases lammps-dmp supports (apt picks the exact version from whichever has it). Debian
# testing (forky) has no -updates suite, and the mirror's forky Release may be past its
# Valid-Until (by 44 days on 2026-12-20): its stanza alone does not check that date.
codename=$(. /etc/os-release 2>/dev/null && echo "${VERSION_CODENAME:-}") || codename=""
suites="" testing=""
for s in $codename bookworm trixie forky; do
  case " $suites $testing " in *" $s "*) continue ;; esac
  case $s in
    forky|sid) testing="$testing $s" ;;
    *) suites="$suites $s $s-updates" ;;
  esac
done
mirror=${DMP_DEBIAN_MIRROR:-http://deb.debian.org/debian}
cat > "$cache/apt/deb-src.sources" <<SRC
Types: deb-src
URIs: $mirror
Suites:$suites
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb-src
URIs: $mirror
Suites:$testing
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
Check-Valid-Until: no
SRC
suites="$suites$testing"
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
# Debian's orig tarballs had a top-level folder (lammps-<ver>/src/...) up to 2025; 20260704's
# has none (src/... at its root): find src/pair.h and take what leads to it as the prefix
# (tar reads gzip or xz by itself)
pair_h=$( (tar -tf "$orig" 2>/dev/null || true) | grep -m1 -E '^([^/]+/)?src/pair\.h$' || true)
[ -n "$pair_h" ] || die "$orig has no src/pair.h (at its root or under one folder)"
prefix=${pair_h%src/pair.h}
strip=0
[ -z "$prefix" ] || strip=1
rm -rf "$tree.tmp" && mkdir -p "$tree.tmp"
tar -xf "$orig" -C "$tree.tmp" --strip-components=$strip --wildcards "${prefix}src/*" "${prefix}examples/PACKAGES/sph/*" >&2
[ -f "$tree.tmp/src/pair.h" ] || die "source package of lammps=$src_ver has no src/pair.h"
touch "$tree.tmp/.complete"
rm -rf "$tree" && mv "$tree.tmp" "$tree"
echo "$tree"
