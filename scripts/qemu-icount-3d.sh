#!/usr/bin/env bash
# Guest instructions of the firmware (examples/cortex-m) on the Cortex-M0
# (QEMU `microbit`, thumbv6m-none-eabi) and the Cortex-M4F (QEMU
# `mps2-an386`, thumbv7em-none-eabihf), split by phase of the run (2D scene,
# sphere and mesh, then the 3D frame of each method: flat, Gouraud, Phong)
# and, within each phase, by function, with the number of times each
# function was entered. Counted exactly by a small QEMU 7.2 TCG plugin whose
# source this script writes out (it counts whole translation blocks, like
# the "tb-granular" figure of EMBEDDED.md's qemu-icount plugin, whose exact
# count of the run is printed beside the total to compare).
#
#   scripts/qemu-icount-3d.sh [path/to/icount.c]
#
# Builds the firmware exactly as CI does, into $CARGO_TARGET_DIR/thumb
# (default target/thumb). Needs what .ci/run installs and gcc. Output, per
# core: the run's total, each phase's total, and for each method's frame the
# instructions by group and the 30 costliest functions ("instructions
# entries function").
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
icount_src=${1:-$root/../shared/tools/qemu-icount/icount.c}
thumb_target=${CARGO_TARGET_DIR:-$root/target}/thumb
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

(cd examples/cortex-m && for tb in thumbv6m-none-eabi:microbit thumbv7em-none-eabihf:mps2-an386; do
  RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 CARGO_TARGET_THUMBV6M_NONE_EABI_LINKER=arm-none-eabi-ld \
    CARGO_TARGET_THUMBV7EM_NONE_EABIHF_LINKER=arm-none-eabi-ld \
    /usr/bin/cargo build -q --release --locked --target "${tb%%:*}" --features "${tb#*:}" \
    -Zbuild-std=core --target-dir "$thumb_target"
done)

cat >"$tmp/phase.c" <<'EOF'
/* QEMU 7.2 TCG plugin (API v1): executed guest instructions per function and
   per phase. syms=FILE lists "lo hi" ranges (one per line, sorted, the line
   number is the function's index); each mark=ADDR starts a new phase when
   the instruction at ADDR executes. Writes "phase index instructions entries" lines to out=,
   and with plo=ADDR,phi=ADDR "pc phase address count" for each instruction in [plo, phi).
   Counts are per translation block, as the block executes as a whole. */
#include <stdint.h>
#include <stddef.h>
#include <stdio.h>
#include <stdbool.h>
#include <string.h>
#include <stdlib.h>
typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb; struct qemu_plugin_insn;
typedef struct { const char *target_name; struct { int min, cur; } version; bool system_emulation;
                 union { struct { int smp_vcpus, max_vcpus; } system; }; } qemu_info_t;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
typedef void (*tb_trans_cb)(qemu_plugin_id_t, struct qemu_plugin_tb *);
typedef void (*udata_cb)(qemu_plugin_id_t, void *);
typedef void (*vcpu_udata_cb)(unsigned int, void *);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t, tb_trans_cb);
void qemu_plugin_register_vcpu_tb_exec_cb(struct qemu_plugin_tb *, vcpu_udata_cb, enum qemu_plugin_cb_flags, void *);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *, size_t);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t, udata_cb, void *);
void qemu_plugin_outs(const char *);
__attribute__((visibility("default"))) int qemu_plugin_version = 1;

#define MAXP 64
#define MAXS 8192
#define MAXM 16
static uint64_t slo[MAXS], shi[MAXS]; static int ns;
static uint64_t marks[MAXM]; static int nm;
static uint64_t counts[MAXP][MAXS + 1], calls[MAXP][MAXS + 1];
static int phase;
static uint64_t plo = 1, phi = 0; static uint64_t *pcc;  /* per-halfword counts in [plo, phi) per phase */
static FILE *out_file;
struct tbi { uint32_t n; uint32_t *off; uint16_t sym[]; };  /* sym | 0x8000 at a marker, | 0x4000 at a function entry */

