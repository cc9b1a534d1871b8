/* params.h -- the model's parameters in SI units, derived from a design.
 *
 * mdl_params is what every force function reads: plain numbers, no files,
 * no design keys. mdl_params_build() is the one place where design values
 * (with their units in the key names) become SI quantities and where derived
 * ones (d from m_b, k from omega_1, c from zeta, m_e, J_fl) are computed.
 */
#ifndef AB_MODEL_PARAMS_H
#define AB_MODEL_PARAMS_H

#include "core/design.h"

#define MDL_GRAVITY 9.81 /* m/s^2 */

typedef struct mdl_drag_table {
  int n;
  const double *log_re; /* ln Re, increasing */
  const double *log_cd; /* ln C_D */
} mdl_drag_table;

typedef struct mdl_ball {
  double m_b;      /* ball mass, kg */
  double d;        /* diameter, m */
  double R;        /* radius of the ball-centre track, m */
  double V;        /* volume pi d^3 / 6, m^3 */
  double area;     /* cross-section pi d^2 / 4, m^2 */
  double m_e;      /* balancing mass (rho_b - rho_fl) V, kg */
  double i_star;   /* spin inertia through the rolling constraint, kg (2/5 m_b or 0) */
  double start_psi;/* rad */
  int race;
} mdl_ball;

typedef struct mdl_race {
  double m_fl;  /* fluid mass, kg */
  double J_fl;  /* rigid-ring inertia m_fl R^2, kg m^2 */
  double R;     /* ring radius (mean track radius of its balls), m */
  double beta;  /* spin-up coefficient of this race's share, N m s/rad */
} mdl_race;

typedef struct mdl_params {
  int n_balls, n_races;
  mdl_ball ball[AB_MAX_BALLS];
  mdl_race race[AB_MAX_BALLS];

  double M_r;       /* rotor mass without balls and fluid, kg */
  double M_tot;     /* translating mass M_r + m_fl + sum m_b, kg */
  double unbalance; /* m_u r_u, kg m */
  double mark_offset; /* rad: the recorded rotor angle's mark, ahead of the unbalance */
  double k, c;      /* support stiffness N/m, damping N s/m */

  double rho_fl, nu; /* fluid density kg/m^3, kinematic viscosity m^2/s */

  int drag_law;
  double cd, kappa0, kappa_inf, re_t;
  mdl_drag_table table;

  int friction_model;
  double mu, mu_r, mu_s, v_s, v_eps;

  double accel, nominal, end; /* drive ramp rad/s^2, rad/s, s */

  double ca;                    /* virtual-mass coefficient (0 when off) */
  int ecc_on;   double ecc_eps, ecc_theta;              /* m, rad */
  int lobes_on; int lobe_n; double lobe_a, lobe_phase;  /* -, m, rad */
  int ekman_on; double omega_ref;                        /* rad/s */
  int bushing_on; double k2, c2;                         /* N/m, N s/m */
  double contact_k, contact_c;                           /* N/m, N s/m */
  int corr_family; double corr_c[AB_CORR_MAX_TERMS];     /* correction.c: units per family */
  const struct mdl_extra_force *extra;                    /* test-only hook, or NULL */
} mdl_params;

/* What an extra force sees of the state at one instant. */
typedef struct mdl_extra_state {
  double t, phi, omega, alpha;       /* drive */
  int n_balls;
  const double *psi, *ball_speed;    /* per ball: rad, rad/s (absolute) */
  const double *fluid_speed;         /* per race, rad/s */
  double x, y, vx, vy;               /* rotor centre, fixed frame, m and m/s */
} mdl_extra_state;

/* A force the model does not know of, added by tests: the diagnosis's proof
 * that it recognises physics outside its library. Not a design key. fn adds
 * the tangential force on each ball (N), the force on the rotor in the
 * fixed frame (N) and the torque on each fluid ring (N m). */
typedef struct mdl_extra_force {
  void (*fn)(void *user, const mdl_params *p, const mdl_extra_state *s, double *ball_force_n,
             double *rotor_force_n /* x, y */, double *fluid_torque_n_m);
  void *user;
} mdl_extra_force;

/* Build p from design values (indexed by key id). The table, if the law is
 * table, must outlive p. Returns 0, or -1 with a reason in err. */
/* psi at t = 0 of every ball as recorded, from the mark (start_psi -
 * mark_offset; start_psi: AB_MAX_BALLS entries), as
 * mdl_params_build places them; returns the number of balls, or -1 when
 * ball.count and ball.races do not fit. Needs no drag table. */
int mdl_start_psi(const double *value, double *start_psi);
int mdl_params_build(const double *value, const mdl_drag_table *table, mdl_params *p,
                     char *err, size_t errlen);

/* Balancing capacity sum m_e R_b over the unbalance m_u r_u (INFINITY
 * without unbalance): below 1 the balls cannot cancel it. */
double mdl_capacity_ratio(const mdl_params *p);
/* Steady whirl amplitude of the Jeffcott rotor without balls at speed
 * omega (rad/s): m_u r_u omega^2 / |k - M_tot omega^2 + i c omega|, m. */
double mdl_unbalanced_amplitude(const mdl_params *p, double omega);

#endif
