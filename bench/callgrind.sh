#!/usr/bin/env bash
# Instructions per evaluation under callgrind, loop overhead subtracted, and the divisions,
# square roots and calls in each sweep's machine code. See README.md.
#
#   bench/callgrind.sh [REPS] [FUNCTION[:METHOD] ...]      (default: 100 j jh k j:wf jh:wf k:wf)
#
# FUNCTION is R0's `ik j jh k minmax` or R1's `r1j r1jh r1k`; R1's are measured against the
# `r1none` loop (`r1none:x4` for lanes), R0's against `none` (`none:x4`).
#
# BIN overrides the binary (default $CARGO_TARGET_DIR/release/callgrind_loop, or target/…; built if
# missing). METHOD is one of callgrind_loop's (gen, x4, batch, entries, loop, wf, wfloop, dual, cd,
# hand, fused); `entries` is the batch by entry, `wf` wrenfold's generated code and `wfloop` the
# same in a plain loop (j, jh, k only).
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-100}
shift || true
functions=("$@")
[ ${#functions[@]} -gt 0 ] || functions=(j jh k j:wf jh:wf k:wf)
bin=${BIN:-${CARGO_TARGET_DIR:-target}/release/callgrind_loop}
[ -x "$bin" ] || cargo build --release -p kinegen-bench --bin callgrind_loop
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# Total Ir of one run: the `summary:` line of the callgrind output file.
ir() {
    valgrind --tool=callgrind --callgrind-out-file="$out/cg.out" "$bin" "$1" "$reps" 2>/dev/null
    awk '/^summary:/ { print $2 }' "$out/cg.out"
}

objdump -d -C --no-show-raw-insn "$bin" > "$out/asm"
# The disassembly of one sweep function, e.g. kinegen_bench::cases::jh_generated (the batch
# and plain-loop sweeps are in kinegen_bench::slice_cases).
body() {
    awk -v name="kinegen_bench::(slice_)?cases::$1>:" '$0 ~ name { p = 1; next } p && /^$/ { exit } p' "$out/asm"
}

declare -A base
printf '%-12s %10s   %s\n' "function" "Ir/eval" "instructions in the sweep's own code (a packed op serves several chains or poses)"
for f in "${functions[@]}"; do
    name=${f%%:*}
    method=gen
    [[ $f == *:* ]] && method=${f#*:}
    overhead=none
    [[ $name == r1* ]] && overhead=r1none
    [ "$method" = x4 ] && overhead=$overhead:x4
    [ -n "${base[$overhead]:-}" ] || base[$overhead]=$(ir "$overhead")
    total=$(ir "$f")
    per=$(awk -v t="$total" -v b="${base[$overhead]}" -v n="$reps" \
        'BEGIN { printf "%.1f", (t - b) / (360 * n) }')
    suffix=$method
    [ "$method" = gen ] && suffix=generated
    code=$(body "${name}_${suffix}")
    count() { grep -cE "$1" <<<"$code" || true; }
    printf '%-12s %10s   divsd %s divpd %s sqrtsd %s sqrtpd %s call %s\n' "$f" "$per" \
        "$(count '\sv?divsd')" "$(count '\sv?divpd')" "$(count '\sv?sqrtsd')" "$(count '\sv?sqrtpd')" \
        "$(count '\scall')"
done
