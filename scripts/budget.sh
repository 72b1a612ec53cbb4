#!/usr/bin/env bash
# The project's instruction and memory budgets: measures the reference
# frames (examples/scenes/reference-{flat,gouraud,phong}.json: the
# 960-triangle sphere at 320 x 240) in the fast mode (fixel-render's
# default, the one a product draws with) and in the exact mode (the
# reference) on x86-64 and on the Cortex-M boards, compares each figure with its budget in
# scripts/budget.json and fails when one is over.
#
#   scripts/budget.sh [--budgets FILE] [--set-budgets] [--help]
#
# Every count is deterministic: the same sources, toolchain and QEMU give
# the same figures on every run.
#
# What is measured (keys of target/budget/budget.json):
#
# Keys PLATFORM.METHOD are the fast mode's frames, PLATFORM_exact.METHOD
# the exact mode's. The micro:bit's flash holds one mode's code:
# m0_banded.METHOD come from its firmware built with `fast-reference`
# (the fast reference scenes alone, as a product ships), m0_banded_exact
# from its default build (every scene of the exact mode).
#
# - x86_64.METHOD, x86_64_exact.METHOD: valgrind's callgrind over
#   `fixel-render SCENE --hash --mode fast|exact`, collecting only inside
#   fixel_examples::render::world::render_world_with (--toggle-collect on
#   that exact name, inclusive of everything it calls; a wildcard would
#   also match its closures, whose entry toggles the collection off): the frame's
#   allocation and clear, camera and lights, the vertex cache and the draw.
#   Parsing the scene file, the PNG or hash output and freeing the frame
#   are not counted.
# - m0_full.METHOD, m4f_full.METHOD (and _exact), m0_banded.METHOD: guest
#   instructions of one reference frame under QEMU, counted by the TCG
#   plugin scripts/qemu-icount/phase.c from the entry of the firmware's
#   reference::frame_hash_fast or ::frame_hash (full frames) or
#   reference::banded_hash_fast or ::banded_hash (bands) to its return: camera and lights, the frame's (or each band's) clear,
#   binning and drawing. The FNV-1a hash the firmware computes of the frame
#   is left out: the plugin pauses the count from the entry of
#   scene::Fnv1a::frame and ::pixels (never inlined) until they return,
#   everything they call included; only the call instructions and, in
#   bands, the loop over a band's rows that calls them stay in. m0_full is
#   the AN386's firmware built for thumbv6m-none-eabi and run on QEMU's
#   mps2-an386 (full frame, vertex cache), m0_banded the micro:bit's
#   (thumbv6m, 1-row bands with row bins, 16 KiB of RAM), m4f_full the
#   AN386's for thumbv7em-none-eabihf. The AN386 builds add the core's
#   `specialize` feature (a default of the core: one pixel loop per draw
#   setting), as a board with the flash for it would; the micro:bit's
#   256 KiB hold the loops of the default settings and of a shaded mesh
#   drawn alone and opaque (`specialize-default`, in its fast build)
#   or the general loop only
#   (its default build), which checks the settings at each pixel. All give
#   the same pixels.
# - m0_span_gouraud_per_px (m0_span_exact_gouraud_per_px): the
#   instructions inside the span loops (fixel::raster::traverse::span,
#   self) of m0_full's fast (exact) Gouraud frame,
#   divided by the frame's covered pixels: those whose Z differs from the
#   clear value (Z_FAR, 65535) in `fixel-render --depth` of the same frame.
# - banded_setups_per_triangle (banded_exact_setups_per_triangle): the
#   entries of the rasterizer's triangle setup (fixel::raster::Rasterizer::
#   setup, never inlined) in the micro:bit's fast (exact) Gouraud frame,
#   divided by those of m0_full's fast (exact) Gouraud frame (each
#   triangle that reaches the rasterizer set up once).
# - microbit_stack_bytes (microbit_exact_stack_bytes): the stack high-water
#   mark of the micro:bit's firmware built with `fast-reference` (its
#   default build) over its whole run: the top of RAM (_stack_start) minus
#   the lowest address a store instruction wrote between the end of .bss
#   (__sheap) and the top (the plugin's memory callback; the core's own
#   stacking of an exception frame is not an instruction, and the firmware
#   takes none). The fast build keeps its band, bins and caches in static
#   RAM, so its stack is the pipeline's calls; the default build keeps
#   them on the stack. The log names the function whose store reached it.
# - microbit_ram_bytes (microbit_exact_ram_bytes): the same build's static
#   RAM (.data and .bss) plus its stack high-water mark: all the RAM it
#   uses, of the micro:bit's 16,384 bytes.
#
# Each key of scripts/budget.json holds `budget` (the ceiling CI holds,
# about 1 % above the value measured when it was set, ratcheted down as
# the pipeline gets cheaper), `goal` (the final target, or null)
# and `baseline` (the value measured when the budget was set). Writes
# target/budget/budget.json and budget.md (key, measured, budget, goal,
# ok) and, for each firmware frame, NAME.MODE.METHOD.functions (instructions,
# entries and name of every function the frame ran, costliest first),
# prints the table and how far each key is from its goal, and two
# reported checks that do not change the exit status: flat no dearer than
# Gouraud on each platform, Phong no dearer than its baseline.
#
# Options:
#   --budgets FILE  read the budgets from FILE (default scripts/budget.json)
#   --set-budgets   write FILE anew: each budget the measured value plus 1 %
#                   rounded up to three significant digits, each baseline
#                   the measured value, goals kept
#   -h, --help      print this help
#
# Exit status: 0 when every key is within its budget, 1 when one is over
# (each named) or a measurement failed, 2 on bad arguments.
#
# Builds fixel-render (host, release) and the firmware as
# scripts/firmware.sh does, into $CARGO_TARGET_DIR/thumb (default
# target/thumb; with rustup's thumb targets, set THUMB_CARGO=cargo). Needs
# valgrind, qemu-system-arm (tried with 7.2), the ARM binutils, gcc and
# python3. Takes about 35 s with the builds cached (a cold build of the
# thumb targets adds a few minutes).
set -euo pipefail

