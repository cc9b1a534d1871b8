/* dynamics.c -- assembles and solves docs/model.md §2 at one instant.
 *
 * Unknowns a = (u'', v'', phi_b''[k], phi_fl''[j]). With z = x + i y =
 * w e^{i phi_R}, the fixed-frame acceleration of the rotor centre is
 * z'' e^{-i phi_R} = (u'' + i v'') + A, A = 2 i Omega w' + i alpha w - Omega^2 w,
 * and everything the balls see is that (plus the race eccentricity's part)
 * turned by e^{-i psi}. Rows (the equations of docs/model.md §2, rotor frame):
 *   rotor:  M_tot (u''+iv'') + i sum m_e R e^{i psi} phi_b'' = F_u + sum m_e R omega_b^2 e^{i psi}
 *                                                       - support - M_tot A
 *   ball:   (m_b + C_A rho V + I*) R phi_b'' - (1 + C_A) rho V R phi_fl''
 *           + m_e Im((u''+iv'') e^{-i psi}) = F_D + F_f + F_other + I* (R + d/2) alpha
 *                                             - m_e Im(A_c e^{-i psi})
 *   fluid:  (J_fl + sum C_A rho V R^2) phi_fl'' - sum C_A rho V R^2 phi_b''
 *           = beta (Omega - omega_fl) - sum R F_D
 */
#include "dynamics.h"

#include <complex.h>
#include <string.h>

#include "ball.h"
#include "correction.h"
#include "drag.h"
#include "fluid.h"
#include "friction.h"
#include "linsolve.h"
#include "rotor.h"

int mdl_state_size(const mdl_params *p) {
  return 4 + 2 * p->n_balls + p->n_races + (p->bushing_on ? 2 : 0);
}

void mdl_initial_state(const mdl_params *p, double *y) {
  memset(y, 0, sizeof(double) * (size_t)mdl_state_size(p));
  for (int k = 0; k < p->n_balls; k++) y[mdl_psi_index(k)] = p->ball[k].start_psi;
}

/* The system's size and a row-major matrix with its right-hand side. */
typedef struct system {
  int n;
  double m[32 * 32];
  double b[32];
} system_t;

static inline double *entry(system_t *s, int row, int col) { return &s->m[row * s->n + col]; }

/* The test-only extra force (params.h): per-ball and per-race terms, and
 * the rotor's, turned into the rotor-fixed frame. */
static double complex extra_forces(const mdl_params *p, double t, double phi, double omega, double alpha,
                                   const double *y, double *ball, double *fluid) {
  double psi[AB_MAX_BALLS], speed[AB_MAX_BALLS], fluid_speed[AB_MAX_BALLS];
  for (int k = 0; k < p->n_balls; k++) psi[k] = y[mdl_psi_index(k)], speed[k] = y[mdl_ball_speed_index(k)];
  for (int j = 0; j < p->n_races; j++) fluid_speed[j] = y[mdl_fluid_index(p, j)];
  double complex turn = cexp(I * phi), w = y[0] + I * y[1], w_dot = y[2] + I * y[3];
  double complex z = w * turn, z_dot = (w_dot + I * omega * w) * turn;
  mdl_extra_state st = {t, phi, omega, alpha, p->n_balls, psi, speed, fluid_speed,
                        creal(z), cimag(z), creal(z_dot), cimag(z_dot)};
  double rotor[2] = {0, 0};
  p->extra->fn(p->extra->user, p, &st, ball, rotor, fluid);
  return (rotor[0] + I * rotor[1]) * conj(turn);
}

