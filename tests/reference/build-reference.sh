#!/usr/bin/env bash
# Build the *reference* for lammps-dmp's A/B tests (test infrastructure only).
#
# Compiles upstream's SPH package (where the stock LAMMPS lacks it: Debian 12) and PLUGIN
# command from Debian's source package of the installed lammps (fetched by
# tools/lammps-src.sh, never copied into this repository) into preloadable libraries for the
# stock /usr/bin/lmp:
#   target/reference/libsphref.so     upstream SPH styles (compiled, or the stock binary's
#                                     built-in ones: Debian 13) + the pre-2020 "meso" names
#   target/reference/libpluginref.so  upstream `plugin` command
# Use them through tests/reference/lmp-ref and tests/reference/lmp-pluginref.
# Idempotent: only what is out of date is rebuilt.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
out="$root/target/reference"
cache="$root/target/lammps-src"

die() { echo "build-reference: error: $*" >&2; exit 1; }

tree=$("$root/tools/lammps-src.sh" "$cache") || die "cannot fetch LAMMPS sources (tools/lammps-src.sh failed, see above)"
src="$tree/src"
[ -d "$src/SPH" ] || die "no SPH package in $src"
[ -f "$src/PLUGIN/plugin.cpp" ] || die "no PLUGIN package in $src"

CXX=${CXX:-}
if [ -z "$CXX" ]; then
  if command -v mpicxx >/dev/null; then CXX=mpicxx
  else die "mpicxx not found: apt-get install libopenmpi-dev"; fi
fi
command -v "$CXX" >/dev/null || die "compiler '$CXX' not found"

multiarch=$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || gcc -print-multiarch)
libdir=/usr/lib/$multiarch
if [ -e "$libdir/liblammps.so" ]; then liblammps=(-llammps)
elif [ -e "$libdir/liblammps.so.0" ]; then liblammps=("$libdir/liblammps.so.0")
else die "liblammps.so.0 not found in $libdir: apt-get install liblammps0 liblammps-dev"; fi

# the stock LAMMPS has the SPH package built in (Debian 13): that is the reference as it is
builtin_sph=0
if "${LAMMPS_DMP_LMP:-/usr/bin/lmp}" -h 2>/dev/null | grep -q 'sph/taitwater'; then builtin_sph=1; fi

cxxflags=(-std=c++17 -DLAMMPS_SMALLBIG -fPIC -O2 -I"$src")
ldflags=(-shared -Wl,--no-as-needed "${liblammps[@]}" -ldl)

mkdir -p "$out/obj/sph" "$out/obj/plugin"

# Everything is rebuilt when compiler, flags or source tree change.
stamp="$out/obj/flags"
want="$(command -v "$CXX") ${cxxflags[*]} ${ldflags[*]} $tree builtin_sph=$builtin_sph"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  rm -f "$out"/obj/sph/*.o "$out"/obj/plugin/*.o "$out"/*.so
  printf '%s\n' "$want" > "$stamp"
fi

jobs=$(nproc 2>/dev/null || echo 2)
pids=()
failed=0
# compile SRC OBJ [extra flags]: in the background, if OBJ is missing or older than SRC
compile() {
  local s=$1 o=$2; shift 2
  if [ -f "$o" ] && [ "$o" -nt "$s" ] && [ "$o" -nt "$stamp" ]; then return 0; fi
  echo "  CXX $(basename "$s")" >&2
  ( "$CXX" "${cxxflags[@]}" "$@" -c "$s" -o "$o.tmp" && mv "$o.tmp" "$o" ) &
  pids+=($!)
  if [ "${#pids[@]}" -ge "$jobs" ]; then wait_all; fi
}
wait_all() {
  local p
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
  pids=()
}
# link SO OBJ...: if SO is missing or older than any OBJ
link() {
  local so=$1; shift
  local o need=0
  [ -f "$so" ] || need=1
  for o in "$@"; do [ "$o" -nt "$so" ] && need=1; done
  [ "$need" = 1 ] || return 0
  echo "  LD  $(basename "$so")" >&2
  "$CXX" -o "$so.tmp" "$@" "${ldflags[@]}" && mv "$so.tmp" "$so" \
    || die "linking $so failed"
}

sph_objs=()
if [ "$builtin_sph" = 1 ]; then
  echo "build-reference: the stock LAMMPS has the SPH styles built in: they are the reference" >&2
  compile "$here/register_reference.cpp" "$out/obj/sph/register_reference.o"
else
  for s in "$src"/SPH/*.cpp; do
    o="$out/obj/sph/$(basename "${s%.cpp}").o"
    compile "$s" "$o"
    sph_objs+=("$o")
  done
  compile "$here/register_reference.cpp" "$out/obj/sph/register_reference.o" -I"$src/SPH" -DDMP_REF_COMPILED_SPH
fi
sph_objs+=("$out/obj/sph/register_reference.o")

plugin_objs=("$out/obj/plugin/plugin.o" "$out/obj/plugin/register_plugin_command.o")
compile "$src/PLUGIN/plugin.cpp" "${plugin_objs[0]}" -DLMP_PLUGIN
compile "$here/register_plugin_command.cpp" "${plugin_objs[1]}" -DLMP_PLUGIN -I"$src/PLUGIN"
wait_all
[ "$failed" = 0 ] || die "compilation failed (see compiler messages above)"

link "$out/libsphref.so" "${sph_objs[@]}"
link "$out/libpluginref.so" "${plugin_objs[@]}"

for so in "$out/libsphref.so" "$out/libpluginref.so"; do
  # (capture first: grep -q closing the pipe early would fail the pipeline under pipefail)
  dyn=$(readelf -d "$so") && syms=$(nm -D --defined-only "$so") || die "cannot inspect $so"
  grep -q 'NEEDED.*liblammps' <<<"$dyn" || die "$so has no DT_NEEDED on liblammps"
  grep -q ' T _ZN9LAMMPS_NS5Input4fileEv$' <<<"$syms" \
    || die "$so does not export LAMMPS_NS::Input::file()"
done

echo "$out/libsphref.so"
echo "$out/libpluginref.so"
