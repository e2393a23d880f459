/**
 * @file config.h
 * @brief The one place that decides the real type, the math functions, the compile-time sizes
 *        and the per-precision tolerances of auvmpc.
 *
 * Every `#if` about precision lives here; the rest of the library reads as plain C over
 * `auvmpc_real`. A firmware build may predefine any `AUVMPC_*` macro below (for example
 * `-DAUVMPC_SIN=my_fast_sinf`) to replace the libm call or a size.
 */
#ifndef AUVMPC_CONFIG_H
#define AUVMPC_CONFIG_H

/* ---- the build's configuration ------------------------------------------------------------ */
/* Always included. The one CMake generates (cmake/build_config.h.in; installed next to this
 * header, and first on the include path of every CMake target of auvmpc) records the real type,
 * the compile-time sizes and the version the library was built with: a consumer gets them from
 * the headers alone, and a -D that contradicts them is an #error. The source tree's stand-in of
 * the same name (sources compiled without CMake) requires -DAUVMPC_USE_FLOAT and leaves the
 * sizes to the defaults below or your -D values. */
#include "auvmpc/build_config.h"

/* ---- real type --------------------------------------------------------------------------- */
/* AUVMPC_USE_FLOAT=1 selects single precision, 0 double: set by auvmpc/build_config.h from the
 * option AUVMPC_REAL of a CMake build (and exported with its targets), or given with -D to a
 * build of the sources without CMake. */
#ifndef AUVMPC_USE_FLOAT
#error "auvmpc: AUVMPC_USE_FLOAT is not set (auvmpc/build_config.h should have set it or stopped)"
#endif

/* AUVMPC_BOUNDED_TRIG=1 makes the sine and cosine hooks the library's own auvmpc_sin and
 * auvmpc_cos (below) instead of libm's. CMake sets it from the option of the same name (ON for
 * a cross build such as the Cortex-M4F image, OFF on a host) and records it in
 * auvmpc/build_config.h, so a consumer sees the library's hooks. */
#ifndef AUVMPC_BOUNDED_TRIG
#define AUVMPC_BOUNDED_TRIG 0
#endif

#if AUVMPC_USE_FLOAT
typedef float auvmpc_real;
/** A literal of type auvmpc_real, so float builds carry no double constants. */
#define AUVMPC_R(x) x##f
#define AUVMPC_REAL_NAME "float"
/** Machine epsilon of auvmpc_real. */
#define AUVMPC_EPS AUVMPC_R(1.1920929e-7)
/** Largest magnitude the library treats as an ordinary number (well inside FLT_MAX). */
#define AUVMPC_BIG AUVMPC_R(1.0e30)
/** Forward-difference step of the C/GMRES directional derivative (about sqrt(eps)). */
#define AUVMPC_FD_STEP AUVMPC_R(1.0e-3)
/** Default relative tolerance of iterative routines (bisection, Newton). */
#define AUVMPC_TOL AUVMPC_R(1.0e-5)
/** Largest |x| that auvmpc_sin and auvmpc_cos reduce without first taking it modulo 2 pi. */
#define AUVMPC_TRIG_EXACT_MAX AUVMPC_R(4096.0)
#if AUVMPC_BOUNDED_TRIG
#ifndef AUVMPC_SIN
#define AUVMPC_SIN auvmpc_sin
#endif
#ifndef AUVMPC_COS
#define AUVMPC_COS auvmpc_cos
#endif
#endif
#ifndef AUVMPC_SIN
#define AUVMPC_SIN sinf
#endif
#ifndef AUVMPC_COS
#define AUVMPC_COS cosf
#endif
#ifndef AUVMPC_TANH
#define AUVMPC_TANH tanhf
#endif
#ifndef AUVMPC_ATAN
#define AUVMPC_ATAN atanf
#endif
#ifndef AUVMPC_ATAN2
#define AUVMPC_ATAN2 atan2f
#endif
#ifndef AUVMPC_ASIN
#define AUVMPC_ASIN asinf
#endif
#ifndef AUVMPC_SQRT
#define AUVMPC_SQRT sqrtf
#endif
#ifndef AUVMPC_FABS
#define AUVMPC_FABS fabsf
#endif
#ifndef AUVMPC_EXP
#define AUVMPC_EXP expf
#endif
#ifndef AUVMPC_LOG
#define AUVMPC_LOG logf
#endif
#else
typedef double auvmpc_real;
#define AUVMPC_R(x) x
#define AUVMPC_REAL_NAME "double"
#define AUVMPC_EPS AUVMPC_R(2.220446049250313e-16)
#define AUVMPC_BIG AUVMPC_R(1.0e150)
#define AUVMPC_FD_STEP AUVMPC_R(1.0e-7)
#define AUVMPC_TOL AUVMPC_R(1.0e-12)
#define AUVMPC_TRIG_EXACT_MAX AUVMPC_R(1048576.0)
#if AUVMPC_BOUNDED_TRIG
#ifndef AUVMPC_SIN
#define AUVMPC_SIN auvmpc_sin
#endif
#ifndef AUVMPC_COS
#define AUVMPC_COS auvmpc_cos
#endif
#endif
#ifndef AUVMPC_SIN
#define AUVMPC_SIN sin
#endif
#ifndef AUVMPC_COS
#define AUVMPC_COS cos
#endif
#ifndef AUVMPC_TANH
#define AUVMPC_TANH tanh
#endif
#ifndef AUVMPC_ATAN
#define AUVMPC_ATAN atan
#endif
#ifndef AUVMPC_ATAN2
#define AUVMPC_ATAN2 atan2
#endif
#ifndef AUVMPC_ASIN
#define AUVMPC_ASIN asin
#endif
#ifndef AUVMPC_SQRT
#define AUVMPC_SQRT sqrt
#endif
#ifndef AUVMPC_FABS
#define AUVMPC_FABS fabs
#endif
#ifndef AUVMPC_EXP
#define AUVMPC_EXP exp
#endif
#ifndef AUVMPC_LOG
#define AUVMPC_LOG log
#endif
#endif

