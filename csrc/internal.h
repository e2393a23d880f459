/* Private helpers shared by every module of the library (not installed, not part of the API).
 * Module-private headers (cgmres_internal.h, schedule_internal.h) include this one. */
#ifndef AUVMPC_INTERNAL_H
#define AUVMPC_INTERNAL_H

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

/* An angle wrapped to (-pi, pi] with one exact fmod, for any finite angle (guidance.c: one copy
 * for the guidance, the navigation filter and the autopilot). */
auvmpc_real auvmpc_wrap_pi(auvmpc_real angle);

/* count + 1, held at UINT_MAX: a counter of a long mission never wraps to zero. */
static inline unsigned int auvmpc_saturating_increment(unsigned int count)
{
    return count < UINT_MAX ? count + 1u : count;
}

#endif /* AUVMPC_INTERNAL_H */
