#!/usr/bin/env bash
# The benchmark table of a default build and of a `-C target-cpu=native` build, one after the
# other, each from its own target directory (so neither rebuild evicts the other). See README.md.
#
#   bench/native.sh [kinegen-bench arguments ...]      (e.g. --quick)
#
# TARGET overrides the base target directory (default $CARGO_TARGET_DIR, or target/); the
# native build goes into its `native/` subdirectory.
set -euo pipefail
cd "$(dirname "$0")/.."
base=${TARGET:-${CARGO_TARGET_DIR:-target}}
CARGO_TARGET_DIR=$base cargo build --release -p kinegen-bench --bin kinegen-bench
RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR=$base/native \
    cargo build --release -p kinegen-bench --bin kinegen-bench
echo "== default build"
"$base/release/kinegen-bench" "$@"
echo
echo "== RUSTFLAGS=\"-C target-cpu=native\""
"$base/native/release/kinegen-bench" "$@"
