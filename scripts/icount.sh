#!/usr/bin/env bash
# Instructions per pixel of the rasterizer on the host, counted exactly by
# valgrind's callgrind, for flat + Z and Gouraud + Z in exact and fast mode,
# and instructions a frame of the benchmark sphere; as the Markdown tables of
# BENCHMARKS.md.
#
#   scripts/icount.sh
#
# Needs valgrind (apt-get install valgrind). Builds host-tests' `icount`
# and `frame3d` binaries in release and runs `icount` on three workloads of
# benches/workload: the whole 320 x 240 screen as two triangles, the left
# half of it (the same rows, half the pixels) and 1,000 random triangles of
# about 100 pixels. Only the drawing is counted (--toggle-collect on
# `icount::measured`).
#
# Columns of the first table:
#   span/px   instructions inside the out-of-line span loop
#             (fixel::raster::traverse::span, inclusive) per pixel written,
#             screen workload: the inner loop alone
#   slope/px  (screen - half screen) / (76,800 - 38,400): what one more
#             pixel costs, everything included (span loop, edge walking)
#   draw/px   all instructions of the screen workload per pixel
#   random: per px        all instructions of the random workload per pixel
#   random: per triangle  the same per triangle (setup, rows and pixels)
#
# The second table: `frame3d` drawing the benchmark sphere
# (fixel_host_tests::scene3d::benchmark_sphere: 960 triangles, 320 x 240,
# orange, infinite viewer) once with the vertex cache, frame clear included
# (--toggle-collect on `frame3d::measured`), in each method and mode: all
# instructions, the span loops' share, the covered pixels.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 1; }
cargo build --release --locked -q -p fixel-host-tests --bin icount --bin frame3d
bin=${CARGO_TARGET_DIR:-target}/release/icount
frame3d=${CARGO_TARGET_DIR:-target}/release/frame3d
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

# An awk function: n rounded, with thousands separated by commas.
commas='function commas(n,  s) { s = sprintf("%.0f", n); while (s ~ /[0-9][0-9][0-9][0-9]/) sub(/[0-9][0-9][0-9]($|,)/, ",&", s); return s }'

echo "| shading | mode | span/px | slope/px | draw/px | random: per px | random: per triangle |"
echo "|---|---|---:|---:|---:|---:|---:|"
for shading in flat gouraud; do
  for mode in exact fast; do
    read -r s_total s_span s_px _ < <(count "$shading" "$mode" screen)
    read -r h_total _ h_px _ < <(count "$shading" "$mode" half-screen)
    read -r r_total _ r_px r_tri < <(count "$shading" "$mode" random)
    awk -v sh="$shading" -v m="$mode" -v st="$s_total" -v ss="$s_span" -v sp="$s_px" \
      -v ht="$h_total" -v hp="$h_px" -v rt="$r_total" -v rp="$r_px" -v rn="$r_tri" "$commas"' BEGIN {
        printf "| %s + Z | %s | %.2f | %.2f | %.2f | %.2f | %s |\n", sh, m,
          ss / sp, (st - ht) / (sp - hp), st / sp, rt / rp, commas(rt / rn)
      }'
  done
done

# The benchmark sphere, one frame with the vertex cache.
echo
echo "| shading | mode | instructions a frame | span loops | covered pixels | span loops a pixel |"
echo "|---|---|---:|---:|---:|---:|"
for shading in flat gouraud phong; do
  for mode in exact fast; do
    out=$tmp/frame3d-$shading-$mode.out
    line=$(valgrind --tool=callgrind --callgrind-out-file="$out" \
      --toggle-collect='*frame3d::measured*' "$frame3d" "$shading" "$mode" cached 2>/dev/null)
    read -r total span < <(awk -f scripts/callgrind-span.awk "$out")
    px=$(sed -n 's/.*pixels=\([0-9]*\).*/\1/p' <<<"$line")
    awk -v sh="$shading" -v m="$mode" -v t="$total" -v s="$span" -v px="$px" "$commas"' BEGIN {
      printf "| %s | %s | %s | %s | %s | %.1f |\n", sh, m, commas(t), commas(s), commas(px), s / px
    }'
  done
done
