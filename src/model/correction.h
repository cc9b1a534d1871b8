/* correction.h -- the generic correction: an additive term in the equations
 * of motion, from one of several basis families, each of which means a kind
 * of physics (race geometry, forces fixed in space, a friction or drag law,
 * a speed- or time-dependent coupling, the support). The diagnosis fits its
 * coefficients (design keys correction.c0 .. c7) like any parameter, with
 * forward sensitivities, when no named effect explains a recording.
 */
#ifndef AB_MODEL_CORRECTION_H
#define AB_MODEL_CORRECTION_H

#include <complex.h>

#include "params.h"

typedef struct corr_family_info {
  const char *name;           /* correction.family text */
  int n_terms;                /* coefficients used, c0 .. c(n-1) */
  const char *term[AB_CORR_MAX_TERMS]; /* what each coefficient multiplies */
  const char *unit;           /* of the coefficients */
  const char *acts_on;        /* ball, fluid coupling or rotor */
  const char *variable;       /* the shape's abscissa (corr_shape) */
  const char *shape_unit;     /* the shape's ordinate */
  const char *interpretation; /* what kind of physics has this form */
  const char *term_unit[AB_CORR_MAX_TERMS]; /* of coefficient j where it is not unit (NULL: unit) */
} corr_family_info;

extern const corr_family_info corr_families[AB_N_CORR_FAMILIES];

/* Tangential force on ball b (N) of the families that act on the ball
 * directly (rotor_harmonic, lab_harmonic, rotor_speed, time). */
double corr_ball_force(const mdl_params *p, const mdl_ball *b, double t, double phi, double omega, double psi);
/* Extra drag on ball b (N, sign of v_rel = R (omega_fl - omega_b)): slip_fluid. */
double corr_drag_force(const mdl_params *p, const mdl_ball *b, double v_rel);
/* Extra friction on ball b (N) at slip v_slip = R (omega_b - Omega): slip_race. */
double corr_friction_force(const mdl_params *p, const mdl_ball *b, double v_slip, double normal_n);
/* Factor on the fluid's spin-up coefficient beta_fl: beta_time, beta_speed. */
double corr_beta_factor(const mdl_params *p, double t, double omega);
/* Force on the rotor in the rotor-fixed frame (N): rotor_side, support_law,
 * unbalance_time. */
double complex corr_rotor_force(const mdl_params *p, double t, double complex w, double complex w_dot, double phi,
                                double omega, double alpha);
/* Extra spin-up torque on a race's fluid (N m) at its lag Omega - omega_fl: fluid_slip. */
double corr_fluid_torque(const mdl_params *p, const mdl_race *race, double lag_rad_s);
/* The family's shape at abscissa x (its variable, see corr_families), and
 * the range of x worth plotting for this design. */
double corr_shape(const mdl_params *p, double x);
void corr_shape_range(const mdl_params *p, double *lo, double *hi);

#endif
