/**
 * @file model.h
 * @brief 3-DOF horizontal-plane AUV model of the seed paper (Eqs. 1-7, 11).
 *
 * Conventions (data/PARAMETERS.md): NED frame, heading psi from north clockwise; body x forward,
 * y starboard; the rudder force acts l_delta behind the origin. State
 * x = [x, y, psi, u, v, r] (m, m, rad, m/s, m/s, rad/s) with u, v the velocities over ground;
 * inputs [F_T, delta2, delta4] (N, rad, rad). Arrays are row-major and indexed by the enums below.
 *
 * Kinetics (Fossen 2011, irrotational constant current):
 *   M nu_r_dot + C(nu_r) nu_r + D nu_r + D_q(nu_r) = tau(nu_r, inputs),  nu_r = nu - nu_c
 * with M = M_RB + M_A, C = C_RB + C_A in the form independent of linear velocity, D linear and
 * D_q = [D_quad tanh(10 u_r) u_r^2, -Y_vv |v_r| v_r - Y_rr |r| r, -N_vv |v_r| v_r - N_rr |r| r]
 * (Eq. 4 without its double minus, plus the cross-flow drag of Fossen 2011's nonlinear
 * damping: Y_{|v|v}, Y_{|r|r}, N_{|v|v}, N_{|r|r}, named Y_vv, Y_rr, N_vv, N_rr as in
 * Prestero 2001), and
 *   tau = [F_T, q((d4 - d2) - 2 beta_f), q l_delta ((d2 - d4) + 2 beta_f)],
 *   q = 0.5 rho C_L U_f^2, U_f = sqrt(u_r^2 + v_r^2), beta_f = atan(v_r / U_f)   (Eq. 5).
 * The speed-proportional (body and fin) lift of the manoeuvring literature is added to tau:
 *   tau_L = [0, Y_uv u_r v_r + Y_ur u_r r, N_uv u_r v_r + N_ur u_r r]
 * (Prestero 2001's Y_uv, Y_ur, N_uv, N_ur; Healey and Lienard 1993's Y_v u v, Y_r u r,
 * N_v u v, N_r u r). Written out, the sway and yaw rows of g = tau + tau_L - C nu_r - D nu_r
 * - D_q are
 *   g1 = Y_rudder - (m - X_udot) u_r r + Y_v v_r + Y_r r + Y_vv |v_r| v_r + Y_rr |r| r
 *        + Y_uv u_r v_r + Y_ur u_r r
 *   g2 = -l_delta Y_rudder + (Y_rdot - m x_g) u_r r + (Y_vdot - X_udot) u_r v_r + N_v v_r
 *        + N_r r + N_vv |v_r| v_r + N_rr |r| r + N_uv u_r v_r + N_ur u_r r.
 * Why: a published torpedo-AUV model writes its sway and yaw damping as lift proportional to
 * the forward speed; the constant Y_v, Y_r, N_v, N_r can hold it at one design speed only, and
 * a vehicle that slows in a turn then turns too wide.
 * Mapping a source's table: Y_uv, Y_ur, N_uv, N_ur are what the source's lift derivatives hold
 * BEYOND the parts this model writes itself, so take those parts out of the source's totals:
 *  - the added-mass Coriolis and Munk terms of C_A, in g: X_udot u_r r in sway,
 *    (Y_vdot - X_udot) u_r v_r + Y_rdot u_r r in yaw (and the rigid-body terms of C_RB,
 *    -m u_r r and m x_g u_r r, if the source counted them in its derivatives);
 *  - the rudders' incidence lift -2 q beta_f of Eq. 5, which at small beta_f is
 *    -rho C_L u_r v_r in sway and +rho C_L l_delta u_r v_r in yaw (for this model's C_L and
 *    l_delta, whatever the source's fin lift is).
 * E.g. Y_uv = Y_uv(source, body + fins) + rho C_L; N_uv = N_uv(source) - (Y_vdot - X_udot)
 * - rho C_L l_delta if the source's N_uv holds the Munk moment. data/PARAMETERS.md works it
 * through. Any sign is accepted: stability is the user's model's property.
 * The cross-flow terms use the exact |.| (AUVMPC_FABS), not a smooth surrogate: |v| v is C^1
 * with the continuous derivative 2 |v|, which is all the optimality conditions of the
 * solver need, and the forward differences of C/GMRES see a kink of size O(h) only where a
 * step crosses v = 0 or r = 0. With all four zero (the C-AUV#4 surrogate, whose paper has
 * none) the terms are skipped, and the model is the seed paper's bit for bit; likewise the lift
 * terms with all of Y_uv, Y_ur, N_uv, N_ur zero.
 * The controller's model is the same without current (nu_r = nu), as in the paper.
 */
