#!/usr/bin/env bash
# Fuzzes each target of fuzz/ (raster, pipeline, scene) for a bounded time.
#
#   scripts/fuzz.sh [SECONDS]     (default 60 seconds a target)
#
# FUZZ_RUNS=N runs each target N executions instead of SECONDS;
# FUZZ_SANITIZER=none builds without AddressSanitizer (cargo-fuzz's
# default, `address`): the core has no unsafe code, and the targets run
# about five times as fast, e.g. ten million executions a target with
# `FUZZ_RUNS=10000000 FUZZ_SANITIZER=none scripts/fuzz.sh` (about 30 min
# for raster, 10 for pipeline on one core here). Overflow checks are on
# either way (cargo-fuzz builds with debug assertions).
#
# Needs rustup's nightly toolchain (cargo-fuzz builds with sanitizer flags
# only nightly accepts) and fails loudly when it is missing; installs
# cargo-fuzz from crates.io when it is absent. Each target starts from its
# committed seeds in fuzz/corpus/<target>/ (for the scene target, the
# scene files of examples/scenes/ but obj.json) and grows a corpus in a scratch directory, so the
# tree stays clean. Exits non-zero on the first target that crashes,
# printing the reproducer's path and the command that replays it.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
seconds=${1:-60}
case $seconds in
  '' | *[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, not '$seconds'" >&2; exit 2 ;;
esac
runs=${FUZZ_RUNS:-}
case $runs in
  *[!0-9]*) echo "fuzz.sh: FUZZ_RUNS must be a whole number, not '$runs'" >&2; exit 2 ;;
esac
sanitizer=${FUZZ_SANITIZER:-address}
case $sanitizer in
  address | none) ;;
  *) echo "fuzz.sh: FUZZ_SANITIZER must be address or none, not '$sanitizer'" >&2; exit 2 ;;
esac
if [ -n "$runs" ]; then
  budget=(-runs="$runs")
  each="$runs executions"
else
  budget=(-max_total_time="$seconds")
  each="$seconds s"
fi

if [ -d "${HOME:-/root}/.cargo/bin" ]; then
  export PATH="${HOME:-/root}/.cargo/bin:$PATH"
fi
command -v rustup >/dev/null || { echo "fuzz.sh: rustup is not installed; the fuzz targets need its nightly toolchain" >&2; exit 1; }
if ! rustup toolchain list | grep -q '^nightly'; then
  echo "fuzz.sh: FAILED: the nightly toolchain is missing (rustup toolchain install nightly); cargo-fuzz needs it" >&2
  exit 1
fi
rustup run nightly rustc --version
if ! cargo fuzz --version >/dev/null 2>&1; then
  echo "fuzz.sh: installing cargo-fuzz"
  cargo install cargo-fuzz --locked
fi
cargo fuzz --version

export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target}/fuzz
targets=(raster pipeline scene)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cd "$root/fuzz"
cargo +nightly fuzz build -s "$sanitizer" 2>&1 | sed '/^ *Compiling /d' | tail -n 40 || {
  echo "fuzz.sh: FAILED: the fuzz targets do not build" >&2
  exit 1
}
for t in "${targets[@]}"; do
  mkdir -p "$work/$t" "artifacts/$t"
  echo "=== fuzz $t for $each (sanitizer: $sanitizer)"
  log=$work/$t.log
  if ! cargo +nightly fuzz run -s "$sanitizer" "$t" "$work/$t" "corpus/$t" -- \
    "${budget[@]}" -rss_limit_mb=2048 -timeout=10 >"$log" 2>&1; then
    tail -n 60 "$log"
    crash=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
    # libFuzzer names the reproducer with cargo-fuzz's absolute artifact prefix.
    crash=${crash:-$root/fuzz/artifacts/$t/}
    echo "fuzz.sh: FAILED: target $t crashed; reproducer: $crash" >&2
    echo "fuzz.sh: replay with: (cd fuzz && cargo +nightly fuzz run -s $sanitizer $t $crash)" >&2
    exit 1
  fi
  grep -E '^Done [0-9]+ runs' "$log" || tail -n 2 "$log"
done
echo "fuzz.sh: ${#targets[@]} targets fuzzed for $each each, no crash"
