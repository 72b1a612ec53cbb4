#!/usr/bin/env bash
# What each skip of the pipeline saves, in instructions (valgrind's
# callgrind, exact) and in time (interleaved medians), as the Markdown table
# of BENCHMARKS.md.
#
#   scripts/skips.sh [ROUNDS]     (default 41 timing rounds a case)
#
# Needs valgrind. Builds host-tests' `skips` binary in release; every case
# of `skips list` draws one frame with its skip taken ("on") and without it
# ("off"), the other skips as by default. Only the drawing is counted
# (--toggle-collect on `skips::measured`: the clear, the pass and the
# pixels). Columns: instructions with and without the skip, the same per
# covered pixel, the saving; then the median times and their saving.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

command -v valgrind >/dev/null || { echo "skips.sh: valgrind is not installed" >&2; exit 1; }
rounds=${1:-41}
cargo build --release --locked -q -p fixel-host-tests --bin skips
bin=${CARGO_TARGET_DIR:-target}/release/skips
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# count CASE on|off: prints "instructions pixels".
count() {
  local out=$tmp/$1-$2.out line
  line=$(valgrind --tool=callgrind --callgrind-out-file="$out" \
    --toggle-collect='*skips::measured*' "$bin" count "$1" "$2" 2>/dev/null)
  awk -v line="$line" '/^totals:/ { t = $2 } END { sub(/pixels=/, "", line); print t, line }' "$out"
}

echo "| skip | scene | instructions with | without | per pixel with | without | saved |"
echo "|---|---|---:|---:|---:|---:|---:|"
"$bin" list | while IFS=$'\t' read -r name what; do
  read -r on px < <(count "$name" on)
  read -r off _ < <(count "$name" off)
  awk -v n="$name" -v w="$what" -v on="$on" -v off="$off" -v px="$px" 'BEGIN {
    printf "| %s | %s | %d | %d | %.1f | %.1f | %.1f%% |\n", n, w, on, off, on / px, off / px, 100 * (off - on) / off
  }'
done
echo
"$bin" time "$rounds"