#ifndef AUVMPC_MODEL_H
#define AUVMPC_MODEL_H

#include "auvmpc/config.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Indices of the state vector. */
enum auvmpc_model_state_index {
    AUVMPC_X = 0, AUVMPC_Y = 1, AUVMPC_PSI = 2, AUVMPC_U = 3, AUVMPC_V = 4, AUVMPC_R = 5,
    AUVMPC_NX = 6
};

/** Indices of the input vector. */
enum auvmpc_model_input_index {
    AUVMPC_FT = 0, AUVMPC_D2 = 1, AUVMPC_D4 = 2, AUVMPC_NU = 3
};

/** Every coefficient of the vehicle, SI units (data/c_auv4_surrogate.json holds one set).
 *  Input bounds are in newtons and radians. */
typedef struct auvmpc_model_params {
    auvmpc_real rho;     /**< water density, kg/m^3 (> 0) */
    auvmpc_real m;       /**< mass, kg (> 0) */
    auvmpc_real Iz;      /**< yaw moment of inertia about the body origin, kg m^2 (> 0) */
    auvmpc_real xg;      /**< x of the centre of gravity, m */
    auvmpc_real X_udot;  /**< added mass derivatives (Fossen's sign convention: negative) */
    auvmpc_real Y_vdot;
    auvmpc_real Y_rdot;
    auvmpc_real N_vdot;
    auvmpc_real N_rdot;
    auvmpc_real X_u;     /**< linear damping, D = -[[X_u,0,0],[0,Y_v,Y_r],[0,N_v,N_r]] */
    auvmpc_real Y_v;
    auvmpc_real Y_r;
    auvmpc_real N_v;
    auvmpc_real N_r;
    auvmpc_real D_quad;  /**< quadratic surge drag coefficient, N s^2/m^2 (>= 0) */
    /* Cross-flow drag (Fossen 2011; Prestero 2001), 0 for none: sway force
     * Y_vv |v| v + Y_rr |r| r, yaw moment N_vv |v| v + N_rr |r| r. */
    auvmpc_real Y_vv;    /**< Y_{|v|v}, kg/m (<= 0: it dissipates) */
    auvmpc_real Y_rr;    /**< Y_{|r|r}, kg m/rad^2 (any sign: a cross coupling) */
    auvmpc_real N_vv;    /**< N_{|v|v}, kg (any sign: a cross coupling) */
    auvmpc_real N_rr;    /**< N_{|r|r}, kg m^2/rad^2 (<= 0: it dissipates) */
    /* Speed-proportional lift (Prestero 2001; see the mapping rule above), 0 for none: sway
     * force Y_uv u v + Y_ur u r, yaw moment N_uv u v + N_ur u r. Any sign. */
    auvmpc_real Y_uv;    /**< Y_{uv}, kg/m */
    auvmpc_real Y_ur;    /**< Y_{ur}, kg/rad */
    auvmpc_real N_uv;    /**< N_{uv}, kg */
    auvmpc_real N_ur;    /**< N_{ur}, kg m/rad */
    auvmpc_real C_L;     /**< lift coefficient of one rudder, including its area, m^2 (>= 0) */
    auvmpc_real l_delta; /**< distance of the rudder axis behind the origin, m */
    auvmpc_real K_T;     /**< propeller thrust coefficient (> 0) */
    auvmpc_real D_p;     /**< propeller diameter, m (> 0) */
    auvmpc_real F_T_min; /**< thrust bounds, N (min < max) */
    auvmpc_real F_T_max;
    auvmpc_real delta2_min; /**< No. 2 (lower) rudder bounds, rad, inside (-pi/2, pi/2) */
    auvmpc_real delta2_max;
    auvmpc_real delta4_min; /**< No. 4 (upper) rudder bounds, rad, inside (-pi/2, pi/2) */
    auvmpc_real delta4_max;
} auvmpc_model_params;

