#!/usr/bin/env bash
# Builds the firmware of examples/cortex-m for each board, checks that no
# floating point slipped into it, runs it under QEMU and compares what it
# drew with the host:
#
#   scripts/firmware.sh [BOARD ...]
#
# (default: mps2-an386-m0 microbit-fast microbit mps2-an386 lm3s6965evb).
# `mps2-an386-m0` is the AN386's firmware built for the Cortex-M0
# (thumbv6m-none-eabi): QEMU runs Armv6-M code on the AN386 unchanged, and
# its flash holds the fast mode's code, so the M0's instruction set draws
# the fast frame too. `microbit-fast` is the micro:bit's firmware built
# with `fast-reference` and the core's `specialize-default`: the reference
# scenes alone, in the fast mode, in bands (what scripts/budget.sh counts). Both are built before the
# micro:bit's default build, which shares their output path and so is the
# one left in target/thumb/thumbv6m-none-eabi.
#
# - every board but `microbit-fast` must print the same `checksum=` (the 2D
#   scene and the small 3D sphere, pinned in scene.rs and scene3d.rs: the
#   firmware exits 1 when they differ from the pins);
# - each `reference-*=` hash must equal `fixel-render --hash --mode exact` of the scene
#   file of that name in examples/scenes (full frames on the host; bands on
#   the micro:bit and the LM3S6965, a full frame on the AN386), and on the
#   AN386 (in both builds) and `microbit-fast` each `reference-*-fast=`
#   (the frames drawn in the fast mode; the other builds' 256 KiB of flash
#   do not hold the fast mode's code beside the exact one's) `fixel-render
#   --hash --mode fast` of the scene file; `microbit-fast` prints the fast
#   ones alone;
# - on lm3s6965evb the firmware shows examples/scenes/oled.json on the
#   board's emulated OLED; scripts/oled-capture.sh takes QEMU's screen and
#   `oled-check` compares it, pixel for pixel, with `fixel-render --gray4`
#   of the same file. The capture is written to target/oled/capture.png.
#
# Thumb builds use Debian's rustc with -Zbuild-std (see EMBEDDED.md); with
# rustup's thumb targets, set THUMB_CARGO=cargo.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
host_target=${CARGO_TARGET_DIR:-$root/target}
thumb_target=$host_target/thumb

