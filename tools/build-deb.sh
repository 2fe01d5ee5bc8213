#!/usr/bin/env bash
# Build the Debian package of lammps-dmp: target/deb/lammps-dmp_<version>+deb<N>_<arch>.deb
# (N: the Debian release it is built on, 12, 13, or 14 for testing)
#
#   tools/build-deb.sh            (builds the plugin first: cargo build --release)
#   apt install ./target/deb/lammps-dmp_<version>+deb<N>_amd64.deb
#
# What goes where (Debian's lammps has no plugin folder of its own; LAMMPS versions with
# LAMMPS_PLUGIN_PATH auto-load any *plugin.so in the folders it names, and this one follows
# the layout other distributions use for LAMMPS plugins, lib/<multiarch>/lammps/plugins):
#   /usr/lib/<multiarch>/lammps/plugins/libdmpplugin.so   the plugin (`plugin load` this path)
#   /usr/bin/lmp-dmp                                       the wrapper (bin/lmp-dmp, unchanged:
#                                                          it finds the plugin folder above)
#   /usr/lib/python3/dist-packages/lammps_dmp/             the Python module
#   /usr/lib/<multiarch>/cmake/LammpsDmp/                  find_package(LammpsDmp) (forwarders
#                                                          in /usr/share/cmake/LammpsDmp/)
#   /usr/share/doc/lammps-dmp/                             README.md, doc/ (one page per style),
#                                                          examples/, copyright
# The plugin is compiled against the src/ tree of the installed lammps, so the package depends
# on exactly that version of lammps and its library package (liblammps0, liblammps0t64). Needs only Debian packages: dpkg-dev
# (dpkg-shlibdeps, dpkg-architecture), binutils, gzip (tools/setup.sh installs them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
die() { echo "build-deb: $*" >&2; exit 2; }

for tool in dpkg-deb dpkg-shlibdeps dpkg-architecture dpkg-query strip; do
  command -v "$tool" >/dev/null || die "$tool not found: apt-get install dpkg-dev binutils (or run tools/setup.sh)"
done

if [ "${DMP_DEB_NO_BUILD:-0}" != 1 ]; then
  cargo build --release --quiet
fi
plugin=target/release/libdmpplugin.so
[ -f "$plugin" ] || die "$plugin not found: run cargo build --release"

version=$(sed -n 's/^version *= *"\([^"]*\)".*/\1/p' Cargo.toml | head -n1)
[ -n "$version" ] || die "no version in Cargo.toml"
# the package's version names the Debian release it was built for (0.1.0+deb12, +deb13, and
# +deb14 for testing, forky): each depends on its own release's exact lammps, so the packages of
# the releases must be told apart (and they sort in release order)
codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
case $codename in
  bookworm) release=12 ;;
  trixie) release=13 ;;
  forky) release=14 ;;
  *) release=$(. /etc/os-release && echo "${VERSION_ID:-}"); release=${release%%.*} ;;
esac
case $release in
  ''|*[!0-9]*) die "cannot tell the Debian release from /etc/os-release (codename '$codename')" ;;
esac
deb_version=$version+deb$release
arch=$(dpkg-architecture -qDEB_HOST_ARCH)
multiarch=$(dpkg-architecture -qDEB_HOST_MULTIARCH)
lammps_version=$(dpkg-query -W -f='${Version}' lammps 2>/dev/null) || die "Debian package lammps is not installed"
# the library package's name has changed between releases (liblammps0, Debian 13's liblammps0t64)
liblammps_pkg=$(dpkg-query -S "/usr/lib/$multiarch/liblammps.so.0" 2>/dev/null | cut -d: -f1 | head -n1)
[ -n "$liblammps_pkg" ] || die "no installed Debian package holds /usr/lib/$multiarch/liblammps.so.0"
liblammps_version=$(dpkg-query -W -f='${Version}' "$liblammps_pkg" 2>/dev/null) || die "Debian package $liblammps_pkg is not installed"
[ "$lammps_version" = "$liblammps_version" ] || die "lammps ($lammps_version) and $liblammps_pkg ($liblammps_version) differ"

