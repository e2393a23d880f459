/* QEMU TCG plugin: guest instructions executed between two marker functions.
 *
 *   qemu-system-arm ... -plugin ./libauvmpc_qemu_insn.so,begin=0x...,end=0x...,out=counts.txt
 *
 * Every executed guest instruction adds one to a counter (an inline add, no callback); the
 * first instruction of the function at `begin` snapshots the counter, the first instruction of
 * the function at `end` writes the difference: one line "<n> <instructions>" per bracketed
 * region to `out` (or to QEMU's log with qemu_plugin_outs when no `out` is given). The counts
 * are those of the code between the two calls, the markers' own few instructions included, and
 * are deterministic: one vCPU, no interrupts, no timing. Addresses as printed by nm; the Thumb
 * bit is ignored. With profile=FILE it also counts executions per instruction address over the
 * whole run (embedded/m4_profile.py sums them by function).
 *
 * Debian ships no QEMU plugin header, so the few declarations used here are written out
 * below as include/qemu/qemu-plugin.h declares them for plugin API version 1, the version
 * qemu-system-arm 7.2 (Debian 12) implements (checked against the symbols it exports). Later
 * API versions replaced the inline call by *_per_vcpu variants: a newer QEMU needs these
 * declarations updated. Built as a host shared object; no glib needed. */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the plugin API, version 1 ------------------------------------------------------------ */
#define QEMU_PLUGIN_EXPORT __attribute__((visibility("default")))
typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t {
    const char *target_name;
    struct {
        int min;
        int cur;
    } version;
    bool system_emulation;
    union {
        struct {
            int smp_vcpus;
            int max_vcpus;
        } system;
    } u;
} qemu_info_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void *userdata);
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *insn,
                                            qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void *userdata);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn,
                                                enum qemu_plugin_op op, void *ptr, uint64_t imm);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb, size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void *userdata);
void qemu_plugin_outs(const char *string);

QEMU_PLUGIN_EXPORT extern int qemu_plugin_version;
QEMU_PLUGIN_EXPORT int qemu_plugin_version = 1;
QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                           int argc, char **argv);

/* ---- the counter -------------------------------------------------------------------------- */
static uint64_t executed;     /* every guest instruction so far (inline add) */
static uint64_t begin_count;  /* `executed` at the latest begin marker */
static uint64_t begin_addr, end_addr;
static uint64_t regions, open_regions;
static FILE *out;
/* profile=FILE: executions per instruction address in the image's first PROFILE_SPAN bytes
 * (flash), the whole run, written as "<address> <count>" lines at exit for
 * embedded/m4_profile.py to sum by function. Halfword granularity (Thumb). */
#define PROFILE_SPAN (1u << 20)
static uint64_t *profile;
static FILE *profile_out;

static void emit(const char *text)
{
    if (out != NULL) {
        fputs(text, out);
    } else {
        qemu_plugin_outs(text);
    }
}

static void on_begin(unsigned int vcpu, void *userdata)
{
    (void)vcpu;
    (void)userdata;
    begin_count = executed;
    open_regions = 1;
}

static void on_end(unsigned int vcpu, void *userdata)
{
    char text[64];
    (void)vcpu;
    (void)userdata;
    if (!open_regions) {
        return;
    }
    snprintf(text, sizeof text, "%" PRIu64 " %" PRIu64 "\n", regions, executed - begin_count);
    emit(text);
    ++regions;
    open_regions = 0;
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    const size_t n = qemu_plugin_tb_n_insns(tb);
    size_t i;
    (void)id;
    for (i = 0; i < n; ++i) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        const uint64_t at = qemu_plugin_insn_vaddr(insn);
        /* A region: from the begin marker's first instruction to the end marker's (the
         * order of the callback and the inline add on one instruction only shifts every
         * count by the same one). */
        if (at == begin_addr) {
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_begin, QEMU_PLUGIN_CB_NO_REGS, NULL);
        } else if (at == end_addr) {
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
        }
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &executed, 1);
        if (profile != NULL && at < PROFILE_SPAN) {
            qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                       &profile[at / 2], 1);
        }
    }
}

static void on_atexit(qemu_plugin_id_t id, void *userdata)
{
    char text[96];
    (void)id;
    (void)userdata;
    snprintf(text, sizeof text, "# regions %" PRIu64 " instructions %" PRIu64 "\n", regions,
             executed);
    emit(text);
    if (out != NULL) {
        fclose(out);
        out = NULL;
    }
    if (profile_out != NULL) {
        uint64_t a;
        for (a = 0; a < PROFILE_SPAN / 2; ++a) {
            if (profile[a] != 0) {
                fprintf(profile_out, "%" PRIx64 " %" PRIu64 "\n", a * 2, profile[a]);
            }
        }
        fclose(profile_out);
        profile_out = NULL;
    }
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                           int argc, char **argv)
{
    int i;
    (void)info;
    for (i = 0; i < argc; ++i) {
        if (strncmp(argv[i], "begin=", 6) == 0) {
            begin_addr = strtoull(argv[i] + 6, NULL, 0) & ~(uint64_t)1;
        } else if (strncmp(argv[i], "end=", 4) == 0) {
            end_addr = strtoull(argv[i] + 4, NULL, 0) & ~(uint64_t)1;
        } else if (strncmp(argv[i], "out=", 4) == 0) {
            out = fopen(argv[i] + 4, "w");
            if (out == NULL) {
                fprintf(stderr, "qemu_insn_plugin: cannot write %s\n", argv[i] + 4);
                return -1;
            }
        } else if (strncmp(argv[i], "profile=", 8) == 0) {
            profile_out = fopen(argv[i] + 8, "w");
            profile = calloc(PROFILE_SPAN / 2, sizeof *profile);
            if (profile_out == NULL || profile == NULL) {
                fprintf(stderr, "qemu_insn_plugin: cannot profile to %s\n", argv[i] + 8);
                return -1;
            }
        } else {
            fprintf(stderr, "qemu_insn_plugin: unknown argument %s\n", argv[i]);
            return -1;
        }
    }
    if (begin_addr == 0 || end_addr == 0 || begin_addr == end_addr) {
        fprintf(stderr, "qemu_insn_plugin: give begin=0x... and end=0x... (distinct)\n");
        return -1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
    qemu_plugin_register_atexit_cb(id, on_atexit, NULL);
    return 0;
}