usage() {
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'
}
bad() {
  echo "budget.sh: $*" >&2
  echo "usage: scripts/budget.sh [--budgets FILE] [--set-budgets] [--help]" >&2
  exit 2
}
log() { echo "budget.sh: $*" >&2; }
fail() {
  echo "budget.sh: $*" >&2
  exit 1
}

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
budgets=$root/scripts/budget.json
set_budgets=
while [ $# -gt 0 ]; do
  case $1 in
    -h | --help)
      usage
      exit 0
      ;;
    --budgets)
      [ $# -ge 2 ] || bad "--budgets needs a file"
      budgets=$2
      shift 2
      ;;
    --budgets=*)
      budgets=${1#--budgets=}
      shift
      ;;
    --set-budgets)
      set_budgets=1
      shift
      ;;
    *) bad "unknown argument '$1'" ;;
  esac
done
[ -n "$budgets" ] || bad "--budgets needs a file"
[ -r "$budgets" ] || bad "cannot read the budgets file '$budgets'"
python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$budgets" 2>/dev/null ||
  bad "'$budgets' is not valid JSON"
for tool in valgrind qemu-system-arm arm-none-eabi-nm arm-none-eabi-objdump gcc python3; do
  command -v "$tool" >/dev/null || fail "$tool is not installed (see EMBEDDED.md, Tools; valgrind: apt-get install valgrind)"
done

host_target=${CARGO_TARGET_DIR:-$root/target}
thumb_target=$host_target/thumb
out=$host_target/budget
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
results=$tmp/results # "key value" lines
: >"$results"
methods=(flat gouraud phong)

# shellcheck source=scripts/thumb-cargo.sh
. "$root/scripts/thumb-cargo.sh"

# --- Builds -----------------------------------------------------------------
log "building fixel-render (release)"
cargo build --release --locked -q -p fixel-examples --bin fixel-render
render=$host_target/release/fixel-render
# host_hash[MODE.METHOD]: fixel-render's hash of the reference scene file.
declare -A host_hash
for mode in exact fast; do
  for m in "${methods[@]}"; do
    host_hash[$mode.$m]=$("$render" "examples/scenes/reference-$m.json" --hash --mode $mode |
      sed -n 's/^fnv1a=\([0-9a-f]\{8\}\)$/\1/p')
    [ -n "${host_hash[$mode.$m]}" ] || fail "fixel-render printed no hash for reference-$m.json (--mode $mode)"
  done