plugdir=usr/lib/$multiarch/lammps/plugins
python_installed=$(cd python && /usr/bin/python3 -c 'import lammps_dmp; print(lammps_dmp.INSTALLED)')
[ "$python_installed" = "/$plugdir/libdmpplugin.so" ] \
  || die "python/lammps_dmp/__init__.py looks for the installed plugin at '$python_installed', the package puts it at /$plugdir/libdmpplugin.so"

out=target/deb
stage=$out/stage
rm -rf "$stage"
mkdir -p "$stage/DEBIAN" "$stage/$plugdir" "$stage/usr/bin" "$stage/usr/lib/python3/dist-packages/lammps_dmp" \
  "$stage/usr/lib/$multiarch/cmake/LammpsDmp" "$stage/usr/share/doc/lammps-dmp/doc"

# the plugin, without its debugging information (the release profile keeps line tables)
install -m 0644 "$plugin" "$stage/$plugdir/libdmpplugin.so"
strip --strip-debug --remove-section=.comment --remove-section=.note "$stage/$plugdir/libdmpplugin.so"
install -m 0755 bin/lmp-dmp "$stage/usr/bin/lmp-dmp"
install -m 0644 python/lammps_dmp/__init__.py "$stage/usr/lib/python3/dist-packages/lammps_dmp/__init__.py"
install -m 0644 cmake/LammpsDmpConfig.cmake "$stage/usr/lib/$multiarch/cmake/LammpsDmp/"
sed "s/@LAMMPS_DMP_VERSION@/$version/" cmake/LammpsDmpConfigVersion.cmake \
  > "$stage/usr/lib/$multiarch/cmake/LammpsDmp/LammpsDmpConfigVersion.cmake"
# CMake searches lib/<multiarch>/cmake only once a language is enabled; projects without one
# (project(x NONE): decks run by CTest) find these forwarders in share/cmake
mkdir -p "$stage/usr/share/cmake/LammpsDmp"
for f in LammpsDmpConfig.cmake LammpsDmpConfigVersion.cmake; do
  printf '# installed by lammps-dmp: the real file is in lib/%s/cmake/LammpsDmp\ninclude("${CMAKE_CURRENT_LIST_DIR}/../../../lib/%s/cmake/LammpsDmp/%s")\n' \
    "$multiarch" "$multiarch" "$f" > "$stage/usr/share/cmake/LammpsDmp/$f"
done

# documentation and examples: the files git tracks (or, outside git, what is there)
docs=$stage/usr/share/doc/lammps-dmp
install -m 0644 README.md "$docs/README.md"
if git rev-parse --git-dir >/dev/null 2>&1; then
  files=$(git ls-files doc examples)
else
  files=$(find doc examples -type f ! -name '*.pyc')
fi
for f in $files; do
  [ -f "$f" ] || continue
  mode=0644; [ -x "$f" ] && mode=0755
  install -D -m "$mode" "$f" "$docs/$f"
done
cat > "$docs/examples/README.installed" <<EOF
The examples of lammps-dmp $version. Each directory holds a deck (in.*) that runs with the
installed wrapper; copy the directory somewhere writable first:

    cp -r /usr/share/doc/lammps-dmp/examples/kv_ring ~/kv_ring && cd ~/kv_ring
    lmp-dmp -in in.kv_ring
    mpirun -np 2 lmp-dmp -in in.kv_ring

The 'run' scripts are written for a source checkout of lammps-dmp (they build it first).
The style documentation is in /usr/share/doc/lammps-dmp/doc/README.md.
EOF
gzip -9n -c > "$docs/changelog.gz" <<EOF
lammps-dmp ($deb_version) unstable; urgency=medium

  * Package built by tools/build-deb.sh from $(git rev-parse --short HEAD 2>/dev/null || echo "a source tree")
    against lammps $lammps_version.

 -- lammps-dmp developers <lammps-dmp@localhost>  $(date -R -d "@${SOURCE_DATE_EPOCH:-$(git log -1 --format=%ct 2>/dev/null || date +%s)}")
