/* The bounded-stack sine and cosine (config.h, csrc/core/trig.c), in the real type of the build
 * whatever AUVMPC_BOUNDED_TRIG says (they are always in the library): against the double libm
 * in ulps of auvmpc_real on a dense grid, at the quadrant boundaries and at random points up to
 * AUVMPC_TRIG_EXACT_MAX; sin^2 + cos^2 = 1; exact odd and even symmetry; exact at 0; the fmod
 * convention beyond the exact range; x - x for an argument that fails AUVMPC_ISFINITE. */
#include <float.h>
#include <math.h>

#include "auvmpc/config.h"
#include "check.h"
#include "fixture.h"

/* Error allowed against the double libm, in ulps of auvmpc_real: measured at most 1.50 in float
 * (every float with |x| <= 4096) and 2.45 in double (2e7 random points to 2^20, against long
 * double), plus the reference's own half ulp in double. */
#if AUVMPC_USE_FLOAT
#define TRIG_ULPS 2.0
#define TRIG_BITS 24
#define TRIG_DENORM_MIN_EXP (-149)
#else
#define TRIG_ULPS 4.0
#define TRIG_BITS 53
#define TRIG_DENORM_MIN_EXP (-1074)
#endif

static double max_sin_ulps = 0.0, max_cos_ulps = 0.0;

/* 1 when a and b are the same value (no == on reals: -Wfloat-equal). */
static int same(auvmpc_real a, auvmpc_real b)
{
    return !(a < b) && !(a > b);
}

/* |got - ref| in ulps of auvmpc_real at ref (the ulp of the binade of ref, at least the smallest
 * subnormal). */
static double ulps(auvmpc_real got, double ref)
{
    int e;
    double ulp;
    (void)frexp(fabs(ref), &e);
    ulp = ldexp(1.0, e - TRIG_BITS);
    if (ulp < ldexp(1.0, TRIG_DENORM_MIN_EXP)) {
        ulp = ldexp(1.0, TRIG_DENORM_MIN_EXP);
    }
    return fabs((double)got - ref) / ulp;
}

/* One argument against the double libm, the error recorded. */
static void check_point(auvmpc_real x)
{
    const double es = ulps(auvmpc_sin(x), sin((double)x));
    const double ec = ulps(auvmpc_cos(x), cos((double)x));
    if (es > max_sin_ulps) {
        max_sin_ulps = es;
    }
    if (ec > max_cos_ulps) {
        max_cos_ulps = ec;
    }
    if (!(es <= TRIG_ULPS) || !(ec <= TRIG_ULPS)) {
        CHECK(es <= TRIG_ULPS);
        CHECK(ec <= TRIG_ULPS);
        fprintf(stderr, "  at x = %.17g: sin %.3f ulp, cos %.3f ulp\n", (double)x, es, ec);
    }
}

/* A dense grid over [-8 pi, 8 pi], and [-1, 1] finer still. */
static void test_grid(void)
{
    int i;
    for (i = -200000; i <= 200000; ++i) {
        check_point((auvmpc_real)(8.0 * 3.14159265358979323846 * (double)i / 200000.0));
    }
    for (i = -100000; i <= 100000; ++i) {
        check_point((auvmpc_real)((double)i / 100000.0));
    }
}

/* The multiples of pi/4 up to 64 pi (where the reduction turns and the result has its zeros),
 * each with its neighbours a few ulps away on both sides. */
static void test_quadrant_boundaries(void)
{
    int k, j;
    for (k = -256; k <= 256; ++k) {
        const auvmpc_real x = (auvmpc_real)((double)k * 0.78539816339744830962);
        auvmpc_real below = x, above = x;
        check_point(x);
        for (j = 0; j < 4; ++j) {
#if AUVMPC_USE_FLOAT
            below = nextafterf(below, -FLT_MAX);
            above = nextafterf(above, FLT_MAX);
#else
            below = nextafter(below, -DBL_MAX);
            above = nextafter(above, DBL_MAX);
#endif
            check_point(below);
            check_point(above);
        }
    }
}

