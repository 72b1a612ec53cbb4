#!/usr/bin/env bash
# Guest instructions the Cortex-M0 firmware (examples/cortex-m) executes
# under QEMU's `microbit` machine, counted exactly by the qemu-icount plugin
# scripts/qemu-icount/icount.c (see EMBEDDED.md): the whole run, and the
# part spent in each of fixel's functions that draw (the rasterizer's `draw`
# and the `span` pixel loops).
#
#   scripts/qemu-icount.sh [path/to/icount.c]
#
# Needs what .ci/run installs (Debian's rustc-web, cargo-web, rust-web-src,
# qemu-system-arm, binutils-arm-none-eabi) and gcc; with rustup's thumb
# targets instead, set THUMB_CARGO=cargo. The plugin source defaults to
# scripts/qemu-icount/icount.c.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
plugin_src=${1:-$root/scripts/qemu-icount/icount.c}
thumb_target=${CARGO_TARGET_DIR:-$root/target}/thumb
t=thumbv6m-none-eabi

# shellcheck source=scripts/thumb-cargo.sh
. "$root/scripts/thumb-cargo.sh"
(cd examples/cortex-m && thumb_cargo build -q --release --locked --target "$t" --features microbit)
elf=$thumb_target/$t/release/fixel-cortex-m
plugin=$thumb_target/libicount.so
gcc -O2 -shared -fPIC -fvisibility=hidden -o "$plugin" "$plugin_src"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# run [LO HI]: prints "total in-range" for one run of the firmware.
run() {
  local args=out=$tmp/insns.txt
  [ $# -eq 0 ] || args+=",lo=$1,hi=$2"
  timeout 20 qemu-system-arm -machine microbit -nographic \
    -semihosting-config enable=on,target=native -kernel "$elf" \
    -plugin "$plugin,$args" -d plugin </dev/null >/dev/null 2>&1
  sed -n 's/^insns: \([0-9]*\) .*in-range: \([0-9]*\)).*/\1 \2/p' "$tmp/insns.txt"
}

read -r total _ < <(run)
echo "firmware scene (both modes, with start-up and semihosting output): $total instructions"
printf '%12s  %s\n' instructions function
# The rasterizer's functions, the integer helpers they call (64-bit division
# on the Cortex-M0), the scene's clear and checksum.
arm-none-eabi-nm -S -C "$elf" | awk '$3 ~ /^[Tt]$/ && NF >= 4' |
  grep -E 'fixel::raster::|<fixel::raster::|compiler_builtins|__aeabi|mem(cpy|set)|Checksums|Fnv1a|Target>::clear' | sort -u -k1,1 |
  while read -r addr size _ name; do
    lo=$((16#$addr))
    read -r _ inside < <(run "$lo" $((lo + 16#$size)))
    [ "$inside" -eq 0 ] || printf '%12d  %s\n' "$inside" "$name"
  done | sort -rn | tee "$tmp/rows.txt" | cut -c1-160
awk '{ s += $1 } END { printf "%12d  in the functions above (%.0f%% of the run)\n", s, 100 * s / '"$total"' }' "$tmp/rows.txt"
