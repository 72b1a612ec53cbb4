#!/usr/bin/env bash
# The flash each of the core's cargo features costs: builds the firmware of
# examples/cortex-m with every feature, without each one of them in turn
# and with a minimal set, runs each build under QEMU, checks its hashes and
# writes the table of its sizes:
#
#   scripts/firmware-features.sh [BOARD ...]    (default: microbit)
#
# Boards: microbit (thumbv6m-none-eabi), mps2-an386 (thumbv7em-none-eabihf).
# Builds, per board, at opt-level "s" (each with the firmware feature `probes`, whose scenes
# keep every other part of the core in the build: see src/probe.rs):
#
#   full                 flat gouraud phong lighting depth (the default)
#   without <feature>    the four others, for each of the five
#   minimal              flat alone
#   with specialize      full and `specialize` (not on the micro:bit: the
#                        specialized loops overflow its 256 KiB of flash)
#
# For each build:
# - `.text`, `.rodata`, `.data`, `.bss` by `arm-none-eabi-size -A`, through
#   `fixel-footprint --elf-set`;
# - the run under QEMU must exit 0 (the firmware checks the pinned hashes of
#   what it draws), every `name=hash` it prints must equal the full build's
#   of the same name, and it must print exactly the hashes whose features
#   the build has (see `needs` below).
#
# Writes $CARGO_TARGET_DIR/footprint/features-<board>.md and .json (default
# target/footprint) and the ELFs beside them. Thumb builds use Debian's rustc
# with -Zbuild-std (see EMBEDDED.md); with rustup's thumb targets, set
# THUMB_CARGO=cargo. With the firmware built once before (as
# scripts/firmware.sh leaves it), each build recompiles only the core and the
# firmware crate.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
start=$SECONDS
host_target=${CARGO_TARGET_DIR:-$root/target}
thumb_target=$host_target/thumb
out_dir=$host_target/footprint

boards=("$@")
[ ${#boards[@]} -gt 0 ] || boards=(microbit)
declare -A triple=(
  [microbit]=thumbv6m-none-eabi
  [mps2-an386]=thumbv7em-none-eabihf
)
features=(flat gouraud phong lighting depth)
# Built for size, as a flash-starved board would be (the probes' scenes do
# not fit the micro:bit's 256 KiB at opt-level 3); FIRMWARE_OPT_LEVEL
# overrides.
opt_level=${FIRMWARE_OPT_LEVEL:-s}

# shellcheck source=scripts/thumb-cargo.sh
. "$root/scripts/thumb-cargo.sh"

fail() {
  echo "firmware-features.sh: $*" >&2
  exit 1
}

# The features the firmware needs to print the hash NAME (main.rs and
# probe.rs): the 2D scene, each method of the 3D scenes, the checksum over
# all of them, and the probes.
needs() {
  case $1 in
    exact | fast) echo flat gouraud depth ;;
    flat | gouraud | phong) echo "$1" lighting depth ;;
    reference-*-fast) n=${1#reference-} && echo "${n%-fast}" lighting depth ;;
    reference-*) echo "${1#reference-}" lighting depth ;;
    checksum) echo flat gouraud phong lighting depth ;;
    probe-2d-*) echo "$(cut -d- -f3 <<<"$1")" ;;
    probe-*-ambient-*) echo "${1##*-}" ;;
    probe-*-lit-*) echo "${1##*-}" lighting ;;
    *) fail "no rule for the hash '$1'" ;;
  esac
}

# `name=hash` of every hash a run printed (eight hex digits), one a line.
hashes_of() {
  grep -o '[a-z0-9-]*=[0-9a-f]\{8\}\b' <<<"$1" || true
}

echo "host: fixel-footprint"
cargo build --release --locked -q -p fixel-examples --bin fixel-footprint
footprint=$host_target/release/fixel-footprint

for board in "${boards[@]}"; do
  t=${triple[$board]:-}
  [ -n "$t" ] || fail "unknown board '$board' (microbit, mps2-an386)"
  dir=$out_dir/$board
  mkdir -p "$dir"
  # Each build's label, file name and core features.
  labels=(full)
  names=(full)
  sets=("${features[*]}")
  for f in "${features[@]}"; do
    labels+=("without $f")
    names+=("no-$f")
    sets+=("$(tr ' ' '\n' <<<"${features[*]}" | grep -vx "$f" | tr '\n' ' ')")
  done
  labels+=("minimal (flat only)")
  names+=(minimal)
  sets+=(flat)
  if [ "$board" != microbit ]; then
    labels+=("with specialize")
    names+=(specialize)
    sets+=("${features[*]} specialize")
  fi

  echo
  echo "== $board ($t): ${#labels[@]} builds"
  args=()
  declare -A full=()
  for k in "${!labels[@]}"; do
    label=${labels[$k]}
    set=${sets[$k]}
    file=$dir/${names[$k]}.elf
    t0=$SECONDS
    (cd examples/cortex-m && CARGO_PROFILE_RELEASE_OPT_LEVEL=$opt_level \
      thumb_cargo build --release --locked --target "$t" \
      --no-default-features --features "$board probes $set")
    cp "$thumb_target/$t/release/fixel-cortex-m" "$file"
    out=$(timeout 120 qemu-system-arm -machine "$board" -nographic \
      -semihosting-config enable=on,target=native -kernel "$file") || {
      status=$?
      printf '%s\n' "$out"
      fail "$board, $label: the firmware exited with status $status"
    }
    got=$(hashes_of "$out")
    # What this build must print: the full build's hashes whose features it has.
    expected=
    if [ "$k" = 0 ]; then
      while IFS== read -r name hash; do
        needs "$name" >/dev/null # fails on a hash without a rule
        full[$name]=$hash
      done <<<"$got"
      [ ${#full[@]} -gt 0 ] || fail "$board: the full build printed no hash"
      expected=$got
    else
      for name in "${!full[@]}"; do
        ok=1
        for f in $(needs "$name"); do
          grep -qw -- "$f" <<<"$set" || ok=0
        done
        [ $ok = 0 ] || expected+="$name=${full[$name]}"$'\n'
      done
    fi
    diff <(sort <<<"$expected" | sed '/^$/d') <(sort <<<"$got" | sed '/^$/d') >/dev/null || {
      printf '%s\n' "$out"
      echo "expected (from the full build):"
      sort <<<"$expected"
      fail "$board, $label: the hashes differ from the full build's (above)"
    }
    n=$(sed '/^$/d' <<<"$got" | wc -l)
    printf '%-22s %2d hashes equal to the full build'"'"'s  [%d s]\n' "$label:" "$n" $((SECONDS - t0))
    args+=(--elf-set "$label=$file")
  done
  unset full
  "$footprint" "${args[@]}" >"$dir/../features-$board.md"
  "$footprint" "${args[@]}" --json >"$dir/../features-$board.json"
  echo
  if commit=$(git rev-parse --short HEAD 2>/dev/null); then
    git diff --quiet HEAD -- core || commit+=" with changes to core/"
  else
    commit="(not a git checkout)"
  fi
  echo "$board ($t), commit $commit:"
  cat "$dir/../features-$board.md"
done
echo
printf 'firmware-features.sh: %s: every build'"'"'s hashes equal to the full build'"'"'s [%d s]\n' \
  "${boards[*]}" $((SECONDS - start))
