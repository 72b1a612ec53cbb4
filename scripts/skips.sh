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
# pixels). One table, a row a case: instructions with and without the skip
# and the saving, the span loops' instructions per covered pixel (pixels
# covered without the skip), then the median times and their saving.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

command -v valgrind >/dev/null || { echo "skips.sh: valgrind is not installed" >&2; exit 1; }
rounds=${1:-41}
cargo build --release --locked -q -p fixel-host-tests --bin skips
bin=${CARGO_TARGET_DIR:-target}/release/skips
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# count CASE on|off: prints "instructions span-instructions pixels"
# (scripts/callgrind-span.awk).
count() {
  local out=$tmp/$1-$2.out line
  line=$(valgrind --tool=callgrind --callgrind-out-file="$out" \
    --toggle-collect='*skips::measured*' "$bin" count "$1" "$2" 2>/dev/null)
  echo "$(awk -f scripts/callgrind-span.awk "$out") ${line#pixels=}"
}

# An awk function: n rounded, with thousands separated by commas.
commas='function commas(n,  s) { s = sprintf("%.0f", n); while (s ~ /[0-9][0-9][0-9][0-9]/) sub(/[0-9][0-9][0-9]($|,)/, ",&", s); return s }'

# One line a case: its name, a tab, the instruction cells of its row.
"$bin" list | while IFS=$'\t' read -r name what; do
  read -r on on_span _ < <(count "$name" on)
  read -r off off_span px < <(count "$name" off)
  awk -v n="$name" -v on="$on" -v off="$off" -v os="$on_span" -v fs="$off_span" -v px="$px" "$commas"' BEGIN {
    printf "%s\t%s | %s | %.1f%% | %.1f | %.1f\n", n, commas(on), commas(off), 100 * (off - on) / off, os / px, fs / px
  }'
done >"$tmp/counts"

# The timing rows ("| case | what | on | off | saved |"), joined to the counts.
"$bin" time "$rounds" >"$tmp/times"
echo "| skip | scene | instructions with | without | saved | span loop a pixel, with | without | ms with | without | saved |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
awk -F ' [|] ' 'NR == FNR { split($0, f, "\t"); cells[f[1]] = f[2]; next }
  FNR > 2 { name = substr($1, 3); printf "| %s | %s | %s | %s | %s | %s\n", name, $2, cells[name], $3, $4, $5 }' \
  "$tmp/counts" "$tmp/times"