/** A validated model: the parameters plus the quantities derived from them once.
 *  Create it with auvmpc_model_init(); treat it as read-only afterwards. */
typedef struct auvmpc_model {
    auvmpc_model_params p;
    auvmpc_real M[9];         /**< M_RB + M_A, row-major */
    auvmpc_real Minv[9];      /**< its inverse, row-major */
    auvmpc_real lift_gain;    /**< 0.5 rho C_L */
    auvmpc_real prop_gain;    /**< rho K_T D_p^4, thrust per (rev/s)^2 */
    /* Coefficients of g = tau - C nu - D nu - D_q collected once (see model.c). M is
     * block-diagonal (surge apart from sway-yaw) by its form, which the kernels exploit. */
    auvmpc_real c_vr;         /**< m - Y_vdot: surge force per r v */
    auvmpc_real c_rr;         /**< m x_g - Y_rdot: surge force per r^2 */
    auvmpc_real c_ur;         /**< m - X_udot: sway force per -u r */
    auvmpc_real c_nur;        /**< Y_rdot - m x_g: yaw moment per u r */
    auvmpc_real c_munk;       /**< Y_vdot - X_udot: yaw moment per u v (Munk moment) */
    auvmpc_real surge_inv;    /**< 1 / M[0][0] */
    auvmpc_real sway_yaw_inv[4]; /**< inverse of the sway-yaw block of M, row-major */
    int cross_flow;           /**< 1 if any of Y_vv, Y_rr, N_vv, N_rr is nonzero, else 0 */
    int lift;                 /**< 1 if any of Y_uv, Y_ur, N_uv, N_ur is nonzero, else 0 */
    int added_terms;          /**< cross_flow || lift: one test skips both in the kernels */
    unsigned int magic;       /**< set by auvmpc_model_init */
} auvmpc_model;

/** An irrotational constant ocean current: speed (m/s, >= 0) and the NED direction it flows
 *  toward (rad, from north clockwise). */
typedef struct auvmpc_model_current {
    auvmpc_real speed;
    auvmpc_real direction;
} auvmpc_model_current;

/** Checks a parameter set field by field in declaration order: every value finite; rho, m,
 *  Iz, K_T, D_p positive; D_quad and C_L non-negative; X_u, Y_vv and N_rr <= 0 (surge damping
 *  and the direct cross-flow drag dissipate; Y_rr and N_vv, cross couplings, take any sign;
 *  the lift terms Y_uv, Y_ur, N_uv, N_ur any sign, as lift derivatives of either occur);
 *  each min below its max, rudder bounds inside (-pi/2, pi/2); then M positive definite and
 *  the derived gains representable.
 * @param[in]  params parameters to check
 * @param[out] detail the first refused field and its rule, or NULL
 * @return OK, INVALID_ARGUMENT (NULL), NON_FINITE, OUT_OF_DOMAIN or NOT_POSITIVE_DEFINITE */
auvmpc_status auvmpc_model_params_validate(const auvmpc_model_params *params,
                                           auvmpc_status_detail *detail);

/** Validates @p params and fills @p model. On error @p model is untouched. */
auvmpc_status auvmpc_model_init(auvmpc_model *model, const auvmpc_model_params *params);

