/*
 * fixel's instruction counter: a TCG plugin for QEMU 7.2 (plugin API 1).
 *
 * Counts the guest instructions a run executes, exactly: every instruction
 * gets an inline increment when its translation block is translated, so an
 * instruction counts once each time it executes, also when an exception
 * leaves its block early. Optionally counts, apart, the instructions whose
 * address lies in one range [lo, hi).
 *
 * Arguments (after the plugin's path, comma-separated):
 *   out=FILE   also write the summary line to FILE
 *   lo=ADDR    first address of the range (decimal, or 0x... hexadecimal)
 *   hi=ADDR    the address just past the range
 *
 * Summary line, at exit, to QEMU's log (`-d plugin`) and to out=:
 *   insns: TOTAL (tb-granular: BLOCKWISE, tbs: BLOCKS, in-range: RANGE)
 * where BLOCKWISE adds each executed block's full length (it differs from
 * TOTAL only by blocks left early) and BLOCKS counts executed blocks.
 *
 * Build: gcc -O2 -shared -fPIC -fvisibility=hidden -o libicount.so icount.c
 * Use:   qemu-system-arm ... -plugin libicount.so,out=insns.txt -d plugin
 *
 * QEMU's <qemu-plugin.h> is not packaged by every distribution, so the few
 * declarations this file needs are stated below, as QEMU 7.2 defines them.
 */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- QEMU 7.2 plugin API, the part used here ---- */
typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t; /* only passed through */
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 = 0 };

extern size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
extern struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb,
                                                        size_t idx);
extern uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
extern void qemu_plugin_register_vcpu_tb_trans_cb(
    qemu_plugin_id_t id, void (*cb)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb));
extern void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb *tb,
                                                     enum qemu_plugin_op op, void *ptr,
                                                     uint64_t imm);
extern void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn,
                                                       enum qemu_plugin_op op, void *ptr,
                                                       uint64_t imm);
extern void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id,
                                           void (*cb)(qemu_plugin_id_t id, void *userdata),
                                           void *userdata);
extern void qemu_plugin_outs(const char *string);

#define EXPORT __attribute__((visibility("default")))
EXPORT int qemu_plugin_version = 1;

/* ---- counters ---- */
struct counters {
    uint64_t insns;    /* executed instructions */
    uint64_t in_range; /* of those, in [lo, hi) */
    uint64_t blockwise; /* instructions of every executed block, whole */
    uint64_t blocks;   /* executed blocks */
};

static struct counters count;
static uint64_t range_lo, range_hi; /* empty unless both are given */
static char *out_path;

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    size_t len = qemu_plugin_tb_n_insns(tb);
    (void)id;
    qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &count.blocks, 1);
    qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &count.blockwise,
                                             len);
    for (size_t k = 0; k < len; k++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, k);
        uint64_t at = qemu_plugin_insn_vaddr(insn);
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                   &count.insns, 1);
        if (at >= range_lo && at < range_hi)
            qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                       &count.in_range, 1);
    }
}

static void on_quit(qemu_plugin_id_t id, void *userdata)
{
    char line[192];
    (void)id;
    (void)userdata;
    snprintf(line, sizeof line,
             "insns: %" PRIu64 " (tb-granular: %" PRIu64 ", tbs: %" PRIu64 ", in-range: %" PRIu64
             ")\n",
             count.insns, count.blockwise, count.blocks, count.in_range);
    qemu_plugin_outs(line);
    if (out_path) {
        FILE *f = fopen(out_path, "w");
        if (f) {
            fputs(line, f);
            fclose(f);
        }
    }
}

/* The value of `name=VALUE` in `arg`, or NULL when `arg` is another argument. */
static const char *value_of(const char *arg, const char *name)
{
    size_t n = strlen(name);
    return strncmp(arg, name, n) == 0 && arg[n] == '=' ? arg + n + 1 : NULL;
}

static int parse_address(const char *text, uint64_t *address)
{
    char *end;
    *address = strtoull(text, &end, 0);
    return *text != '\0' && *end == '\0';
}

EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc,
                               char **argv)
{
    uint64_t lo = 0, hi = 0;
    int have_lo = 0, have_hi = 0;
    (void)info;
    for (int k = 0; k < argc; k++) {
        const char *v;
        if ((v = value_of(argv[k], "out"))) {
            out_path = strdup(v);
        } else if ((v = value_of(argv[k], "lo"))) {
            have_lo = parse_address(v, &lo);
            if (!have_lo)
                goto bad;
        } else if ((v = value_of(argv[k], "hi"))) {
            have_hi = parse_address(v, &hi);
            if (!have_hi)
                goto bad;
        } else {
            goto bad;
        }
        continue;
    bad:
        fprintf(stderr, "icount: bad argument '%s' (out=FILE, lo=ADDR, hi=ADDR)\n", argv[k]);
        return -1;
    }
    if (have_lo != have_hi) {
        fprintf(stderr, "icount: lo= and hi= go together\n");
        return -1;
    }
    if (have_lo) {
        range_lo = lo;
        range_hi = hi;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
    qemu_plugin_register_atexit_cb(id, on_quit, NULL);
    return 0;
}