/** Finiteness test. The default compares against AUVMPC_BIG instead of calling isfinite(), so
 *  it also works for a fixed-point or fast-math build: NaN fails every comparison, infinities
 *  and absurd magnitudes fail the bound. No control flow relies on IEEE special values.
 *  One comparison of the magnitude: the same truth value as -BIG < x < BIG for every x
 *  (NaN included), in half the code (a Cortex-M4F: vabs, vcmpe, vmrs, branch). Code that uses
 *  it includes <math.h> for the default AUVMPC_FABS (this header stays free of libc headers,
 *  so the cffi declarations made from it are the library's alone). */
#ifndef AUVMPC_ISFINITE
#define AUVMPC_ISFINITE(x) (AUVMPC_FABS(x) < AUVMPC_BIG)
#endif

/** Sine and cosine of auvmpc_real with a bounded stack (csrc/core/trig.c): no table, loop or
 *  recursion, a few dozen bytes of stack. Within 1 ulp of float (a few ulps of double) for
 *  |x| <= AUVMPC_TRIG_EXACT_MAX; beyond, x is first reduced by AUVMPC_FMOD modulo 2 pi as a
 *  real, as the library's angle wrap does (the sine of an argument within about an ulp of x).
 *  An x failing AUVMPC_ISFINITE returns x - x (NaN for NaN and infinities). Always built; the
 *  sine and cosine hooks use them when AUVMPC_BOUNDED_TRIG is 1. */
auvmpc_real auvmpc_sin(auvmpc_real x);
auvmpc_real auvmpc_cos(auvmpc_real x);

#define AUVMPC_PI AUVMPC_R(3.14159265358979323846)
#define AUVMPC_DEG2RAD(d) ((d) * (AUVMPC_PI / AUVMPC_R(180.0)))

/* ---- compile-time sizes (override with -D) ------------------------------------------------ */
/* A CMake build records its sizes (cache options AUVMPC_N_MAX, ...) in the generated
 * auvmpc/build_config.h, included above: the sizes come from there, and a conflicting -D is an
 * #error. Sources compiled without CMake (vendored) use the defaults below, or the -D values
 * given. */
/** Largest number of horizon steps N a solver workspace holds. */
#ifndef AUVMPC_N_MAX
#define AUVMPC_N_MAX 32
#endif
/** Largest number of GMRES iterations kmax per update; also the Krylov size of the start-up
 *  Newton-GMRES. 8 keeps one float autopilot within 12 KiB; a 179 deg heading error needs 114
 *  evaluations to start at 8, 56 at 10 and 717 at 6. */
#ifndef AUVMPC_KMAX_MAX
#define AUVMPC_KMAX_MAX 8
#endif
/** Largest number of waypoints an autopilot holds. */
#ifndef AUVMPC_WAYPOINTS_MAX
#define AUVMPC_WAYPOINTS_MAX 64
#endif

#if (AUVMPC_N_MAX < 1) || (AUVMPC_KMAX_MAX < 1) || (AUVMPC_WAYPOINTS_MAX < 2)
#error "auvmpc: AUVMPC_N_MAX and AUVMPC_KMAX_MAX must be >= 1, AUVMPC_WAYPOINTS_MAX >= 2"
#endif

/* ---- presets ------------------------------------------------------------------------------ */
/** Named settings shared by every module that has them (solver weights, scheduler scheme):
 *  AUVMPC_PRESET_PAPER is the seed paper's scheme as written, AUVMPC_PRESET_DEFAULT the best
 *  scheme measured by this project (the values side by side, and why: docs/PRESETS.md). */
typedef enum auvmpc_preset {
    AUVMPC_PRESET_DEFAULT = 0,
    AUVMPC_PRESET_PAPER = 1
} auvmpc_preset;

/* ---- guidance and scheduler --------------------------------------------------------------- */
/* fmod reduces an angle exactly (IEEE fmod has no rounding error), so the angle wrap needs no
 * loop and stays correct for any finite angle. */
#if AUVMPC_USE_FLOAT
#ifndef AUVMPC_FMOD
#define AUVMPC_FMOD fmodf
#endif
#else
#ifndef AUVMPC_FMOD
#define AUVMPC_FMOD fmod
#endif
#endif

/** Largest number of RK4 steps of one straight-ahead surge simulation of the scheduler. */
#ifndef AUVMPC_SCHEDULE_RK4_STEPS_MAX
#define AUVMPC_SCHEDULE_RK4_STEPS_MAX 64
#endif
/** Largest number of thrust bisection iterations of one scheduler plan. */
#ifndef AUVMPC_SCHEDULE_BISECTIONS_MAX
#define AUVMPC_SCHEDULE_BISECTIONS_MAX 48
#endif

#if (AUVMPC_SCHEDULE_RK4_STEPS_MAX < 1) || (AUVMPC_SCHEDULE_BISECTIONS_MAX < 1)
#error "auvmpc: AUVMPC_SCHEDULE_RK4_STEPS_MAX and AUVMPC_SCHEDULE_BISECTIONS_MAX must be >= 1"
#endif

#endif /* AUVMPC_CONFIG_H */
