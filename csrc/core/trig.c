/* The library's own sine and cosine (config.h, AUVMPC_BOUNDED_TRIG): a few dozen bytes of stack,
 * no table, no loop, no recursion, so that the step's stack bound holds with the math counted
 * (newlib's sinf/cosf reach 480 B through their large-argument reduction).
 *
 * Method. x = n pi/2 + r with n the nearest integer to x 2/pi and |r| <= pi/4 (a hair more when
 * x 2/pi rounds near a half), then sin x is +-sin r or +-cos r by n mod 4, each a Taylor
 * polynomial in r on that interval.
 *
 * Reduction (Cody-Waite). pi/2 = P1 + P2 + P3 + P4: P1, P2, P3 are pi/2 truncated to S
 * significant bits in turn (S = 12 in float, 33 in double; their low bits are zero), P4 the rest
 * rounded. For |n| < 2^(p - S) (p = 24 or 53 bits of precision) each n Pk, k <= 3, is exact, and
 * so are the first subtractions: x - n P1 and (in float) the next one are multiples of an ulp of
 * x that fit the significand; the next difference is either exact (when it is small: the point
 * of the split) or rounded relative to itself. The last part, c = -n P4, is kept apart and
 * added inside the polynomials, so x - n pi/2 = r + c within about half an ulp of r plus
 * n |P4| 2^-p (2^-51 in float, 2^-137 in double at the largest n). The exact range is
 * |x| <= AUVMPC_TRIG_EXACT_MAX (config.h): 4096 in float (n <= 2608 < 2^12), 2^20 in double
 * (n <= 667544 < 2^20).
 *
 * Beyond that range x is first reduced with AUVMPC_FMOD by 2 pi as a real, the convention of the
 * library's angle wrap (core/angle.c): fmod is exact, and 2 pi as a real differs from 2 pi by less
 * than 2^-p of itself, so the result is the sine of an argument within about one ulp of x, whose
 * own ulp there is already more than 2.4e-4 rad (float). An argument that fails AUVMPC_ISFINITE
 * (NaN, an infinity, |x| >= AUVMPC_BIG) returns x - x: NaN for NaN and infinities under IEEE
 * arithmetic, 0 for a finite |x| >= AUVMPC_BIG (where a float's ulp exceeds 2 pi many times
 * over). That test is the library's own comparison, so no branch relies on NaN semantics, and
 * the integer n is only formed from an argument within the exact range.
 *
 * Polynomials. Taylor coefficients 1/k! as reals; on |r| <= 0.8 the first omitted term is below
 * 3e-9 (float: sin to r^9, cos to r^10) or 2e-19 (double: sin to r^17, cos to r^18) of the
 * result. Error measured against the exact value (the double libm for float, long double for
 * double): over every float with |x| <= 4096, at most 1.50 ulp for sin and cos (0.75 on
 * |x| <= pi/4); in double, 2.45 ulp over 2e7 random points up to 2^20. tests/c/test_trig.c
 * asserts 2 ulps (float) and 4 (double, against the double libm) on a grid and random points.
 *
 * Written from the mathematics above; the constants are the binary expansion of pi/2 cut as
 * described (the comments give them in decimal, exactly for P1..P3). Assumes the compiler keeps
 * the order of the subtractions (no -ffast-math reassociation); contraction into FMA is
 * harmless, as the products it would fuse are exact. */
#include "core_internal.h"

#if AUVMPC_USE_FLOAT
/* At most 12 significant bits each: 201 * 2^-7, 2029 * 2^-22, 1297 * 2^-34. */
#define TRIG_P1 AUVMPC_R(1.5703125)
#define TRIG_P2 AUVMPC_R(4.837512969970703125e-4)
#define TRIG_P3 AUVMPC_R(7.54953362047672271728515625e-8)
#define TRIG_P4 AUVMPC_R(2.563344151594518788e-12)
#else
/* 31, 32 and 28 significant bits (<= 33): multiples of 2^-30, 2^-65 and 2^-96. */
#define TRIG_P1 AUVMPC_R(1.570796326734125614166259765625)
#define TRIG_P2 AUVMPC_R(6.077100506303965976595549136618501506745815277099609375e-11)
#define TRIG_P3 AUVMPC_R(2.02226624871116645579599562365517070178233538513268285896629e-21)
#define TRIG_P4 AUVMPC_R(8.478427660368899643958701469386701877e-32)
#endif
#define TRIG_TWO_OVER_PI AUVMPC_R(0.636619772367581343075535053490057448)
/* Below pi/4 (here rounded down): n = 0. */
#define TRIG_PI_OVER_4 AUVMPC_R(0.785)

