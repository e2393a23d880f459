/* What the per-entry-point harnesses (fuzz/fuzz_<harness>.c, docs/ROBUSTNESS.md "Fuzzing per
 * entry point") share: the byte reader that turns an input into valid-looking values, the
 * checks, and the library's fixture values (tests/c/fixture.c) they perturb.
 *
 * Decoding rule: byte 0 always means "the fixture's value", so a short input is a nominal call
 * and the fuzzer reaches the deep states from there by small steps. Most other bytes scale the
 * fixture value within its documented range; a minority picks an edge case (zero, non-finite,
 * AUVMPC_BIG, subnormal, a documented limit or just past it).
 *
 * Arguments are read one per statement (never two reads in one expression), so that the
 * bytes map to the same calls under any compiler. */
#ifndef AUVMPC_FUZZ_DECODE_H
#define AUVMPC_FUZZ_DECODE_H

#include <math.h> /* AUVMPC_ISFINITE and the edge values */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "auvmpc/auvmpc.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* ---- checks: a failed one prints where and aborts (a libFuzzer crash) ------------------- */

void fz_fail(const char *file, int line, const char *what);

#define FZ_CHECK(cond)                                                                  \
    do {                                                                                \
        if (!(cond)) {                                                                  \
            fz_fail(__FILE__, __LINE__, #cond);                                         \
        }                                                                               \
    } while (0)

/* The same bytes as a copy taken before the call (the "untouched on error" contract). */
#define FZ_SAME(a, b) (memcmp(&(a), &(b), sizeof(a)) == 0)

#define FZ_ST(name) (1u << (unsigned)AUVMPC_STATUS_##name)
/* The argument errors every checked call may return. */
#define FZ_REJECTS                                                                      \
    (FZ_ST(INVALID_ARGUMENT) | FZ_ST(NON_FINITE) | FZ_ST(OUT_OF_DOMAIN) |                \
     FZ_ST(NOT_INITIALIZED))

/* Fails unless @p status is a known status and one of @p allowed (FZ_ST bits). */
void fz_expect(const char *file, int line, auvmpc_status status, unsigned allowed);
#define FZ_EXPECT(status, allowed) fz_expect(__FILE__, __LINE__, (status), (allowed))

/* A call must always succeed (setting up the harness's own objects). */
#define FZ_MUST(status) fz_expect(__FILE__, __LINE__, (status), FZ_ST(OK))

int fz_is_rejection(auvmpc_status s);
/* Finite as the library means it (config.h: |v| < AUVMPC_BIG), so the checks agree with the
 * library's own test of its outputs. */
int fz_finite(auvmpc_real v);
int fz_all_finite(const auvmpc_real *v, int n);
/* An angle the library wraps: (-pi, pi]. */
int fz_wrapped(auvmpc_real a);
int fz_is_flag(int v);
int fz_in_bounds(const auvmpc_model_params *p, const auvmpc_real in[AUVMPC_NU]);
/* The detail of a validate call: OK names nothing, a refusal a known field and rule. */
void fz_check_detail(auvmpc_status s, const auvmpc_status_detail *d);

/* ---- the byte reader -------------------------------------------------------------------- */

typedef struct fz_reader {
    const uint8_t *data;
    size_t size;
    size_t pos;
} fz_reader;

void fz_begin(fz_reader *r, const uint8_t *data, size_t size);
/* Next byte; 0 once the input is exhausted. */
unsigned fz_byte(fz_reader *r);
int fz_left(const fz_reader *r);
/* Always in [0, n): a choice among n alternatives (n >= 1). */
int fz_pick(fz_reader *r, int n);
/* Mostly in [lo, hi]; sometimes lo - 1, hi + 1, -1, INT_MIN or INT_MAX (refusals). */
int fz_int(fz_reader *r, int lo, int hi);
/* A real near @p typical (byte 0: exactly it; most bytes: typical times 0.25..1.75), else an
 * edge case: 0, -0, +-1, NaN, +-inf, +-AUVMPC_BIG, subnormal, epsilon, -typical, typical
 * times 1e+-3 or 1e+-6, raw bits, a small integer. */
auvmpc_real fz_real(fz_reader *r, auvmpc_real typical);
/* Mostly in [lo, hi] (16-bit uniform grid, both ends included); sometimes fz_real(lo or hi). */
auvmpc_real fz_range(fz_reader *r, auvmpc_real lo, auvmpc_real hi);
/* Each component by fz_real around @p around. */
void fz_state(fz_reader *r, const auvmpc_real around[AUVMPC_NX], auvmpc_real x[AUVMPC_NX]);
/* Inputs inside the model's bounds (mostly), at a bound, or (rarely) anything fz_real gives. */
void fz_inputs(fz_reader *r, const auvmpc_model_params *p, auvmpc_real in[AUVMPC_NU]);

/* ---- the fixture (tests/c/fixture.c): the shipped vehicle and missions ------------------ */

/* The C-AUV#4 surrogate, initialised (zeroed first, so two fixtures are byte for byte
 * equal). */
void fz_model(auvmpc_model *model);
/* Table 2's initial state. */
void fz_initial_state(auvmpc_real x[AUVMPC_NX]);
/* The largest mission the harnesses build (a count just past the limit is refused). */
#define FZ_MISSION_MAX (AUVMPC_WAYPOINTS_MAX + 2)
/* Table 2's waypoints (count returned). */
int fz_table2(auvmpc_guidance_waypoint w[FZ_MISSION_MAX]);
/* A mission of legs of about 100 m flown at 1.7 m/s, its count from the input (mostly 2..6,
 * sometimes 0..WAYPOINTS_MAX + 1), then up to 3 waypoints perturbed. Returns the count. */
int fz_mission(fz_reader *r, auvmpc_guidance_waypoint w[FZ_MISSION_MAX]);
/* The preset's settings for the law with Table 2's acceptance radius. */
void fz_autopilot_settings(auvmpc_preset preset, auvmpc_guidance_law law,
                           auvmpc_autopilot_settings *s);
/* One field of cgmres settings changed (index from the input). */
void fz_mutate_solver(fz_reader *r, auvmpc_cgmres_settings *s);
/* One field of schedule settings changed. */
void fz_mutate_schedule(fz_reader *r, auvmpc_schedule_settings *s);
/* One field of navigation settings changed. */
void fz_mutate_navigation(fz_reader *r, auvmpc_navigation_settings *s);

#endif