done

# NAME TRIPLE FEATURE: the firmware, copied to $out/NAME.elf (the micro:bit's
# and the AN386's thumbv6m builds share one output path).
build_firmware() {
  log "building the firmware: $1 ($2, --features $3)"
  (cd examples/cortex-m && thumb_cargo build -q --release --locked --target "$2" --features "$3")
  cp "$thumb_target/$2/release/fixel-cortex-m" "$out/$1.elf"
}
build_firmware m0_full thumbv6m-none-eabi "mps2-an386 specialize"
build_firmware m0_banded thumbv6m-none-eabi microbit
build_firmware m0_banded_fast thumbv6m-none-eabi "microbit fast-reference specialize-default"
build_firmware m4f_full thumbv7em-none-eabihf "mps2-an386 specialize"
gcc -O2 -shared -fPIC -fvisibility=hidden -o "$tmp/phase.so" scripts/qemu-icount/phase.c

# --- x86-64 -----------------------------------------------------------------
for mode in fast exact; do
  for m in "${methods[@]}"; do
    log "x86-64: callgrind over fixel-render reference-$m.json --hash --mode $mode"
    cg=$tmp/callgrind-$mode-$m.out
    printed=$(valgrind --tool=callgrind --callgrind-out-file="$cg" \
      --toggle-collect='fixel_examples::render::world::render_world_with' \
      "$render" "examples/scenes/reference-$m.json" --hash --mode $mode 2>"$tmp/valgrind.log") ||
      fail "valgrind failed on reference-$m.json: $(tail -5 "$tmp/valgrind.log")"
    [ "$printed" = "fnv1a=${host_hash[$mode.$m]}" ] || fail "fixel-render under valgrind printed '$printed'"
    # render_world_with must have been entered: callgrind names it once collected.
    grep -q 'render_world_with' "$cg" || fail "callgrind saw no render_world_with (the toggle matched nothing)"
    n=$(awk '/^totals:/ { print $2 }' "$cg")
    [ -n "$n" ] && [ "$n" -gt 0 ] || fail "callgrind counted nothing for reference-$m.json"
    echo "x86_64.$mode.$m $n" >>"$results"
  done
done

# Covered pixels of the Gouraud frame: Z below the clear value in the
# 16-bit greyscale PNG of --depth (decoded here with python3's zlib).
"$render" examples/scenes/reference-gouraud.json --depth "$tmp/depth.png" --hash --mode exact >/dev/null
covered=$(python3 - "$tmp/depth.png" <<'EOF'
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat = 8, b""
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
        assert (depth, ctype, interlace) == (16, 0, 0), "expected 16-bit greyscale, not interlaced"
    elif kind == b"IDAT":
        idat += body
    pos += 12 + n
raw, bpp, stride = zlib.decompress(idat), 2, 2 * w
prev, covered = bytearray(stride), 0
for y in range(h):
    f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - bpp] if i >= bpp else 0
        b, c = prev[i], prev[i - bpp] if i >= bpp else 0
        if f == 1: line[i] = (line[i] + a) & 255
        elif f == 2: line[i] = (line[i] + b) & 255
        elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    covered += sum(1 for x in range(w) if (line[2 * x] << 8 | line[2 * x + 1]) != 65535)
    prev = line
print(covered)
EOF
)
[ "$covered" -gt 0 ] || fail "no covered pixels in the Gouraud frame's depth"