/** Checks that @p model was made by auvmpc_model_init (every function that takes a model
 *  does). @return OK, INVALID_ARGUMENT (NULL) or NOT_INITIALIZED */
auvmpc_status auvmpc_model_check(const auvmpc_model *model);

/** Plant state derivative with current (Eqs. 2-6).
 * @param[in]  model   initialised model
 * @param[in]  x       state, AUVMPC_NX values (body velocities over ground)
 * @param[in]  inputs  [F_T, delta2, delta4]
 * @param[in]  current current, or NULL for still water
 * @param[out] xdot    AUVMPC_NX values; written only on success */
auvmpc_status auvmpc_model_plant_derivative(const auvmpc_model *model,
                                            const auvmpc_real x[AUVMPC_NX],
                                            const auvmpc_real inputs[AUVMPC_NU],
                                            const auvmpc_model_current *current,
                                            auvmpc_real xdot[AUVMPC_NX]);

/** One classical Runge-Kutta step of the plant with the inputs held over @p dt (> 0).
 *  @p x_next may alias @p x. */
auvmpc_status auvmpc_model_plant_rk4_step(const auvmpc_model *model,
                                          const auvmpc_real x[AUVMPC_NX],
                                          const auvmpc_real inputs[AUVMPC_NU],
                                          const auvmpc_model_current *current, auvmpc_real dt,
                                          auvmpc_real x_next[AUVMPC_NX]);

/** The controller's model (Eq. 7, no current): derivative of the state. */
auvmpc_status auvmpc_model_controller_derivative(const auvmpc_model *model,
                                                 const auvmpc_real x[AUVMPC_NX],
                                                 const auvmpc_real inputs[AUVMPC_NU],
                                                 auvmpc_real xdot[AUVMPC_NX]);

/** Analytic Jacobians of the controller's model: @p dfdx is AUVMPC_NX x AUVMPC_NX and
 *  @p dfdu is AUVMPC_NX x AUVMPC_NU, both row-major (row = derivative component). */
auvmpc_status auvmpc_model_controller_jacobians(const auvmpc_model *model,
                                                const auvmpc_real x[AUVMPC_NX],
                                                const auvmpc_real inputs[AUVMPC_NU],
                                                auvmpc_real dfdx[AUVMPC_NX * AUVMPC_NX],
                                                auvmpc_real dfdu[AUVMPC_NX * AUVMPC_NU]);

/** Propeller speed for a thrust (Eq. 11), rev/s: sqrt(F_T / (rho K_T D_p^4)), and the negative
 *  of sqrt(-F_T / ...) for reverse thrust. */
auvmpc_status auvmpc_model_propeller_speed(const auvmpc_model *model, auvmpc_real thrust,
                                           auvmpc_real *rev_per_s);

/** Thrust that holds a steady straight-ahead water-relative surge speed: -X_u u + D_q(u). */
auvmpc_status auvmpc_model_thrust_for_surge_speed(const auvmpc_model *model,
                                                  auvmpc_real surge_speed, auvmpc_real *thrust);

/** Steady straight-ahead water-relative surge speed for a thrust (bounded bisection; the inverse
 *  of auvmpc_model_thrust_for_surge_speed). */
auvmpc_status auvmpc_model_steady_surge_speed(const auvmpc_model *model, auvmpc_real thrust,
                                              auvmpc_real *surge_speed);

/** Largest straight-ahead speed auvmpc_model_turning_radius() accepts, m/s. */
#define AUVMPC_MODEL_TURN_SPEED_MAX AUVMPC_R(100.0)