/* xorshift64: the same points on every run. */
static unsigned long long next_random(unsigned long long *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* Uniform in [-max, max], with max in turn the exact range, 100 and 4. */
static void test_random(void)
{
    unsigned long long s = 0x2545f4914f6cdd1dull;
    const double range[3] = {(double)AUVMPC_TRIG_EXACT_MAX, 100.0, 4.0};
    int i;
    for (i = 0; i < 300000; ++i) {
        const double u = (double)(next_random(&s) >> 11) * ldexp(1.0, -53);
        check_point((auvmpc_real)((2.0 * u - 1.0) * range[i % 3]));
    }
}

static void test_identities(void)
{
    unsigned long long s = 0x9e3779b97f4a7c15ull;
    int i;
    for (i = 0; i < 100000; ++i) {
        const double u = (double)(next_random(&s) >> 11) * ldexp(1.0, -53);
        const auvmpc_real x = (auvmpc_real)((2.0 * u - 1.0) * (i % 2 ? 50.0 : 3.5));
        const auvmpc_real sx = auvmpc_sin(x), cx = auvmpc_cos(x);
        CHECK_CLOSE(sx * sx + cx * cx, 1.0, 4.0 * (double)AUVMPC_EPS);
        CHECK(same(auvmpc_sin(-x), -sx)); /* odd, exactly */
        CHECK(same(auvmpc_cos(-x), cx));  /* even, exactly */
        CHECK(sx <= AUVMPC_R(1.0) && sx >= AUVMPC_R(-1.0));
        CHECK(cx <= AUVMPC_R(1.0) && cx >= AUVMPC_R(-1.0));
    }
}

static void test_exact_values(void)
{
    const auvmpc_real tiny = AUVMPC_R(1.0e-20);
    CHECK(same(auvmpc_sin(AUVMPC_R(0.0)), AUVMPC_R(0.0)));
    CHECK(same(auvmpc_cos(AUVMPC_R(0.0)), AUVMPC_R(1.0)));
    CHECK(same(auvmpc_sin(-AUVMPC_R(0.0)), AUVMPC_R(0.0)));
    CHECK(same(auvmpc_sin(tiny), tiny)); /* sin x = x below sqrt(eps) */
    CHECK(same(auvmpc_cos(tiny), AUVMPC_R(1.0)));
    CHECK(same(auvmpc_sin(AUVMPC_EPS), AUVMPC_EPS));
}

/* Beyond AUVMPC_TRIG_EXACT_MAX: exactly the value at fmod(x, 2 pi as a real), the angle wrap's
 * convention, which is within |x| eps of the true sine. At and above AUVMPC_BIG: x - x. */
static void test_large_and_non_finite(void)
{
    const auvmpc_real two_pi = AUVMPC_R(2.0) * AUVMPC_PI;
    const auvmpc_real start = AUVMPC_TRIG_EXACT_MAX;
    auvmpc_real x;
    int i;
    for (i = 0, x = start; i < 60; ++i, x *= AUVMPC_R(1.7)) {
        const auvmpc_real w = AUVMPC_FMOD(x, two_pi);
        const double slack = fabs((double)x) * (double)AUVMPC_EPS + 4.0 * (double)AUVMPC_EPS;
        if (!(x < AUVMPC_BIG)) {
            break;
        }
        if (x > start) {
            CHECK(same(auvmpc_sin(x), auvmpc_sin(w)));
            CHECK(same(auvmpc_cos(x), auvmpc_cos(w)));
            CHECK(same(auvmpc_sin(-x), -auvmpc_sin(w)));
        }
        if (x < AUVMPC_R(1.0e7)) { /* below, the fmod convention is within |x| eps */
            CHECK_CLOSE(auvmpc_sin(x), sin((double)x), slack);
            CHECK_CLOSE(auvmpc_cos(x), cos((double)x), slack);
        }
        CHECK(fabs((double)auvmpc_sin(x)) <= 1.0 && fabs((double)auvmpc_cos(x)) <= 1.0);
    }
    /* the ends of the exact range, against libm */
    check_point(AUVMPC_TRIG_EXACT_MAX);
    check_point(-AUVMPC_TRIG_EXACT_MAX);

    /* finite but not AUVMPC_ISFINITE: x - x = 0 */
    CHECK(same(auvmpc_sin(AUVMPC_BIG), AUVMPC_R(0.0)));
    CHECK(same(auvmpc_cos(-AUVMPC_BIG), AUVMPC_R(0.0)));
    /* NaN and infinities: NaN */
    CHECK(isnan(auvmpc_sin((auvmpc_real)NAN)));
    CHECK(isnan(auvmpc_cos((auvmpc_real)NAN)));
    CHECK(isnan(auvmpc_sin((auvmpc_real)INFINITY)));
    CHECK(isnan(auvmpc_cos(-(auvmpc_real)INFINITY)));
}

/* With AUVMPC_BOUNDED_TRIG the hooks are these functions. */
static void test_hooks(void)
{
#if AUVMPC_BOUNDED_TRIG
    CHECK(same(AUVMPC_SIN(AUVMPC_R(0.5)), auvmpc_sin(AUVMPC_R(0.5))));
    CHECK(same(AUVMPC_COS(AUVMPC_R(0.5)), auvmpc_cos(AUVMPC_R(0.5))));
#endif
}

int main(void)
{
    test_grid();
    test_quadrant_boundaries();
    test_random();
    test_identities();
    test_exact_values();
    test_large_and_non_finite();
    test_hooks();
    printf("test_trig [%s]: max error against the double libm: sin %.3f ulp, cos %.3f ulp "
           "(allowed %.1f); hooks: %s\n",
           AUVMPC_REAL_NAME, max_sin_ulps, max_cos_ulps, TRIG_ULPS,
           AUVMPC_BOUNDED_TRIG ? "auvmpc_sin/auvmpc_cos" : "libm");
    return check_report("test_trig");
}