/* 1/k! */
#define TRIG_F3 AUVMPC_R(0.166666666666666666666666666666666667)
#define TRIG_F5 AUVMPC_R(0.00833333333333333333333333333333333333)
#define TRIG_F7 AUVMPC_R(0.000198412698412698412698412698412698413)
#define TRIG_F9 AUVMPC_R(2.75573192239858906525573192239858906526e-6)
#define TRIG_F11 AUVMPC_R(2.50521083854417187750521083854417187751e-8)
#define TRIG_F13 AUVMPC_R(1.60590438368216145993923771701549479327e-10)
#define TRIG_F15 AUVMPC_R(7.64716373181981647590113198578807044416e-13)
#define TRIG_F17 AUVMPC_R(2.81145725434552076319894558301032001623e-15)
#define TRIG_F4 AUVMPC_R(0.0416666666666666666666666666666666666667)
#define TRIG_F6 AUVMPC_R(0.00138888888888888888888888888888888888889)
#define TRIG_F8 AUVMPC_R(2.48015873015873015873015873015873015873e-5)
#define TRIG_F10 AUVMPC_R(2.75573192239858906525573192239858906526e-7)
#define TRIG_F12 AUVMPC_R(2.08767569878680989792100903212014323125e-9)
#define TRIG_F14 AUVMPC_R(1.14707455977297247138516979786821056662e-11)
#define TRIG_F16 AUVMPC_R(4.77947733238738529743820749111754402760e-14)
#define TRIG_F18 AUVMPC_R(1.56192069685862264622163643500573334235e-16)

/* sin(r + c) for |r| <= 0.8, z = r^2 and the reduction's last, tiny part c (|c| <= n |P4|,
 * below 7e-9 in float; sin(r + c) = sin r + c cos r, and c (1 - cos r) is below 0.04 ulp of
 * sin r): r + (c + r z (-1/3! + z (1/5! - ...))). */
static auvmpc_real trig_sin_poly(auvmpc_real r, auvmpc_real z, auvmpc_real c)
{
#if AUVMPC_USE_FLOAT
    const auvmpc_real p = -TRIG_F3 + z * (TRIG_F5 + z * (-TRIG_F7 + z * TRIG_F9));
#else
    const auvmpc_real p =
        -TRIG_F3 +
        z * (TRIG_F5 +
             z * (-TRIG_F7 +
                  z * (TRIG_F9 +
                       z * (-TRIG_F11 + z * (TRIG_F13 + z * (-TRIG_F15 + z * TRIG_F17))))));
#endif
    return r + (c + r * z * p);
}

/* cos(r + c) for |r| <= 0.8, z = r^2 and the tiny c (cos(r + c) = cos r - c sin r, and
 * c (sin r - r) is negligible): 1 - z/2 + (z^2 (1/4! - z (1/6! - ...)) - c r). */
static auvmpc_real trig_cos_poly(auvmpc_real r, auvmpc_real z, auvmpc_real c)
{
#if AUVMPC_USE_FLOAT
    const auvmpc_real p = TRIG_F4 + z * (-TRIG_F6 + z * (TRIG_F8 - z * TRIG_F10));
#else
    const auvmpc_real p =
        TRIG_F4 +
        z * (-TRIG_F6 +
             z * (TRIG_F8 +
                  z * (-TRIG_F10 +
                       z * (TRIG_F12 + z * (-TRIG_F14 + z * (TRIG_F16 - z * TRIG_F18))))));
#endif
    const auvmpc_real h = AUVMPC_R(0.5) * z;
    const auvmpc_real w = AUVMPC_R(1.0) - h;
    /* (1 - w) - h is the rounding error of w, exactly (w is within a factor two of 1, h <= 0.32):
     * added back with the small terms, it keeps cos r within an ulp. */
    return w + (((AUVMPC_R(1.0) - w) - h) + (z * z * p - c * r));
}

/* sin(x + shift pi/2), shift 0 (sine) or 1 (cosine). Below pi/4 the reduction would give n = 0,
 * r = x, c = 0 exactly: skipped, with the same result. One comparison lets through only
 * |x| <= pi/4, so NaN takes the long way, to the AUVMPC_ISFINITE test. */
static auvmpc_real trig_sin_shifted(auvmpc_real x, unsigned long shift)
{
    auvmpc_real r = x, c = AUVMPC_R(0.0), z, v;
    unsigned long q = shift;
    if (!(AUVMPC_FABS(x) <= TRIG_PI_OVER_4)) {
        auvmpc_real y, nr;
        long n;
        if (!(AUVMPC_FABS(x) <= AUVMPC_TRIG_EXACT_MAX)) {
            if (!AUVMPC_ISFINITE(x)) {
                return x - x;
            }
            x = AUVMPC_FMOD(x, AUVMPC_R(2.0) * AUVMPC_PI); /* now |x| < 2 pi */
        }
        y = x * TRIG_TWO_OVER_PI;
        n = (long)(y < AUVMPC_R(0.0) ? y - AUVMPC_R(0.5) : y + AUVMPC_R(0.5));
        nr = (auvmpc_real)n;
        r = x - nr * TRIG_P1;
        r = r - nr * TRIG_P2;
        r = r - nr * TRIG_P3;
        c = -nr * TRIG_P4; /* x - n pi/2 = r + c, c kept apart: one rounding fewer */
        q = ((unsigned long)n + shift) & 3ul; /* n mod 4, also for n < 0 */
    }
    z = r * r;
    v = (q & 1ul) ? trig_cos_poly(r, z, c) : trig_sin_poly(r, z, c);
    return (q & 2ul) ? -v : v;
}

auvmpc_real auvmpc_sin(auvmpc_real x)
{
    return trig_sin_shifted(x, 0ul);
}

auvmpc_real auvmpc_cos(auvmpc_real x)
{
    return trig_sin_shifted(x, 1ul);
}
