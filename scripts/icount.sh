#!/usr/bin/env bash
# Instructions per pixel of the rasterizer on the host, counted exactly by
# valgrind's callgrind, for flat + Z and Gouraud + Z in exact and fast mode.
#
#   scripts/icount.sh
#
# Needs valgrind (apt-get install valgrind). Builds host-tests' `icount`
# binary in release and runs it on three workloads of benches/workload:
# the whole 320 x 240 screen as two triangles, the left half of it (the same
# rows, half the pixels) and 1,000 random triangles of about 100 pixels.
# Only the drawing is counted (--toggle-collect on `icount::measured`).
#
# Columns:
#   span/px   instructions inside the out-of-line span loop
#             (fixel::raster::traverse::span, inclusive) per pixel written,
#             screen workload: the inner loop alone
#   slope/px  (screen - half screen) / (76,800 - 38,400): what one more
#             pixel costs, everything included (span loop, edge walking)
#   draw/px   all instructions of the screen workload per pixel
#   rnd/px    all instructions of the random workload per pixel
#   rnd/tri   the same per triangle (setup, rows and pixels together)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 1; }
cargo build --release --locked -q -p fixel-host-tests --bin icount
bin=${CARGO_TARGET_DIR:-target}/release/icount
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# count SHADING MODE WORKLOAD: prints "total span pixels triangles".
count() {
  local out=$tmp/$1-$2-$3.out line
  line=$(valgrind --tool=callgrind --callgrind-out-file="$out" \
    --toggle-collect='*icount::measured*' "$bin" "$1" "$2" "$3" 2>/dev/null)
  # The run prints "... pixels=N triangles=M".
  echo "$(awk -f scripts/callgrind-span.awk "$out")" \
    "$(sed -n 's/.*pixels=\([0-9]*\).*/\1/p' <<<"$line")" \
    "$(sed -n 's/.*triangles=\([0-9]*\).*/\1/p' <<<"$line")"
}

printf '%-12s %-6s %9s %9s %9s %9s %9s\n' shading mode span/px slope/px draw/px rnd/px rnd/tri
for shading in flat gouraud; do
  for mode in exact fast; do
    read -r s_total s_span s_px _ < <(count "$shading" "$mode" screen)
    read -r h_total _ h_px _ < <(count "$shading" "$mode" half-screen)
    read -r r_total _ r_px r_tri < <(count "$shading" "$mode" random)
    awk -v sh="$shading" -v m="$mode" -v st="$s_total" -v ss="$s_span" -v sp="$s_px" \
      -v ht="$h_total" -v hp="$h_px" -v rt="$r_total" -v rp="$r_px" -v rn="$r_tri" 'BEGIN {
        printf "%-12s %-6s %9.2f %9.2f %9.2f %9.2f %9.0f\n", sh " + Z", m,
          ss / sp, (st - ht) / (sp - hp), st / sp, rt / rp, rt / rn
      }'
  done
done
