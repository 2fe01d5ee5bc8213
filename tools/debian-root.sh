#!/usr/bin/env bash
# Make (or reuse) a minimal Debian root of another suite, for running lammps-dmp's build and
# tests on that Debian release from this machine (tests/run-all does so for Debian 13).
#   tools/debian-root.sh SUITE [ROOT]          -> prints ROOT once it is ready
#   tools/debian-root.sh --run ROOT CMD ARG... -> runs CMD inside ROOT (bubblewrap)
# ROOT defaults to $DMP_ROOTS/SUITE ($DMP_ROOTS: /var/cache/lammps-dmp/roots), kept between
# runs on the same machine and made anew when it is missing, broken, older than a week or was
# made by another version of this script. Inside, the root has Debian's own cargo, rustc and
# g++ (what a user of that release has); the project's tools/setup.sh installs the rest.
# Needs root (debootstrap) and the packages debootstrap and bubblewrap (installed if missing).
#
# The root is entered with bubblewrap: its mounts (/proc, /dev, /sys, /tmp) live in a private
# namespace and vanish with the process, so nothing of the host is ever mounted inside ROOT
# and `rm -rf ROOT` is safe.
set -euo pipefail
die() { echo "debian-root: $*" >&2; exit 2; }

# the stamp names this script's recipe: change RECIPE when the root must be made differently
RECIPE="minbase+cargo+rustc+g++ v1"
MIRROR=${DMP_DEBIAN_MIRROR:-http://deb.debian.org/debian}

need_host_tools() {
  local need=()
  command -v debootstrap >/dev/null || need+=(debootstrap)
  command -v bwrap >/dev/null || need+=(bubblewrap)
  if [ ${#need[@]} -gt 0 ]; then
    [ "$(id -u)" -eq 0 ] || die "needs ${need[*]} (apt-get install ${need[*]}) and root"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
  fi
}

# run CMD inside ROOT as root, with the host's name service and a clean environment (nothing
# of the host's build settings: CARGO_TARGET_DIR, DMP_PLUGIN, ... would point outside the root)
run_in() {
  local root=$1; shift
  bwrap --bind "$root" / --proc /proc --dev /dev --ro-bind /sys /sys \
    --perms 1777 --tmpfs /tmp --ro-bind /etc/resolv.conf /etc/resolv.conf \
    --unshare-pid --die-with-parent --clearenv \
    --setenv PATH /usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    --setenv HOME /root --setenv DEBIAN_FRONTEND noninteractive --setenv LANG C.UTF-8 \
    "$@"
}

if [ "${1:-}" = "--run" ]; then
  shift
  root=${1:?usage: debian-root.sh --run ROOT CMD...}; shift
  [ -f "$root/.dmp-root" ] || die "$root is not a root made by tools/debian-root.sh"
  need_host_tools
  run_in "$root" "$@"
  exit $?
fi

suite=${1:?usage: debian-root.sh SUITE [ROOT]}
root=${2:-${DMP_ROOTS:-/var/cache/lammps-dmp/roots}/$suite}
stamp="$root/.dmp-root"
# Debian testing (forky, the coming Debian 14; also named as "testing" or "sid"): its root is
# made with sid's debootstrap script and told to accept an expired Release (see below)
case $suite in
  forky|testing|sid) testing=1; want="$suite $RECIPE +sid-script +no-valid-until" ;;
  *) testing=0; want="$suite $RECIPE" ;;
esac

fresh() {
  [ -f "$stamp" ] && [ "$(head -n1 "$stamp")" = "$want" ] \
    && [ -n "$(find "$stamp" -mtime -7)" ] && [ -x "$root/usr/bin/cargo" ]
}

if fresh; then echo "$root"; exit 0; fi

[ "$(id -u)" -eq 0 ] || die "making a Debian root needs root (debootstrap)"
need_host_tools
echo "debian-root: making a Debian $suite root in $root" >&2
rm -rf "$root.tmp"
mkdir -p "$(dirname "$root")"
t0=$(date +%s)
# A suite newer than the host's debootstrap (bookworm's has no script named forky) is made with
# the script of sid, which testing follows.
script=()
[ -e "/usr/share/debootstrap/scripts/$suite" ] || script=(/usr/share/debootstrap/scripts/sid)
# A network hiccup should not cost a CI run: each network step is tried twice, and a second
# failure ends the run (exit 2), never a silent skip.
: >"$root.log"
twice() {
  "$@" >>"$root.log" 2>&1 && return 0
  echo "debian-root: '$1' failed once; trying again in 10 s" | tee -a "$root.log" >&2
  sleep 10
  "$@" >>"$root.log" 2>&1
}
strap() { rm -rf "$root.tmp"; debootstrap --variant=minbase "$suite" "$root.tmp" "$MIRROR" "${script[@]}"; }
twice strap || { tail -n 20 "$root.log" >&2; die "debootstrap $suite failed (log: $root.log)"; }
# testing's Release file may be past its Valid-Until on the mirror (forky's was by 44 days on
# 2026-12-20); a stable release's is refreshed, so only testing gets this setting.
if [ "$testing" = 1 ]; then
  echo 'Acquire::Check-Valid-Until "false";' >"$root.tmp/etc/apt/apt.conf.d/99dmp-valid-until"
fi
# crates.io is reached through the certificate authorities the host trusts locally
if ls /usr/local/share/ca-certificates/*.crt >/dev/null 2>&1; then
  mkdir -p "$root.tmp/usr/local/share/ca-certificates"
  cp /usr/local/share/ca-certificates/*.crt "$root.tmp/usr/local/share/ca-certificates/"
fi
twice run_in "$root.tmp" sh -c 'apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates cargo rustc g++ && update-ca-certificates' || { tail -n 20 "$root.log" >&2; die "installing the toolchain in the $suite root failed (log: $root.log)"; }
printf '%s\nmade %s in %s s\n' "$want" "$(date -u +%FT%TZ)" "$(( $(date +%s) - t0 ))" > "$root.tmp/.dmp-root"
rm -rf "$root"
mv "$root.tmp" "$root"
echo "debian-root: $suite root ready in $(( $(date +%s) - t0 )) s" >&2
echo "$root"