# --- Firmware under QEMU ----------------------------------------------------
# NAME MACHINE MODES [stack]: runs $out/NAME.elf with the phase plugin,
# phases cut at the entry of reference::frame_hash (full frames) or
# ::banded_hash (bands), and of ::frame_hash_fast when MODES is "exact
# fast", and at each return from them (phase 1 the exact flat frame, 3
# Gouraud's, 5 Phong's; 7, 9, 11 the fast ones), the hash paused; writes
# "NAME.MODE.METHOD TOTAL", "NAME.MODE.METHOD.hash ...", ".span", ".setups".
measure_firmware() {
  local name=$1 machine=$2 modes=$3 elf=$out/$1.elf fn=frame_hash
  [ "${name#m0_banded}" = "$name" ] || fn=banded_hash
  # A build drawing the fast mode alone: its phases start at the fast
  # mode's entry.
  local first=$fn
  [ "$modes" != fast ] || first=${fn}_fast
  local syms=$tmp/$name.syms names=$tmp/$name.names dis=$tmp/$name.dis
  # Functions: address-sorted, one per address (identical code folded by
  # the linker shares one), each ending where the next begins at the
  # latest (as scripts/qemu-icount-3d.sh).
  arm-none-eabi-nm -S -C "$elf" | awk '$3 ~ /^[TtWw]$/ && NF >= 4' | sort -k1,1 -u |
    while read -r a s _ n; do echo "$((16#$a)) $((16#$a + 16#$s)) $n"; done |
    awk -v syms="$syms" -v names="$names" '
      { L[NR] = $1; H[NR] = $2; $1 = $2 = ""; sub(/^ +/, ""); N[NR] = $0 }
      END { for (i = 1; i <= NR; i++) { h = H[i]; if (i < NR && L[i + 1] < h) h = L[i + 1]
            printf "%x %x\n", L[i], h > syms; print N[i] > names } }'
  arm-none-eabi-objdump -d --no-show-raw-insn "$elf" >"$dis"
  # Addresses (hex, no 0x) of the functions whose demangled name matches.
  addrs() { arm-none-eabi-nm -C "$elf" | awk -v re="$1" '$2 ~ /^[Tt]$/ { a = $1; $1 = $2 = ""; if ($0 ~ re) print a }' |
    sort -u | while read -r a; do printf '%x\n' "$((16#$a))"; done; }
  # The return addresses of the calls to the functions at addresses $@
  # from outside them ("tail ADDR" for a jump to one).
  returns() {
    awk -v targets="$*" '
      BEGIN { n = split(targets, t, " "); for (i = 1; i <= n; i++) T[t[i]] = 1 }
      /^[0-9a-f]+ <.*>:$/ { f = $1; sub(/^0+/, "", f); inside = (f in T); want = 0; next }
      inside { next }
      /^ *[0-9a-f]+:/ {
        a = $1; sub(":", "", a)
        if (want) { print a; want = 0 }
        if ($2 ~ /^bl(\.w)?$/ && ($3 in T)) want = 1
        else if ($2 ~ /^b(\.w|\.n)?$/ && ($3 in T) && $4 ~ />$/ && $4 !~ /\+0x/) { print "tail " a; exit }
      }' "$dis"
  }
  local frame_at hash_at frame_ret hash_ret
  frame_at=$(addrs "fixel_cortex_m::reference::$first\$")
  [ "$(wc -w <<<"$frame_at")" = 1 ] || fail "$name: no single reference::$first in the ELF"
  if [ "$modes" = "exact fast" ]; then
    local fast_at
    fast_at=$(addrs "fixel_cortex_m::reference::${fn}_fast\$")
    [ "$(wc -w <<<"$fast_at")" = 1 ] || fail "$name: no single reference::${fn}_fast in the ELF"
    frame_at="$frame_at $fast_at"
  fi
  hash_at=$(addrs 'fixel_cortex_m::scene::Fnv1a>::(frame|pixels)')
  [ -n "$hash_at" ] || fail "$name: no scene::Fnv1a::frame or ::pixels in the ELF (inlined?)"
  frame_ret=$(returns "$frame_at")
  hash_ret=$(returns $hash_at)
  ! grep -q tail <<<"$frame_ret $hash_ret" || fail "$name: a tail call to a measured function"
  [ -n "$frame_ret" ] || fail "$name: no call to reference::$first"
  local args="out=$tmp/$name.phases,syms=$syms" a
  for a in $frame_at $frame_ret; do args+=",mark=0x$a"; done
  for a in $hash_at; do args+=",pause=0x$a"; done
  for a in $hash_ret; do args+=",resume=0x$a"; done
  if [ "${4:-}" = stack ]; then
    local lo hi
    lo=$(arm-none-eabi-nm "$elf" | awk '$3 == "__sheap" { print $1 }')
    hi=$(arm-none-eabi-nm "$elf" | awk '$3 == "_stack_start" { print $1 }')
    [ -n "$lo" ] && [ -n "$hi" ] || fail "$name: no __sheap or _stack_start in the ELF"
    args+=",stlo=0x$lo,sthi=0x$hi"
    echo "$name.stack_top $((16#$hi))" >>"$results"
    # Static RAM: .data and .bss.
    echo "$name.static_ram $(arm-none-eabi-size "$elf" | awk 'NR == 2 { print $2 + $3 }')" >>"$results"
  fi
  log "QEMU $machine: $name.elf with the phase plugin"
  timeout 600 qemu-system-arm -machine "$machine" -nographic -semihosting-config enable=on,target=native \
    -kernel "$elf" -plugin "$tmp/phase.so,$args" -d plugin </dev/null >"$tmp/$name.stdout" 2>&1 || {
    local status=$?
    cat "$tmp/$name.stdout" >&2
    fail "$name: the firmware exited with status $status"
  }
  local mode m
  for mode in $modes; do
    local suffix=
    [ "$mode" = exact ] || suffix=-$mode
    for m in "${methods[@]}"; do
      local got
      got=$(sed -n "s/^reference-$m$suffix=\([0-9a-f]\{8\}\)$/\1/p" "$tmp/$name.stdout")
      [ "$got" = "${host_hash[$mode.$m]}" ] ||
        fail "$name: reference-$m$suffix=${got:-(none)}, the host's is ${host_hash[$mode.$m]}: not the frame measured"
    done
  done
  grep -qx 'depth 0' "$tmp/$name.phases" || fail "$name: the count ended paused (a hash call not returned to)"
  local deepest
  deepest=$(awk '$1 == "stackpc" { print $2 }' "$tmp/$name.phases")
  if [ -n "$deepest" ]; then
    log "$name: the deepest store of the stack is in $(arm-none-eabi-addr2line -f -C -e "$elf" "0x$deepest" | head -n 1)"
  fi
  awk -v name="$name" -v names="$names" -v out="$out" -v modes="$modes" '
    BEGIN { n = 0; while ((getline line < names) > 0) N[n++] = line; N[n] = "(outside any function)"
            nm = split(modes, mode, " "); split("flat gouraud phong", method, " ")
            for (i = 0; i < nm; i++) for (j = 0; j < 3; j++) M[6 * i + 2 * j + 1] = mode[i + 1] "." method[j + 1] }
    $1 == "paused" { P[$2] += $3; next }
    $1 == "stack" { print name ".stack_lowest", $2; next }
    $1 == "stackphase" { SP[$2] = $3; next }
    $1 == "depth" || $1 == "pauses" { next }
    { T[$1] += $3; if ($1 > maxp) maxp = $1
      if ($1 % 2 == 1) { F[$1, $2] += $3; C[$1, $2] += $4; fns[$2] = 1 }
      if (N[$2] ~ /fixel::raster::traverse::span/) S[$1] += $3
      if (N[$2] ~ /fixel::raster::Rasterizer.*>::setup(::<|$)/ && N[$2] !~ /closure/) E[$1] += $4 }
    END {
      if (maxp < 6 * nm) { print "error: only " maxp + 1 " phases"; exit }
      for (p = 1; p < 6 * nm; p += 2) {
        print name "." M[p], T[p] + 0
        print name "." M[p] ".hash", P[p] + 0
        print name "." M[p] ".span", S[p] + 0
        print name "." M[p] ".setups", E[p] + 0
        if (p in SP) print name "." M[p] ".stack_lowest", SP[p]
        # Every function of the frame, costliest first: the profile beside
        # the budget (target/budget/NAME.METHOD.functions).
        file = out "/" name "." M[p] ".functions"
        cmd = "sort -k1,1nr > " file
        for (f in fns) if (F[p, f] > 0) printf "%d %d %s\n", F[p, f], C[p, f], N[f] | cmd
        close(cmd)
      }
    }' "$tmp/$name.phases" >>"$results"
  ! grep -q '^error' "$results" || fail "$name: $(grep '^error' "$results")"
}
measure_firmware m0_full mps2-an386 "exact fast"
measure_firmware m4f_full mps2-an386 "exact fast"
measure_firmware m0_banded microbit exact stack
measure_firmware m0_banded_fast microbit fast stack
echo "covered_pixels.gouraud $covered" >>"$results"

