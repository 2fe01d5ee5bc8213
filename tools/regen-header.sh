#!/usr/bin/env bash
# Regenerate the committed C header of the Rust ABI, cpp-shim/dmp_core.h, from rust/ffi.rs and
# the enums cbindgen.toml includes (build.rs generates it into OUT_DIR on every build and stops
# when the committed copy differs; this writes the generated copy over it). Then commit it:
# tests/run-all fails on a header that is not committed.
#   tools/regen-header.sh [cargo build arguments...]      (default: --release)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -gt 0 ] || set -- --release
DMP_WRITE_HEADER=1 cargo build "$@"
git diff --stat -- cpp-shim/dmp_core.h 2>/dev/null || true
