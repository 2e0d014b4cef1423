#!/usr/bin/env bash
# A default build and a `-C target-cpu=native` build, each from its own target directory (so
# neither rebuild evicts the other), run in turns ROUNDS times (default 3) with `--json`, then
# kinegen's cells of both compared: each the fastest median of its build's runs, so that a busy
# moment of a shared machine does not decide the comparison. See README.md.
#
#   bench/native.sh [kinegen-bench arguments ...]      (e.g. --samples 21)
#
# TARGET overrides the base target directory (default $CARGO_TARGET_DIR, or target/); the
# native build goes into its `native/` subdirectory, and the reports into `$TARGET/native-reports`
# (`default-N.json`, `native-N.json`).
set -euo pipefail
cd "$(dirname "$0")/.."
base=${TARGET:-${CARGO_TARGET_DIR:-target}}
rounds=${ROUNDS:-3}
CARGO_TARGET_DIR=$base cargo build --release -p kinegen-bench --bin kinegen-bench
RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR=$base/native \
    cargo build --release -p kinegen-bench --bin kinegen-bench
out=$base/native-reports
mkdir -p "$out"
for r in $(seq "$rounds"); do
    "$base/release/kinegen-bench" --json "$@" > "$out/default-$r.json"
    "$base/native/release/kinegen-bench" --json "$@" > "$out/native-$r.json"
done
echo "first: the default build; second: RUSTFLAGS=\"-C target-cpu=native\""
"$base/release/kinegen-bench" --compare "$out"/default-*.json --against "$out"/native-*.json
