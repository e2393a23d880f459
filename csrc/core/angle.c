/* The angle helper of the whole library (core_internal.h). */
#include <math.h>

#include "core_internal.h"

/* Unchecked wrap to (-pi, pi]. fmod is exact, so w is a - k 2pi without rounding and lies in
 * (-2pi, 2pi); one shift then lands in (-pi, pi]. Both shifts subtract numbers within a
 * factor two of each other, which is exact too (Sterbenz), so the bounds hold in floating
 * point. */
auvmpc_real auvmpc_wrap_pi(auvmpc_real a)
{
    const auvmpc_real two_pi = AUVMPC_R(2.0) * AUVMPC_PI;
    auvmpc_real w = AUVMPC_FMOD(a, two_pi);
    if (w > AUVMPC_PI) {
        w -= two_pi;
    } else if (w <= -AUVMPC_PI) {
        w += two_pi;
    }
    return w;
}