int mdl_rhs(const mdl_params *p, const mdl_drive *drive, double t, const double *y,
            double *ydot, mdl_aux *aux) {
  const int nb = p->n_balls, nr = p->n_races;
  double phi, omega, alpha;
  mdl_drive_eval(drive, t, &phi, &omega, &alpha);

  double complex w = y[0] + I * y[1], w_dot = y[2] + I * y[3];
  double complex sigma = 0;
  if (p->bushing_on) sigma = y[mdl_bushing_index(p)] + I * y[mdl_bushing_index(p) + 1];
  /* Known part of the rotor centre's fixed-frame acceleration, rotor frame. */
  double complex accel_known = 2.0 * I * omega * w_dot + I * alpha * w - omega * omega * w;
  /* The balls ride on the race centre: add the eccentricity's acceleration. */
  double complex accel_race = accel_known + race_eccentricity_accel(p, omega, alpha);

  system_t s;
  s.n = 2 + nb + nr;
  memset(s.m, 0, sizeof(double) * (size_t)(s.n * s.n));

  double complex rotor_force = rotor_unbalance_force(p, omega, alpha) +
                               race_eccentricity_force(p, omega, alpha) -
                               rotor_support_force(p, w, w_dot, sigma, omega) -
                               p->M_tot * accel_known;
  rotor_force += corr_rotor_force(p, w, w_dot, phi, omega);
  double extra_ball[AB_MAX_BALLS] = {0}, extra_fluid[AB_MAX_BALLS] = {0};
  if (p->extra) rotor_force += extra_forces(p, t, phi, omega, alpha, y, extra_ball, extra_fluid);
  *entry(&s, 0, 0) = p->M_tot;
  *entry(&s, 1, 1) = p->M_tot;

  double psi[AB_MAX_BALLS], speed[AB_MAX_BALLS], other[AB_MAX_BALLS] = {0};
  double drag[AB_MAX_BALLS], vrel[AB_MAX_BALLS];
  for (int k = 0; k < nb; k++) {
    psi[k] = y[mdl_psi_index(k)];
    speed[k] = y[mdl_ball_speed_index(k)];
  }
  if (nb > 1) ball_contact_forces(p, psi, speed, other);

  for (int j = 0; j < nr; j++) {
    const mdl_race *r = &p->race[j];
    int row = 2 + nb + j;
    double omega_fl = y[mdl_fluid_index(p, j)];
    *entry(&s, row, row) = r->J_fl;
    s.b[row] = fluid_spinup_torque(p, r, omega, omega_fl) * corr_beta_factor(p, t, omega) + extra_fluid[j];
  }

  for (int k = 0; k < nb; k++) {
    const mdl_ball *b = &p->ball[k];
    int row = 2 + k, frow = 2 + nb + b->race;
    double omega_fl = y[mdl_fluid_index(p, b->race)];
    double c = cos(psi[k]), sn = sin(psi[k]);
    double rho_V = p->rho_fl * b->V;
    double added = p->ca * rho_V; /* virtual mass, kg (0 when the effect is off) */

    /* rotor rows: i m_e R e^{i psi} phi_b'' on the left, centrifugal on the right */
    *entry(&s, 0, row) = -b->m_e * b->R * sn;
    *entry(&s, 1, row) = b->m_e * b->R * c;
    rotor_force += b->m_e * b->R * speed[k] * speed[k] * (c + I * sn);

    /* ball row */
    *entry(&s, row, row) = (b->m_b + added + b->i_star) * b->R;
    *entry(&s, row, frow) = -(rho_V + added) * b->R;
    double m_apparent = b->m_b - rho_V; /* docs/model.md's (m_b - rho_fl V) */
    *entry(&s, row, 0) = -m_apparent * sn;
    *entry(&s, row, 1) = m_apparent * c;
    vrel[k] = b->R * (omega_fl - speed[k]);
    drag[k] = drag_force(p, b, vrel[k]) + corr_drag_force(p, b, vrel[k]);
    double a_t_known = cimag(accel_race * (c - I * sn));
    s.b[row] = drag[k] + other[k] + race_lobes_force(p, b, psi[k], omega) + extra_ball[k] +
               corr_ball_force(p, b, t, phi, omega, psi[k]) +
               b->i_star * (b->R + 0.5 * b->d) * alpha - m_apparent * a_t_known;

    /* fluid row: reaction of virtual mass and drag */
    double added_inertia = added * b->R * b->R;
    *entry(&s, frow, frow) += added_inertia;
    *entry(&s, frow, row) -= added_inertia;
    s.b[frow] -= b->R * drag[k];
  }
  s.b[0] = creal(rotor_force);
  s.b[1] = cimag(rotor_force);

  int piv[32];
  if (lin_factor(s.n, s.m, piv) != 0) return 1;
  double acc[32];
  memcpy(acc, s.b, sizeof(double) * (size_t)s.n);
  lin_solve(s.n, s.m, piv, acc);

  /* Friction needs the normal load, which needs the accelerations: evaluate
   * the load from the frictionless solution, then solve again with it. */
  double normal[AB_MAX_BALLS], friction[AB_MAX_BALLS] = {0};
  int any_friction = p->friction_model != AB_FRICTION_NONE || p->corr_family == AB_CORR_SLIP_RACE;
  for (int k = 0; k < nb; k++) {
    const mdl_ball *b = &p->ball[k];
    double c = cos(psi[k]), sn = sin(psi[k]);
    double complex a_c = (acc[0] + I * acc[1]) + accel_race;
    double a_n = creal(a_c * (c - I * sn));
    normal[k] = ball_normal_load(p, b, speed[k], y[mdl_fluid_index(p, b->race)], a_n, NULL);
    if (any_friction) {
      double v_slip = b->R * (speed[k] - omega);
      friction[k] = friction_force(p, normal[k], v_slip) + corr_friction_force(p, b, v_slip);
      s.b[2 + k] += friction[k];
    }
  }
  if (any_friction) {
    memcpy(acc, s.b, sizeof(double) * (size_t)s.n);
    lin_solve(s.n, s.m, piv, acc);
  }

  ydot[0] = y[2];
  ydot[1] = y[3];
  ydot[2] = acc[0];
  ydot[3] = acc[1];
  for (int k = 0; k < nb; k++) {
    ydot[mdl_psi_index(k)] = speed[k] - omega;
    ydot[mdl_ball_speed_index(k)] = acc[2 + k];
  }
  for (int j = 0; j < nr; j++) ydot[mdl_fluid_index(p, j)] = acc[2 + nb + j];
  if (p->bushing_on) {
    double complex rate = bushing_internal_rate(p, w, sigma, omega);
    ydot[mdl_bushing_index(p)] = creal(rate);
    ydot[mdl_bushing_index(p) + 1] = cimag(rate);
  }

  if (aux) {
    aux->phi = phi, aux->omega = omega, aux->alpha = alpha;
    for (int k = 0; k < nb; k++) {
      const mdl_ball *b = &p->ball[k];
      aux->normal[k] = normal[k];
      aux->re[k] = fabs(vrel[k]) * b->d / p->nu;
      aux->cd[k] = drag_cd(p, fmax(aux->re[k], 1e-6));
      aux->drag[k] = drag[k];
      aux->friction[k] = friction[k];
    }
  }
  return 0;
}
