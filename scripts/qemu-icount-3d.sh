#!/usr/bin/env bash
# Guest instructions of the firmware (examples/cortex-m) on the Cortex-M0
# (QEMU `microbit`, thumbv6m-none-eabi) and the Cortex-M4F (QEMU
# `mps2-an386`, thumbv7em-none-eabihf), split by phase of the run (2D scene,
# sphere and mesh, the small sphere's frame in each method: flat, Gouraud,
# Phong, then the reference scene's in each method and, on the M4F, its
# Gouraud frame in the fast mode)
# and, within each phase, by function, with the number of times each
# function was entered. Counted by the QEMU 7.2 TCG plugin
# scripts/qemu-icount/phase.c (it counts whole translation blocks, like the
# "tb-granular" figure of scripts/qemu-icount/icount.c, whose exact count of
# the run is printed beside the total to compare; see EMBEDDED.md).
#
#   scripts/qemu-icount-3d.sh [path/to/icount.c]
#
# (default: scripts/qemu-icount/icount.c)
#
# Builds the firmware exactly as CI does, into $CARGO_TARGET_DIR/thumb
# (default target/thumb). Needs what .ci/run installs and gcc (with rustup's
# thumb targets instead, set THUMB_CARGO=cargo). Output, per
# core: the run's total, each phase's total, and for each method's frame the
# instructions by group and the 30 costliest functions ("instructions
# entries function").
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
icount_src=${1:-$root/scripts/qemu-icount/icount.c}
thumb_target=${CARGO_TARGET_DIR:-$root/target}/thumb
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# shellcheck source=scripts/thumb-cargo.sh
. "$root/scripts/thumb-cargo.sh"
(cd examples/cortex-m && for tb in thumbv6m-none-eabi:microbit thumbv7em-none-eabihf:mps2-an386; do
  thumb_cargo build -q --release --locked --target "${tb%%:*}" --features "${tb#*:}"
done)

gcc -O2 -shared -fPIC -fvisibility=hidden -o "$tmp/phase.so" scripts/qemu-icount/phase.c
gcc -O2 -shared -fPIC -fvisibility=hidden -o "$tmp/icount.so" "$icount_src"

phases=(start-up "2D scene" "2D print" "sphere, mesh" flat "(return)" gouraud "(return)" phong
  "print, flash mesh" "reference flat" "(return)" "reference gouraud" "(return)" "reference phong"
  "(return)" "reference gouraud fast" "end, print")