# --- Report -----------------------------------------------------------------
python3 - "$results" "$budgets" "$out" "$set_budgets" <<'EOF'
import json, math, os, sys

results, budgets_path, out, set_budgets = sys.argv[1:5]
raw = {}
for line in open(results):
    k, v = line.split()
    raw[k] = int(v)
# Keys: PLATFORM.METHOD in the fast mode (fixel-render's default; the
# micro:bit's from its build with the fast reference scenes alone, whose
# flash holds one mode's code); PLATFORM_exact.METHOD in the exact mode
# (the micro:bit's from its default build).
platforms = ("x86_64", "m0_full", "m0_banded", "m4f_full")
methods = ("flat", "gouraud", "phong")
source = {}
for p in platforms:
    for x in methods:
        source[f"{p}.{x}"] = f"{p}{'_fast' if p == 'm0_banded' else ''}.fast.{x}"
        source[f"{p}_exact.{x}"] = f"{p}.exact.{x}"
m = {k: raw[v] for k, v in source.items()}
covered = raw["covered_pixels.gouraud"]
m["m0_span_gouraud_per_px"] = round(raw["m0_full.fast.gouraud.span"] / covered, 2)
m["m0_span_exact_gouraud_per_px"] = round(raw["m0_full.exact.gouraud.span"] / covered, 2)
if raw["m0_full.exact.gouraud.setups"] == 0:
    sys.exit("budget.sh: no triangle setups counted in the full Gouraud frame")
