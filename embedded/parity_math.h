/* Math hooks for the bit-exact parity check (ctest embedded.m4_bitexact), force-included with
 * `-include parity_math.h` into the float library and the mission program on both sides:
 * every transcendental function of config.h becomes the double libm function rounded to
 * float. A double result differs between newlib and glibc by at most about an ulp of double,
 * so the float after rounding is (with overwhelming probability) the same on the M4 and on
 * the host, while sinf/cosf/tanhf/... of the two libms differ in the last float bits. sqrtf,
 * fabsf and fmodf are exact on both and stay. With the same functions, any remaining
 * difference would come from the arithmetic itself (contraction into FMA, excess precision):
 * the check expects none. Not for firmware: on the M4F this is software double. */
#ifndef AUVMPC_EMBEDDED_PARITY_MATH_H
#define AUVMPC_EMBEDDED_PARITY_MATH_H
#include <math.h>
#define AUVMPC_SIN(x) ((float)sin((double)(x)))
#define AUVMPC_COS(x) ((float)cos((double)(x)))
#define AUVMPC_TANH(x) ((float)tanh((double)(x)))
#define AUVMPC_ATAN(x) ((float)atan((double)(x)))
#define AUVMPC_ATAN2(y, x) ((float)atan2((double)(y), (double)(x)))
#define AUVMPC_ASIN(x) ((float)asin((double)(x)))
#define AUVMPC_EXP(x) ((float)exp((double)(x)))
#endif
