/* fixel's phase counter: a QEMU 7.2 TCG plugin (API v1) that counts the
   executed guest instructions per function and per phase of a run, for
   scripts/qemu-icount-3d.sh.

   Arguments: syms=FILE lists "lo hi" ranges in hexadecimal (one per line,
   sorted, the line number is the function's index); each mark=ADDR starts a
   new phase whenever the instruction at ADDR executes. Writes "phase index
   instructions entries" lines to out=, and with plo=ADDR,phi=ADDR "pc phase
   address count" for each instruction in [plo, phi). Counts are per
   translation block, as the block executes as a whole ("tb-granular" in
   icount.c's summary, which this plugin's total equals).

   For scripts/budget.sh, two more (both optional, neither changes the lines
   above when absent):
   - pause=ADDR and resume=ADDR (repeated): a pause address executed (a
     function's entry) pauses the count, a resume address (the return
     address of a call to it from outside the paused functions) resumes it;
     while paused the instructions go to "paused PHASE instructions" lines,
     not to the phase's functions (a frame's hash, with whatever it calls,
     kept out of the frame's count). "depth D" is the final state (1:
     paused) and "pauses P" the times a pause began.
   - stlo=ADDR,sthi=ADDR: the lowest address in [stlo, sthi) that any
     store instruction wrote, as "stack LOWEST" (sthi when none did): the
     stack's high-water mark is sthi - LOWEST. Stores by the core itself
     (exception entry stacking) are not instructions and are not seen;
     and "stackphase PHASE LOWEST" for each phase that stored there, and
     "stackpc ADDR", the instruction that stored at LOWEST.

   Build: gcc -O2 -shared -fPIC -fvisibility=hidden -o phase.so phase.c
   The declarations of QEMU's plugin API are written out below, as QEMU 7.2
   defines them (its <qemu-plugin.h> is not packaged everywhere). */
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
typedef uint32_t qemu_plugin_meminfo_t;
enum qemu_plugin_mem_rw { QEMU_PLUGIN_MEM_R = 1, QEMU_PLUGIN_MEM_W, QEMU_PLUGIN_MEM_RW };
typedef void (*vcpu_mem_cb)(unsigned int, qemu_plugin_meminfo_t, uint64_t, void *);
void qemu_plugin_register_vcpu_mem_cb(struct qemu_plugin_insn *, vcpu_mem_cb, enum qemu_plugin_cb_flags,
                                      enum qemu_plugin_mem_rw, void *);
__attribute__((visibility("default"))) int qemu_plugin_version = 1;

#define MAXP 64
#define MAXS 8192
#define MAXM 64
static uint64_t slo[MAXS], shi[MAXS]; static int ns;
static uint64_t marks[MAXM]; static int nm;
static uint64_t pauses[MAXM], resumes[MAXM]; static int npause, nresume;
static uint64_t paused[MAXP], pauses_begun; static long depth;
static uint64_t stlo = 1, sthi = 0, stmin = UINT64_MAX, stph[MAXP], stpc;
static uint64_t counts[MAXP][MAXS + 1], calls[MAXP][MAXS + 1];
static int phase;
static uint64_t plo = 1, phi = 0; static uint64_t *pcc;  /* per-halfword counts in [plo, phi) per phase */
static FILE *out_file;
struct tbi { uint32_t n; uint32_t *off; uint8_t *pr; uint16_t sym[]; };  /* sym | 0x8000 at a marker, | 0x4000 at a function entry; pr: 1 pause, 2 resume */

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
        if (t->pr[i] == 1) { pauses_begun += !depth; depth = 1; }
        else if (t->pr[i] == 2) depth = 0;
        if (depth > 0) { paused[phase]++; continue; }
        counts[phase][s & 0x3fff]++;
        if (s & 0x4000) calls[phase][s & 0x3fff]++;
        if (t->off[i] != UINT32_MAX) pcc[(uint64_t)phase * ((phi - plo) / 2) + t->off[i]]++;
    }
}
static void store(unsigned int vcpu, qemu_plugin_meminfo_t info, uint64_t vaddr, void *p) {
    if (vaddr >= stlo && vaddr < sthi) {
        if (vaddr < stmin) { stmin = vaddr; stpc = (uint64_t)(uintptr_t)p; }
        if (!stph[phase] || vaddr < stph[phase]) stph[phase] = vaddr;
    }
}
static void trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb) {
    size_t n = qemu_plugin_tb_n_insns(tb);
    struct tbi *t = malloc(sizeof *t + n * sizeof(uint16_t));
    t->n = n;
    t->off = malloc(n * sizeof(uint32_t));
    t->pr = calloc(n ? n : 1, 1);
    for (size_t i = 0; i < n; i++) {
        uint64_t pc = qemu_plugin_insn_vaddr(qemu_plugin_tb_get_insn(tb, i));
        uint16_t s = lookup(pc);
        if (s < ns && slo[s] == pc) s |= 0x4000;
        for (int k = 0; k < nm; k++) if (marks[k] == pc) s |= 0x8000;
        t->sym[i] = s;
        for (int k = 0; k < npause; k++) if (pauses[k] == pc) t->pr[i] = 1;
        for (int k = 0; k < nresume; k++) if (resumes[k] == pc) t->pr[i] = 2;
        if (sthi > stlo)
            qemu_plugin_register_vcpu_mem_cb(qemu_plugin_tb_get_insn(tb, i), store, QEMU_PLUGIN_CB_NO_REGS,
                                             QEMU_PLUGIN_MEM_W, (void *)(uintptr_t)pc);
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
    for (int ph = 0; ph <= phase; ph++)
        if (paused[ph]) fprintf(out_file, "paused %d %llu\n", ph, (unsigned long long)paused[ph]);
    if (npause || nresume) fprintf(out_file, "depth %ld\npauses %llu\n", depth, (unsigned long long)pauses_begun);
    if (sthi > stlo) fprintf(out_file, "stack %llu\n", (unsigned long long)(stmin < sthi ? stmin : sthi));
    if (sthi > stlo && stpc) fprintf(out_file, "stackpc %llx\n", (unsigned long long)stpc);
    for (int ph = 0; sthi > stlo && ph <= phase; ph++)
        if (stph[ph]) fprintf(out_file, "stackphase %d %llu\n", ph, (unsigned long long)stph[ph]);
    fclose(out_file);
}
__attribute__((visibility("default")))
int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv) {
    for (int i = 0; i < argc; i++)
        if (strncmp(argv[i], "out=", 4) == 0) out_file = fopen(argv[i] + 4, "w");
        else if (strncmp(argv[i], "mark=", 5) == 0 && nm < MAXM) marks[nm++] = strtoull(argv[i] + 5, NULL, 0);
        else if (strncmp(argv[i], "pause=", 6) == 0 && npause < MAXM) pauses[npause++] = strtoull(argv[i] + 6, NULL, 0);
        else if (strncmp(argv[i], "resume=", 7) == 0 && nresume < MAXM) resumes[nresume++] = strtoull(argv[i] + 7, NULL, 0);
        else if (strncmp(argv[i], "stlo=", 5) == 0) stlo = strtoull(argv[i] + 5, NULL, 0);
        else if (strncmp(argv[i], "sthi=", 5) == 0) sthi = strtoull(argv[i] + 5, NULL, 0);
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