/** Radius of the steady turn at full rudder (both rudders at their bounds, the wider of the two
 *  turning directions) entered at the straight-ahead water-relative speed @p surge_speed, with
 *  the thrust that holds that speed straight ahead: nu_dot = 0 of the controller's model solved
 *  by Newton's method (at most 40 iterations), radius = U / |r| with the speed U of the turn.
 *  The rudder force grows with U^2 but the linear damping only with v and r, so the radius
 *  grows like 1 / U at low speed.
 * @param[in]  model       initialised model
 * @param[in]  surge_speed m/s, in (0, AUVMPC_MODEL_TURN_SPEED_MAX]
 * @param[out] radius      m; written only on success
 * @return OK, NO_SOLUTION (the turn does not settle, or the rudders do not turn the vehicle),
 *         or an argument error */
auvmpc_status auvmpc_model_turning_radius(const auvmpc_model *model, auvmpc_real surge_speed,
                                          auvmpc_real *radius);

/** auvmpc_model_turning_radius() and, in @p speed_ratio, the speed of that steady turn over
 *  @p surge_speed (in (0, 1] for a vehicle whose turn costs speed: the rudders' drag and the
 *  drift of the turn, at the thrust that held the straight speed).
 * @param[out] radius      m; written only on success
 * @param[out] speed_ratio written only on success
 * @return as auvmpc_model_turning_radius() */
auvmpc_status auvmpc_model_turning_circle(const auvmpc_model *model, auvmpc_real surge_speed,
                                          auvmpc_real *radius, auvmpc_real *speed_ratio);

/** The slowest straight-ahead speed whose full-rudder turning radius
 *  (auvmpc_model_turning_radius) is at most @p radius: below it the vehicle can no longer turn
 *  on that radius. Bounded bisection over speeds the propeller can hold.
 * @param[in]  model  initialised model
 * @param[in]  radius m (> 0)
 * @param[out] speed  m/s; written only on success
 * @return OK, NO_SOLUTION (even at the steady speed of full thrust the turn is wider), or an
 *         argument error */
auvmpc_status auvmpc_model_min_steering_speed(const auvmpc_model *model, auvmpc_real radius,
                                              auvmpc_real *speed);

/* ---- building blocks of the solver's sweeps ---------------------------------------------- */

/** Values of the kinetics at one point that its vector-Jacobian product reuses, so that the
 *  backward sweep of the solver evaluates no transcendental function twice. */
typedef struct auvmpc_model_kinetics_point {
    auvmpc_real nu[3];       /**< [u, v, r] water-relative */
    auvmpc_real tanh10u;     /**< tanh(10 u) */
    auvmpc_real uf2;         /**< U_f^2 */
    auvmpc_real uf;          /**< U_f */
    auvmpc_real beta_f;      /**< atan(v / U_f), 0 at rest */
    auvmpc_real rudder_diff; /**< delta2 - delta4 */
} auvmpc_model_kinetics_point;

/** Body acceleration of the controller's model, nu_dot = M^-1 g(nu, inputs) with
 *  g = tau - C nu - D nu - D_q. Unchecked hot-path kernel: arguments must be valid. */
void auvmpc_model_kinetics(const auvmpc_model *model, const auvmpc_real nu[3],
                           const auvmpc_real inputs[AUVMPC_NU], auvmpc_model_kinetics_point *point,
                           auvmpc_real nu_dot[3]);

/** Straight-ahead surge resistance -X_u u + D_quad tanh(10 u) u^2 at the water-relative surge
 *  speed @p u (N): odd and increasing in u. The scheduler's straight-ahead simulations use it.
 *  Unchecked hot-path kernel. */
auvmpc_real auvmpc_model_surge_resistance(const auvmpc_model *model, auvmpc_real u);

/** Vector-Jacobian products at @p point: with w = M^-T lambda,
 *  out_nu = (d nu_dot / d nu)^T lambda and out_inputs = (d nu_dot / d inputs)^T lambda.
 *  Unchecked hot-path kernel. */
void auvmpc_model_kinetics_vjp(const auvmpc_model *model, const auvmpc_model_kinetics_point *point,
                               const auvmpc_real lambda[3], auvmpc_real out_nu[3],
                               auvmpc_real out_inputs[AUVMPC_NU]);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_MODEL_H */