# measure TARGET MACHINE
measure() {
  local t=$1 machine=$2 elf=$thumb_target/$1/release/fixel-cortex-m
  # Functions: address-sorted, one per address (identical code folded by the
  # linker shares one), each ending where the next begins at the latest.
  arm-none-eabi-nm -S -C "$elf" | awk '$3 ~ /^[TtWw]$/ && NF >= 4' | sort -k1,1 -u |
    while read -r a s _ name; do echo "$((16#$a)) $((16#$a + 16#$s)) $name"; done |
    awk '{ L[NR] = $1; H[NR] = $2; $1 = $2 = ""; sub(/^ +/, ""); N[NR] = $0 }
         END { for (i = 1; i <= NR; i++) { h = H[i]; if (i < NR && L[i + 1] < h) h = L[i + 1]
               printf "%x %x\n", L[i], h > "'"$tmp/syms"'"; print N[i] > "'"$tmp/names"'" } }'
  local dis=$tmp/dis
  arm-none-eabi-objdump -d --no-show-raw-insn "$elf" >"$dis"
  addr() { arm-none-eabi-nm "$elf" | awk -v re="$1" '$0 ~ re { print "0x" $1; exit }'; }
  after_bl() { grep -A1 -E "bl(\.w)?[[:space:]]+[0-9a-f]+ <[^>]*$1>" "$dis" | grep -vE 'bl|^--' |
    awk '{ sub(":", "", $1); printf "0x%s\n", $1 }'; }
  # The reference scene: bands on the M0, a full frame on the M4F.
  local reference='9reference(11banded|10frame)_hash'
  local fast='9reference(16banded|15frame)_hash_fast'
  local marks=(
    "$(addr '8scene_2d$')" "$(after_bl 8scene_2d | head -1)" "$(addr '8scene_3d$')"
    "$(addr '7scene3d11banded_hash$')" $(after_bl 7scene3d11banded_hash)
    "$(addr "$reference\$")" $(after_bl "$reference")
    "$(addr "$fast\$")" $(after_bl "$fast")
  )
  local args="out=$tmp/phases,syms=$tmp/syms"
  # The fast frame's marks are empty on the M0, which does not draw it: its
  # run ends after the reference Phong frame's return.
  for m in "${marks[@]}"; do [ -z "$m" ] || args+=",mark=$m"; done
  local labels=("${phases[@]}")
  if [ -z "$(addr "$fast\$")" ]; then
    labels=("${phases[@]:0:${#phases[@]}-3}" "end, print")
  fi
  timeout 60 qemu-system-arm -machine "$machine" -nographic -semihosting-config enable=on,target=native \
    -kernel "$elf" -plugin "$tmp/phase.so,$args" -d plugin </dev/null >"$tmp/stdout" 2>&1
  timeout 60 qemu-system-arm -machine "$machine" -nographic -semihosting-config enable=on,target=native \
    -kernel "$elf" -plugin "$tmp/icount.so,out=$tmp/exact" -d plugin </dev/null >/dev/null 2>&1
  echo "== $t on QEMU $machine ($(grep -o 'checksum=[0-9a-f]*' "$tmp/stdout"))"
  echo "exact count: $(sed -n 's/^insns: \([0-9]*\) .*/\1/p' "$tmp/exact")"
  awk -v names="$tmp/names" -v labels="$(IFS=';'; echo "${labels[*]}")" '
    BEGIN { n = 0; while ((getline line < names) > 0) N[n++] = line; N[n] = "(outside any function)"
            split(labels, P, ";") }
    function group(f) {
      if (f ~ /raster::traverse::span/) return "span loops"
      if (f ~ /^(__aeabi_l|__aeabi_.*div|__divmoddi4|__udivmodsi4|__clz|compiler_builtins::int)/) return "i64 helpers"
      if (f ~ /mem(cpy|set|clr|move)/) return "memcpy/memset"
      if (f ~ /Rasterizer.*>::(draw_|prepare|run)|fixel::raster::/) return "raster setup+rows"
      if (f ~ /fixel::light|fixel::num|shade_primitive|phong_values|flat_intensity/) return "lighting"
      if (f ~ /fixel::pipeline|fixel::geom|fixel::camera/) return "vertex stage, clip, cull"
      return "other (band clear, hash, ...)"
    }
    { I[$1, $2] += $3; E[$1, $2] += $4; T[$1] += $3; tot += $3; if ($1 > maxp) maxp = $1 }
    END {
      printf "total (tb-granular): %.0f\n", tot
      for (p = 0; p <= maxp; p++) printf "  phase %d %-22s %12.0f\n", p, P[p + 1], T[p]
      for (p = 0; p <= maxp; p++) {
        if (P[p + 1] !~ /^(reference )?(flat|gouraud|phong)( fast)?$/) continue
        printf "-- %s frame: %.0f instructions\n", P[p + 1], T[p]
        delete G
        for (s = 0; s <= n; s++) if ((p, s) in I) G[group(N[s])] += I[p, s]
        for (g in G) printf "   %-30s %12.0f  %5.1f%%\n", g, G[g], 100 * G[g] / T[p] | "sort -k1,1"
        close("sort -k1,1")
        cmd = "sort -rn | head -30 | cut -c1-170"
        for (s = 0; s <= n; s++) if ((p, s) in I) printf "%12.0f %9.0f  %s\n", I[p, s], E[p, s], N[s] | cmd
        close(cmd)
      }
    }' "$tmp/phases"
}
measure thumbv6m-none-eabi microbit
measure thumbv7em-none-eabihf mps2-an386