EOF
cat > "$docs/copyright" <<EOF
Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/
Upstream-Name: lammps-dmp
Comment: SPH and discrete-multiphysics styles for Debian's LAMMPS, as a plugin. The plugin is
 compiled against the headers of Debian's lammps source package (GPL-2), which are not shipped.

Files: *
Copyright: lammps-dmp developers
License: GPL-2
 This program is free software; you can redistribute it and/or modify it under the terms of
 version 2 of the GNU General Public License as published by the Free Software Foundation.
 .
 On Debian systems, the full text of the GNU General Public License version 2 can be found in
 /usr/share/common-licenses/GPL-2.
EOF

# shared-library dependencies as dpkg-shlibdeps finds them, then the exact LAMMPS the plugin
# was compiled against (liblammps has no stable C++ ABI: the class layouts must match)
shl=$out/shlibdeps
rm -rf "$shl" && mkdir -p "$shl/debian"
printf 'Source: lammps-dmp\n\nPackage: lammps-dmp\nArchitecture: any\n' > "$shl/debian/control"
shlibs=$(cd "$shl" && dpkg-shlibdeps -O "$root/$stage/$plugdir/libdmpplugin.so" 2>/dev/null | sed -n 's/^shlibs:Depends=//p')
[ -n "$shlibs" ] || die "dpkg-shlibdeps found no dependencies of the plugin"
depends=$(echo "$shlibs" | tr ',' '\n' | sed 's/^ *//' | grep -v "^$liblammps_pkg\b" | paste -sd, | sed 's/,/, /g')
depends="lammps (= $lammps_version), $liblammps_pkg (= $lammps_version), $depends"

installed_size=$(du -sk --exclude=DEBIAN "$stage" | cut -f1)
cat > "$stage/DEBIAN/control" <<EOF
Package: lammps-dmp
Version: $deb_version
Architecture: $arch
Maintainer: lammps-dmp developers <lammps-dmp@localhost>
Installed-Size: $installed_size
Depends: $depends
Recommends: python3-lammps (= $lammps_version), python3-numpy
Suggests: cmake, python3-matplotlib
Section: science
Priority: optional
Description: SPH and discrete-multiphysics styles for Debian's LAMMPS (plugin)
 Smoothed particle hydrodynamics and the discrete-multiphysics styles of Albano et al.
 (ChemEngineering 2021, 5, 30) for the stock Debian LAMMPS, loaded as a plugin without
 rebuilding LAMMPS: atom_style sph, fix sph, the sph/* pair styles (Tait water, Morris
 viscosity, ideal gas, Lennard-Jones fluid, density summation, heat conduction, NASG liquid,
 liquid-gas heat exchange), the sph/*/atom computes and bond_style kv (Kelvin-Voigt).
 .
 lmp-dmp runs /usr/bin/lmp with every style available; "plugin load
 /$plugdir/libdmpplugin.so" loads it into a LAMMPS with a plugin command, and the
 lammps_dmp Python module into python3-lammps. Built for lammps $lammps_version.
EOF
# the byte code Python writes beside the module when root imports it is not in the package's
# file list: remove it with the package, as py3clean does for Debian's Python packages
cat > "$stage/DEBIAN/prerm" <<'EOF'
#!/bin/sh
set -e
rm -rf /usr/lib/python3/dist-packages/lammps_dmp/__pycache__
EOF
chmod 0755 "$stage/DEBIAN/prerm"
(cd "$stage" && find usr -type f -print0 | sort -z | xargs -0 md5sum) > "$stage/DEBIAN/md5sums"

deb=$out/lammps-dmp_${deb_version}_${arch}.deb
dpkg-deb --root-owner-group -Zxz --build "$stage" "$deb" >/dev/null
echo "$root/$deb"
