/* The core module's private header, the one every other module's private header includes (not
 * installed, not part of the API): the math helpers, the checks of the validate functions and
 * the refusal record, each defined once in core/. */
#ifndef AUVMPC_CORE_INTERNAL_H
#define AUVMPC_CORE_INTERNAL_H

#include <limits.h>
#include <math.h> /* the default math hooks of config.h, AUVMPC_FABS in AUVMPC_ISFINITE */
#include <stddef.h>

#include "auvmpc/config.h"
#include "auvmpc/status.h"

/* Keeps a function out of line where inlining would stack its locals on a deeper call (the
 * frame of a caller is live during all of its calls): a hint for the stack budget of one
 * step, with no effect on the results. */
#if defined(__GNUC__)
#define AUVMPC_NOINLINE __attribute__((noinline))
#else
#define AUVMPC_NOINLINE
#endif

/* Inlines a function into each caller where a call would put one more frame on the step's
 * deepest chain (same results; a copy per caller). */
#if defined(__GNUC__)
#define AUVMPC_INLINE_ALWAYS inline __attribute__((always_inline))
#else
#define AUVMPC_INLINE_ALWAYS inline
#endif

/* ---- presets ---------------------------------------------------------------------------
 * Each module's *_settings_default() reads the values its presets set differently from one
 * table of rows AUVMPC_BY_PRESET(paper, default), the two presets side by side (each value's
 * reason and measurement: docs/PRESETS.md). A row is an array indexed by auvmpc_preset. */
#define AUVMPC_PRESET_COUNT 2
#define AUVMPC_BY_PRESET(paper, deflt) \
    {[AUVMPC_PRESET_PAPER] = (paper), [AUVMPC_PRESET_DEFAULT] = (deflt)}

/* 1 if every one of the @p count values passes AUVMPC_ISFINITE (status_check.c: one copy for the
 * whole library, as every module checks its input vectors). */
int auvmpc_all_finite(const auvmpc_real *values, int count);

static inline auvmpc_real auvmpc_clamp(auvmpc_real value, auvmpc_real lo, auvmpc_real hi)
{
    return value < lo ? lo : (value > hi ? hi : value);
}

/* Records the first refused field of a validation in @p detail (may be NULL) and returns
 * @p status, so that a validate function reads `return auvmpc_refuse(...)` (status_check.c). */
auvmpc_status auvmpc_refuse(auvmpc_status_detail *detail, auvmpc_status status, int field,
                            int rule, int index, auvmpc_real low, auvmpc_real high);

/* Marks a validation as passed (status_check.c). */
auvmpc_status auvmpc_accept(auvmpc_status_detail *detail);

/* An angle wrapped to (-pi, pi] with one exact fmod, for any finite angle (angle.c: one copy
 * for the guidance, the navigation filter and the autopilot). */
auvmpc_real auvmpc_wrap_pi(auvmpc_real angle);

/* An angle wrapped to [-pi, pi] as atan2(sin a, cos a): the form of the NMPC's heading error
 * (Eq. 8). It rounds differently from auvmpc_wrap_pi (by an ulp), so the solver keeps it: its
 * results are pinned bit for bit by the goldens and the M4 comparison. */
static inline auvmpc_real auvmpc_wrap_pi_smooth(auvmpc_real a)
{
    return AUVMPC_ATAN2(AUVMPC_SIN(a), AUVMPC_COS(a));
}

/* count + 1, held at UINT_MAX: a counter of a long mission never wraps to zero. */
static inline unsigned int auvmpc_saturating_increment(unsigned int count)
{
    return count < UINT_MAX ? count + 1u : count;
}

/* ---- field checks -------------------------------------------------------------------------
 * The checks of the validate functions, defined once in status_check.c: out of line, each check costs a call where it is used instead of a copy of its
 * comparisons (the validate functions are most of a firmware image's start-up code).
 * Each checks one value against one rule and, when it fails, records the field in the detail
 * (auvmpc_refuse) and returns the status the caller reports; on success the detail is left
 * alone. A validate
 * function calls them field by field in declaration order and ends with auvmpc_accept(). */

/* A real field: NON_FINITE unless finite, then OUT_OF_DOMAIN unless it obeys @p rule
 * (AUVMPC_RULE_FINITE: no further rule; POSITIVE, NON_NEGATIVE, NON_POSITIVE; CLOSED_RANGE
 * [low, high]; OPEN_RANGE (low, high); LEFT_OPEN_RANGE (low, high]). */
auvmpc_status auvmpc_check_real(auvmpc_status_detail *detail, int field, int index,
                                auvmpc_real value, int rule, auvmpc_real low,
                                auvmpc_real high);

/* An integer field in [low, high]; @p status is what the caller reports when it is not. */
auvmpc_status auvmpc_check_count(auvmpc_status_detail *detail, auvmpc_status status,
                                 int field, int value, int low, int high);

/* A 0/1 flag: INVALID_ARGUMENT otherwise. */
auvmpc_status auvmpc_check_flag(auvmpc_status_detail *detail, int field, int value);

/* An enumerated field (an int holding one of @p count named constants 0..count-1):
 * INVALID_ARGUMENT otherwise. */
auvmpc_status auvmpc_check_known(auvmpc_status_detail *detail, int field, int value,
                                 int count);

/* ---- table-driven checks ------------------------------------------------------------------
 * A run of fields of one struct, each checked by one of the helpers above, as a const table
 * walked by auvmpc_check_fields: one loop and a few bytes per field instead of a call with its
 * arguments per field. Same statuses and detail as the helper calls it replaces. */

/* kind of an entry: a real rule without a range (AUVMPC_RULE_FINITE, POSITIVE, NON_NEGATIVE,
 * NON_POSITIVE: auvmpc_check_real, index -1; with low > 1, an array of low reals checked in
 * order, each with its index), or one of these for an int field. */
#define AUVMPC_CHECK_COUNT_OUT_OF_DOMAIN 0xf0u /* auvmpc_check_count [low, high], OUT_OF_DOMAIN */
#define AUVMPC_CHECK_COUNT_INVALID 0xf1u       /* auvmpc_check_count [low, high], INVALID_ARG. */
#define AUVMPC_CHECK_FLAG 0xf2u                /* auvmpc_check_flag */
#define AUVMPC_CHECK_KNOWN 0xf3u               /* auvmpc_check_known, high = the count */

typedef struct auvmpc_field_check {
    unsigned short offset; /* offsetof the field in the struct */
    unsigned char field;   /* AUVMPC_FIELD_* */
    unsigned char kind;    /* see above */
    short low, high;       /* an int field's range */
} auvmpc_field_check;

/* The entry count of a table. */
#define AUVMPC_CHECKS(table) ((int)(sizeof(table) / sizeof((table)[0])))

/* The checks of @p count entries on @p object in table order; the first refusal is returned
 * (and recorded in @p detail), OK if none. */
auvmpc_status auvmpc_check_fields(auvmpc_status_detail *detail, const void *object,
                                  const auvmpc_field_check *checks, int count);

#endif /* AUVMPC_CORE_INTERNAL_H */