if raw["m0_full.fast.gouraud.setups"] == 0:
    sys.exit("budget.sh: no triangle setups counted in the full fast Gouraud frame")
m["banded_setups_per_triangle"] = round(
    raw["m0_banded_fast.fast.gouraud.setups"] / raw["m0_full.fast.gouraud.setups"], 3)
m["banded_exact_setups_per_triangle"] = round(
    raw["m0_banded.exact.gouraud.setups"] / raw["m0_full.exact.gouraud.setups"], 3)
m["microbit_stack_bytes"] = raw["m0_banded_fast.stack_top"] - raw["m0_banded_fast.stack_lowest"]
m["microbit_exact_stack_bytes"] = raw["m0_banded.stack_top"] - raw["m0_banded.stack_lowest"]
m["microbit_ram_bytes"] = raw["m0_banded_fast.static_ram"] + m["microbit_stack_bytes"]
m["microbit_exact_ram_bytes"] = raw["m0_banded.static_ram"] + m["microbit_exact_stack_bytes"]
order = [f"{p}.{x}" for p in platforms for x in methods]
order += [f"{p}_exact.{x}" for p in platforms for x in methods]
order += ["m0_span_gouraud_per_px", "m0_span_exact_gouraud_per_px", "banded_setups_per_triangle",
          "banded_exact_setups_per_triangle", "microbit_stack_bytes", "microbit_exact_stack_bytes",
          "microbit_ram_bytes", "microbit_exact_ram_bytes"]
mode_of = {k: ("exact" if "exact" in k else "fast") for k in order}

budgets = json.load(open(budgets_path))
if set_budgets:
    def up(v):  # v plus 1 %, rounded up to three significant digits
        v = v * 1.01
        e = math.floor(math.log10(v)) - 2
        return round(math.ceil(v / 10 ** e - 1e-9) * 10 ** e, max(0, -e))
    new = {k: v for k, v in budgets.items() if k.startswith("_")}
    for k in order:
        old = budgets.get(k, {})
        b = up(m[k])
        new[k] = {"budget": int(b) if b == int(b) else b, "goal": old.get("goal"), "baseline": m[k]}
    with open(budgets_path, "w") as f:
        json.dump(new, f, indent=2)
        f.write("\n")
    budgets = new
    print(f"budget.sh: wrote {budgets_path}", file=sys.stderr)