boards=("$@")
[ ${#boards[@]} -gt 0 ] || boards=(mps2-an386-m0 microbit-fast microbit mps2-an386 lm3s6965evb)
declare -A triple=(
  [mps2-an386-m0]=thumbv6m-none-eabi
  [microbit-fast]=thumbv6m-none-eabi
  [microbit]=thumbv6m-none-eabi
  [mps2-an386]=thumbv7em-none-eabihf
  [lm3s6965evb]=thumbv7m-none-eabi
)
# The QEMU machine of each board, and the firmware's features (the
# machine's name, unless said here).
declare -A machine=(
  [mps2-an386-m0]=mps2-an386
  [microbit-fast]=microbit
  [microbit]=microbit
  [mps2-an386]=mps2-an386
  [lm3s6965evb]=lm3s6965evb
)
declare -A features=(
  [microbit-fast]="microbit fast-reference specialize-default"
)

# shellcheck source=scripts/thumb-cargo.sh
. "$root/scripts/thumb-cargo.sh"

fail() {
  echo "firmware.sh: $*" >&2
  exit 1
}

echo "host: fixel-render --hash of the reference scene files"
cargo build --release --locked -q -p fixel-examples --bin fixel-render
render=$host_target/release/fixel-render
# The hashes every board prints: NAME in exact mode, NAME-fast in fast mode,
# for the scene file examples/scenes/NAME.json.
scenes=(reference-flat reference-gouraud reference-phong reference-flat-fast reference-gouraud-fast reference-phong-fast)
declare -A host
for name in "${scenes[@]}"; do
  file=${name%-fast} mode=exact
  [ "$file" = "$name" ] || mode=fast
  host[$name]=$("$render" "examples/scenes/$file.json" --hash --mode "$mode" | sed -n 's/^fnv1a=\([0-9a-f]\{8\}\)$/\1/p')
  [ -n "${host[$name]}" ] || fail "fixel-render printed no hash for $file.json (--mode $mode)"
  echo "  $name=${host[$name]}  ($file.json, --mode $mode)"
done

checksum=
for board in "${boards[@]}"; do
  t=${triple[$board]:-}
  [ -n "$t" ] || fail "unknown board '$board' (mps2-an386-m0, microbit-fast, microbit, mps2-an386, lm3s6965evb)"
  m=${machine[$board]}
  f=${features[$board]:-$m}
  echo
  echo "== $board ($t on QEMU's $m)"
  # The LM3S6965's 256 KiB of flash hold every scene of the exact mode at
  # opt-level "s" (as a flash-starved product would build it), not at the
  # release profile's 3: the same bits, its own build directory's objects.
  opt=3
  [ "$board" != lm3s6965evb ] || opt=s
  (cd examples/cortex-m && CARGO_PROFILE_RELEASE_OPT_LEVEL=$opt \
    thumb_cargo build --release --locked --target "$t" --features "$f")
  elf=$thumb_target/$t/release/fixel-cortex-m
  arm-none-eabi-size "$elf"
  .ci/check-no-float.sh "$elf"
  if [ "$board" = lm3s6965evb ]; then
    mkdir -p "$host_target/oled"
    capture=$host_target/oled/capture.ppm
    out=$(scripts/oled-capture.sh "$elf" "$capture") || {
      printf '%s\n' "$out"
      fail "$board: the OLED capture failed"
    }
  else
    out=$(timeout 120 qemu-system-arm -machine "$m" -nographic \
      -semihosting-config enable=on,target=native -kernel "$elf") || {
      status=$?
      printf '%s\n' "$out"
      fail "$board: the firmware exited with status $status"
    }
  fi
  printf '%s\n' "$out"
  sum=$(sed -n 's/^checksum=\([0-9a-f]\{8\}\)$/\1/p' <<<"$out")
  if [ "$board" = microbit-fast ]; then
    [ -z "$sum" ] || fail "$board printed checksum=$sum, a scene it leaves out"
    sum="(none)"
  else
    [ -n "$sum" ] || fail "$board printed no checksum"
    [ -z "$checksum" ] || [ "$sum" = "$checksum" ] ||
      fail "checksums differ between boards: $checksum, $sum ($board)"
    checksum=$sum
  fi
  checked=()
  for name in "${scenes[@]}"; do
    got=$(sed -n "s/^$name=\([0-9a-f]\{8\}\)$/\1/p" <<<"$out")
    drawn=yes
    if [ "$name" != "${name%-fast}" ]; then
      [ "$m" = mps2-an386 ] || [ "$board" = microbit-fast ] || drawn=
    else
      [ "$board" != microbit-fast ] || drawn=
    fi
    if [ -z "$drawn" ]; then
      [ -z "$got" ] || fail "$board: printed $name=$got, a scene this build does not draw"
      continue
    fi
    [ "$got" = "${host[$name]}" ] ||
      fail "$board: $name=${got:-(none)}, the host's fixel-render --hash is ${host[$name]}"
    checked+=("$name")
  done
  echo "$board: checksum=$sum; ${checked[*]} equal to the host's"
  if [ "$board" = lm3s6965evb ]; then
    expected=$host_target/oled/expected.png
    "$render" examples/scenes/oled.json --gray4 "$expected" --mode exact
    cargo run --release --locked -q -p fixel-host-tests --bin oled-check -- \
      "$capture" "$expected" --png "$host_target/oled/capture.png"
  fi
done
echo
echo "firmware.sh: ${boards[*]}: every hash equal to the host's (checksum=${checksum:-none drawn})"