static int lookup(uint64_t pc) {
    int a = 0, b = ns;
    while (a < b) { int m = (a + b) / 2; if (shi[m] <= pc) a = m + 1; else b = m; }
    return (a < ns && slo[a] <= pc) ? a : ns;
}
static void exec(unsigned int vcpu, void *p) {
    struct tbi *t = p;
    for (uint32_t i = 0; i < t->n; i++) {
        uint16_t s = t->sym[i];
        if ((s & 0x8000) && phase < MAXP - 1) phase++;
        counts[phase][s & 0x3fff]++;
        if (s & 0x4000) calls[phase][s & 0x3fff]++;
        if (t->off[i] != UINT32_MAX) pcc[(uint64_t)phase * ((phi - plo) / 2) + t->off[i]]++;
    }
}
static void trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb) {
    size_t n = qemu_plugin_tb_n_insns(tb);
    struct tbi *t = malloc(sizeof *t + n * sizeof(uint16_t));
    t->n = n;
    t->off = malloc(n * sizeof(uint32_t));
    for (size_t i = 0; i < n; i++) {
        uint64_t pc = qemu_plugin_insn_vaddr(qemu_plugin_tb_get_insn(tb, i));
        uint16_t s = lookup(pc);
        if (s < ns && slo[s] == pc) s |= 0x4000;
        for (int k = 0; k < nm; k++) if (marks[k] == pc) s |= 0x8000;
        t->sym[i] = s;
        t->off[i] = (pc >= plo && pc < phi) ? (uint32_t)((pc - plo) / 2) : UINT32_MAX;
    }
    qemu_plugin_register_vcpu_tb_exec_cb(tb, exec, QEMU_PLUGIN_CB_NO_REGS, t);
}
static void at_exit(qemu_plugin_id_t id, void *p) {
    if (!out_file) return;
    for (int ph = 0; ph <= phase; ph++)
        for (int s = 0; s <= ns; s++)
            if (counts[ph][s]) fprintf(out_file, "%d %d %llu %llu\n", ph, s, (unsigned long long)counts[ph][s], (unsigned long long)calls[ph][s]);
    for (int ph = 0; pcc && ph <= phase; ph++)
        for (uint64_t k = 0; k < (phi - plo) / 2; k++)
            if (pcc[ph * ((phi - plo) / 2) + k])
                fprintf(out_file, "pc %d %llx %llu\n", ph, (unsigned long long)(plo + 2 * k),
                        (unsigned long long)pcc[ph * ((phi - plo) / 2) + k]);
    fclose(out_file);
}
__attribute__((visibility("default")))
int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv) {
    for (int i = 0; i < argc; i++)
        if (strncmp(argv[i], "out=", 4) == 0) out_file = fopen(argv[i] + 4, "w");
        else if (strncmp(argv[i], "mark=", 5) == 0 && nm < MAXM) marks[nm++] = strtoull(argv[i] + 5, NULL, 0);
        else if (strncmp(argv[i], "plo=", 4) == 0) plo = strtoull(argv[i] + 4, NULL, 0);
        else if (strncmp(argv[i], "phi=", 4) == 0) phi = strtoull(argv[i] + 4, NULL, 0);
        else if (strncmp(argv[i], "syms=", 5) == 0) {
            FILE *f = fopen(argv[i] + 5, "r");
            if (!f) return 1;
            unsigned long long a, b;
            while (ns < MAXS && fscanf(f, "%llx %llx", &a, &b) == 2) { slo[ns] = a; shi[ns] = b; ns++; }
            fclose(f);
        }
    if (phi > plo) pcc = calloc((size_t)MAXP * ((phi - plo) / 2), sizeof(uint64_t));
    qemu_plugin_register_vcpu_tb_trans_cb(id, trans);
    qemu_plugin_register_atexit_cb(id, at_exit, NULL);
    return 0;
}
EOF
gcc -O2 -shared -fPIC -fvisibility=hidden -o "$tmp/phase.so" "$tmp/phase.c"
gcc -O2 -shared -fPIC -fvisibility=hidden -o "$tmp/icount.so" "$icount_src"

phases=(start-up "2D scene" "2D print" "sphere, mesh" flat "(return)" gouraud "(return)" phong
  "print, flash mesh" "reference flat" "(return)" "reference gouraud" "(return)" "reference phong"
  "end, print")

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
  local marks=(
    "$(addr '8scene_2d$')" "$(after_bl 8scene_2d | head -1)" "$(addr '8scene_3d$')"
    "$(addr '7scene3d11banded_hash$')" $(after_bl 7scene3d11banded_hash)
    "$(addr "$reference\$")" $(after_bl "$reference")
  )
  local args="out=$tmp/phases,syms=$tmp/syms"
  for m in "${marks[@]}"; do args+=",mark=$m"; done
  timeout 60 qemu-system-arm -machine "$machine" -nographic -semihosting-config enable=on,target=native \
    -kernel "$elf" -plugin "$tmp/phase.so,$args" -d plugin </dev/null >"$tmp/stdout" 2>&1
  timeout 60 qemu-system-arm -machine "$machine" -nographic -semihosting-config enable=on,target=native \
    -kernel "$elf" -plugin "$tmp/icount.so,out=$tmp/exact" -d plugin </dev/null >/dev/null 2>&1
  echo "== $t on QEMU $machine ($(grep -o 'checksum=[0-9a-f]*' "$tmp/stdout"))"
  echo "exact count: $(sed -n 's/^insns: \([0-9]*\) .*/\1/p' "$tmp/exact")"
  awk -v names="$tmp/names" -v labels="$(IFS=';'; echo "${phases[*]}")" '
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
      for (p = 0; p <= maxp; p++) printf "  phase %d %-18s %12.0f\n", p, P[p + 1], T[p]
      for (p = 0; p <= maxp; p++) {
        if (P[p + 1] !~ /^(reference )?(flat|gouraud|phong)$/) continue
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
