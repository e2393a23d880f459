/* Unchecked cores of the guidance functions the autopilot calls on every step (guidance.c).
 * Not installed, not part of the API. The public functions are their argument checks followed
 * by these cores; the autopilot calls the cores directly, its own checks (at init on the
 * settings and the mission, once per step on the measurement) guaranteeing what the public
 * checks would verify again. Each core still checks what depends on the measurement's values
 * beyond finiteness (the domain of speeds and positions), with the public function's status. */
#ifndef AUVMPC_GUIDANCE_INTERNAL_H
#define AUVMPC_GUIDANCE_INTERNAL_H

#include "auvmpc/guidance.h"

#include "../core/core_internal.h"

/* 1 if the speeds and the position of the finite state @p x are within the domain of the
 * guidance (the cores' own check, for a caller that checks its measurement once). */
int auvmpc_guidance_state_in_domain(const auvmpc_real x[AUVMPC_NX]);

/* auvmpc_guidance_compute past its argument checks. The caller guarantees: @p settings valid
 * (auvmpc_guidance_settings_validate), @p from and @p to a leg of a validated mission (finite,
 * in range, apart), @p x finite, @p ref non-NULL. Returns OUT_OF_DOMAIN (nothing written) for
 * a speed or position beyond the limits, as the public function. */
auvmpc_status auvmpc_guidance_compute_core(const auvmpc_guidance_settings *settings,
                                           const auvmpc_guidance_waypoint *from,
                                           const auvmpc_guidance_waypoint *to,
                                           const auvmpc_real x[AUVMPC_NX],
                                           auvmpc_guidance_ref *ref);

/* auvmpc_guidance_manager_step past its argument checks. The caller guarantees: @p manager
 * initialised (auvmpc_guidance_manager_init), @p settings valid, @p t and @p x finite, @p out
 * non-NULL. Returns OUT_OF_DOMAIN (nothing changed) for a speed or position beyond the limits,
 * as the public function. */
auvmpc_status auvmpc_guidance_manager_step_core(auvmpc_guidance_manager *manager,
                                                const auvmpc_guidance_settings *settings,
                                                auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                                auvmpc_guidance_output *out);

/* The geometry of the leg @p from -> @p to at (x, y), unchecked: the leg of a validated
 * mission and a position in range (auvmpc_guidance_leg_geometry validates them). */
void auvmpc_guidance_leg_core(const auvmpc_guidance_waypoint *from,
                              const auvmpc_guidance_waypoint *to, auvmpc_real x, auvmpc_real y,
                              auvmpc_guidance_leg *leg);

/* Beyond this |e| / (f Delta) the lookahead is f Delta: exp(-81) is below every real type's
 * resolution, and the square of a larger ratio could overflow float. */
#define AUVMPC_GUIDANCE_LOOKAHEAD_FAR_EDGE AUVMPC_R(9.0)

/* The LOS lookahead at the cross-track error @p cross (guidance.h): Delta on the path, falling
 * to f Delta beyond |e| = f Delta; @p lookahead > 0, @p far_ratio in (0, 1]. f = 1 returns
 * Delta itself (the paper's law, with no exp to evaluate). */
static inline auvmpc_real auvmpc_guidance_lookahead_at(auvmpc_real cross, auvmpc_real lookahead,
                                                       auvmpc_real far_ratio)
{
    auvmpc_real far, q;
    if (!(far_ratio < AUVMPC_R(1.0))) {
        return lookahead;
    }
    far = far_ratio * lookahead;
    if (!(far > AUVMPC_R(0.0))) {
        /* f Delta underflowed (a subnormal Delta): 0 / 0 would make the course NaN, and no
         * lookahead but Delta itself is positive at this scale */
        return lookahead;
    }
    q = AUVMPC_FABS(cross) / far;
    if (q >= AUVMPC_GUIDANCE_LOOKAHEAD_FAR_EDGE) {
        return far;
    }
    return far + (lookahead - far) * AUVMPC_EXP(-q * q);
}

/* The two guidance laws' course over ground on a leg (inline: the scheduler's turn allowance
 * counts the turn to the same course the guidance will ask for). LOS: chi_p + atan(-e /
 * Delta(e)), @p lookahead > 0, @p far_ratio in (0, 1]. */
static inline auvmpc_real auvmpc_guidance_los_course(const auvmpc_guidance_leg *leg,
                                                     auvmpc_real lookahead,
                                                     auvmpc_real far_ratio)
{
    const auvmpc_real delta = auvmpc_guidance_lookahead_at(leg->cross, lookahead, far_ratio);
    return leg->course + AUVMPC_ATAN(-leg->cross / delta);
}

/* Pure pursuit: the bearing of @p to from (x, y); on top of the waypoint the bearing is
 * undefined, so the leg course. */
static inline auvmpc_real auvmpc_guidance_pursuit_course(const auvmpc_guidance_leg *leg,
                                                         const auvmpc_guidance_waypoint *to,
                                                         auvmpc_real x, auvmpc_real y)
{
    if (leg->distance <= AUVMPC_EPS * leg->length) {
        return leg->course;
    }
    return AUVMPC_ATAN2(to->y - y, to->x - x);
}

#endif /* AUVMPC_GUIDANCE_INTERNAL_H */