missing = [k for k in order if k not in budgets or "budget" not in budgets[k]]
if missing:
    sys.exit(f"budget.sh: no budget for {', '.join(missing)} in {budgets_path}")

def fmt(v):
    if v is None:
        return "-"
    return f"{v:,.3f}".rstrip("0").rstrip(".") if isinstance(v, float) else f"{v:,}"

rows, over = [], []
for k in order:
    b, g = budgets[k]["budget"], budgets[k].get("goal")
    ok = m[k] <= b
    if not ok:
        over.append(k)
    rows.append({"key": k, "mode": mode_of[k], "measured": m[k], "budget": b, "goal": g, "ok": ok,
                 "to_goal": None if g is None else round(m[k] / g, 2)})

checks = []
frames = list(platforms) + [f"{p}_exact" for p in platforms]
for p in frames:
    f, gr = m[f"{p}.flat"], m[f"{p}.gouraud"]
    checks.append({"check": f"{p}: flat no dearer than Gouraud", "ok": f <= gr,
                   "detail": f"flat {f:,}, Gouraud {gr:,}"})
for p in frames:
    k = f"{p}.phong"
    base = budgets[k].get("baseline")
    checks.append({"check": f"{p}: Phong no dearer than its baseline", "ok": base is None or m[k] <= base,
                   "detail": f"Phong {m[k]:,}, baseline {fmt(base)}"})

detail = {k: v for k, v in sorted(raw.items())}
doc = {"measured": {k: m[k] for k in order}, "rows": rows, "checks": checks, "counts": detail,
       "over_budget": over}
with open(os.path.join(out, "budget.json"), "w") as f:
    json.dump(doc, f, indent=2)
    f.write("\n")

lines = ["| key | mode | measured | budget | goal | ok |", "|---|---|--:|--:|--:|---|"]
for r in rows:
    lines.append(f"| `{r['key']}` | {r['mode']} | {fmt(r['measured'])} | {fmt(r['budget'])} | {fmt(r['goal'])} | "
                 f"{'yes' if r['ok'] else '**over**'} |")
lines.append("")
lines.append("| check | ok | |")
lines.append("|---|---|---|")
for c in checks:
    lines.append(f"| {c['check']} | {'yes' if c['ok'] else 'no'} | {c['detail']} |")
md = "\n".join(lines) + "\n"
with open(os.path.join(out, "budget.md"), "w") as f:
    f.write(md)
print(md, end="")
print()
for r in rows:
    if r["goal"] is not None:
        print(f"{r['key']}: {fmt(r['measured'])}, goal {fmt(r['goal'])}: {r['to_goal']}x the goal")
print(f"hash (left out of the frames): m0_full Gouraud {raw['m0_full.fast.gouraud.hash']:,}, "
      f"m0_banded {raw['m0_banded_fast.fast.gouraud.hash']:,}, m4f_full {raw['m4f_full.fast.gouraud.hash']:,}; "
      f"covered pixels {covered:,}; triangle setups: full "
      f"{raw['m0_full.fast.gouraud.setups']:,}, bands {raw['m0_banded_fast.fast.gouraud.setups']:,} "
      f"(exact: {raw['m0_full.exact.gouraud.setups']:,}, {raw['m0_banded.exact.gouraud.setups']:,})")
for build, mode in (("m0_banded_fast", "fast"), ("m0_banded", "exact")):
    top = raw[f"{build}.stack_top"]
    print(f"micro:bit stack a frame, {mode} build (the most below the top of RAM while it is drawn): " + ", ".join(
        f"{meth} {top - raw[f'{build}.{mode}.{meth}.stack_lowest']:,}"
        for meth in ("flat", "gouraud", "phong") if f"{build}.{mode}.{meth}.stack_lowest" in raw)
        + f"; the whole run {top - raw[f'{build}.stack_lowest']:,}")
print(f"wrote {os.path.join(out, 'budget.json')} and budget.md", file=sys.stderr)
if over:
    for k in over:
        r = next(r for r in rows if r["key"] == k)
        print(f"budget.sh: {k} is over its budget: {fmt(r['measured'])} > {fmt(r['budget'])}", file=sys.stderr)
    sys.exit(1)
print("budget.sh: every key within its budget", file=sys.stderr)
EOF
