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
 * The rotor's two rows have M_tot on the diagonal and nothing else of the
 * rotor, so they are eliminated first: u'' + i v'' = (F - sum i m_e R
 * e^{i psi} phi_b'') / M_tot, and ball row k gains
 *   -(m_app,k / M_tot) sum_l m_e,l R_l cos(psi_l - psi_k) phi_b,l''
 * on the left and -(m_app,k / M_tot) Im(F e^{-i psi_k}) on the right
 * (m_app = m_b - rho V, F the rotor rows' right-hand side). What is left is (nb + nr)-square, 2 x 2 for one
 * ball, solved by LU with partial pivoting (linsolve.c). M_tot is the
 * largest mass of the system, so this pivot is the one partial pivoting
 * of the full matrix would take, and the correction m_app m_e R / M_tot is
 * smaller than the ball row's own diagonal (m_b + ...) R: no cancellation.
 * Against LU of the full 4 x 4 matrix: 13 % fewer instructions per run-up.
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
  /* the state is psi from the mark, as recorded; the physics adds the
   * mark's offset back (begin_instant) */
  for (int k = 0; k < p->n_balls; k++) y[mdl_psi_index(k)] = p->ball[k].start_psi - p->mark_offset;
}

/* The test-only extra force (params.h): per-ball and per-race terms, and
 * the rotor's, turned into the rotor-fixed frame. */
static double complex extra_forces(const mdl_params *p, double t, double phi, double omega, double alpha,
                                   const double *y, double *ball, double *fluid) {
  double psi[AB_MAX_BALLS], speed[AB_MAX_BALLS], fluid_speed[AB_MAX_BALLS];
  for (int k = 0; k < p->n_balls; k++)
    psi[k] = y[mdl_psi_index(k)] + p->mark_offset, speed[k] = y[mdl_ball_speed_index(k)];
  for (int j = 0; j < p->n_races; j++) fluid_speed[j] = y[mdl_fluid_index(p, j)];
  double complex turn = cexp(I * phi), w = y[0] + I * y[1], w_dot = y[2] + I * y[3];
  double complex z = w * turn, z_dot = (w_dot + I * omega * w) * turn;
  mdl_extra_state st = {t, phi, omega, alpha, p->n_balls, psi, speed, fluid_speed,
                        creal(z), cimag(z), creal(z_dot), cimag(z_dot)};
  double rotor[2] = {0, 0};
  p->extra->fn(p->extra->user, p, &st, ball, rotor, fluid);
  return (rotor[0] + I * rotor[1]) * conj(turn);
}

/* One instant: the drive, the rotor's state and the balls' angles. */
typedef struct instant {
  double t, phi, omega, alpha;
  double complex w, w_dot, sigma;
  double complex accel_race; /* known part of the race centre's fixed-frame acceleration, rotor frame */
  double complex force;      /* right-hand side of the rotor's rows (complex: u + i v) */
  double psi[AB_MAX_BALLS], speed[AB_MAX_BALLS], cos_psi[AB_MAX_BALLS], sin_psi[AB_MAX_BALLS];
} instant;

/* The reduced system: phi_b''[k] at k, phi_fl''[j] at nb + j, row-major. */
typedef struct reduced {
  int n;
  double m[4 * AB_MAX_BALLS * AB_MAX_BALLS];
  double b[2 * AB_MAX_BALLS];
  int piv[2 * AB_MAX_BALLS];
} reduced;

static inline double *entry(reduced *r, int row, int col) { return &r->m[row * r->n + col]; }

/* The instant's drive, rotor terms and ball angles; force gets everything
 * but the balls' centrifugal terms (ball_rows adds those). */
static void begin_instant(const mdl_params *p, const mdl_drive *drive, double t, const double *y,
                          double *extra_ball, double *extra_fluid, instant *in) {
  in->t = t;
  mdl_drive_eval(drive, t, &in->phi, &in->omega, &in->alpha);
  double omega = in->omega, alpha = in->alpha;
  in->w = y[0] + I * y[1], in->w_dot = y[2] + I * y[3];
  in->sigma = p->bushing_on ? y[mdl_bushing_index(p)] + I * y[mdl_bushing_index(p) + 1] : 0;
  /* Known part of the rotor centre's fixed-frame acceleration, rotor frame. */
  double complex accel_known = 2.0 * I * omega * in->w_dot + I * alpha * in->w - omega * omega * in->w;
  /* The balls ride on the race centre: add the eccentricity's acceleration. */
  in->accel_race = accel_known + race_eccentricity_accel(p, omega, alpha);
  in->force = rotor_unbalance_force(p, omega, alpha) + race_eccentricity_force(p, omega, alpha) -
              rotor_support_force(p, in->w, in->w_dot, in->sigma, omega) - p->M_tot * accel_known +
              corr_rotor_force(p, t, in->w, in->w_dot, in->phi, omega, alpha);
  for (int k = 0; k < p->n_balls; k++) {
    in->psi[k] = y[mdl_psi_index(k)] + p->mark_offset; /* from the unbalance */
    in->speed[k] = y[mdl_ball_speed_index(k)];
    in->cos_psi[k] = cos(in->psi[k]);
    in->sin_psi[k] = sin(in->psi[k]);
  }
  if (p->extra) in->force += extra_forces(p, t, in->phi, omega, alpha, y, extra_ball, extra_fluid);
}

/* Fluid rows, then ball rows with their drag and their reaction on the
 * fluid and the rotor (before the rotor is eliminated). */
static void assemble(const mdl_params *p, const double *y, instant *in, const double *extra_ball,
                     const double *extra_fluid, reduced *r, double *drag, double *vrel) {
  const int nb = p->n_balls;
  r->n = nb + p->n_races;
  memset(r->m, 0, sizeof(double) * (size_t)(r->n * r->n));
  for (int j = 0; j < p->n_races; j++) {
    const mdl_race *race = &p->race[j];
    *entry(r, nb + j, nb + j) = race->J_fl;
    double fluid_speed = y[mdl_fluid_index(p, j)];
    r->b[nb + j] = fluid_spinup_torque(p, race, in->omega, fluid_speed) * corr_beta_factor(p, in->t, in->omega) +
                   corr_fluid_torque(p, race, in->omega - fluid_speed) + extra_fluid[j];
  }
  double other[AB_MAX_BALLS] = {0};
  if (nb > 1) ball_contact_forces(p, in->psi, in->speed, other);
  for (int k = 0; k < nb; k++) {
    const mdl_ball *b = &p->ball[k];
    int frow = nb + b->race;
    double c = in->cos_psi[k], sn = in->sin_psi[k], rho_V = p->rho_fl * b->V;
    double added = p->ca * rho_V; /* virtual mass, kg (0 when the effect is off) */
    in->force += b->m_e * b->R * in->speed[k] * in->speed[k] * (c + I * sn); /* centrifugal */
    *entry(r, k, k) = (b->m_b + added + b->i_star) * b->R;
    *entry(r, k, frow) = -(rho_V + added) * b->R;
    vrel[k] = b->R * (y[mdl_fluid_index(p, b->race)] - in->speed[k]);
    drag[k] = drag_force(p, b, vrel[k]) + corr_drag_force(p, b, vrel[k]);
    double a_t_known = cimag(in->accel_race * (c - I * sn));
    r->b[k] = drag[k] + other[k] + race_lobes_force(p, b, in->psi[k], in->omega) + extra_ball[k] +
              corr_ball_force(p, b, in->t, in->phi, in->omega, in->psi[k]) +
              b->i_star * (b->R + 0.5 * b->d) * in->alpha - (b->m_b - rho_V) * a_t_known;
    /* fluid row: reaction of virtual mass and drag */
    double added_inertia = added * b->R * b->R;
    *entry(r, frow, frow) += added_inertia;
    *entry(r, frow, k) -= added_inertia;
    r->b[frow] -= b->R * drag[k];
  }
}

/* Eliminate u'', v'' from the ball rows (see the top). */
static void eliminate_rotor(const mdl_params *p, const instant *in, reduced *r) {
  for (int k = 0; k < p->n_balls; k++) {
    const mdl_ball *b = &p->ball[k];
    double f = (b->m_b - p->rho_fl * b->V) / p->M_tot;
    double c = in->cos_psi[k], sn = in->sin_psi[k];
    for (int l = 0; l < p->n_balls; l++) {
      double cos_lk = in->cos_psi[l] * c + in->sin_psi[l] * sn;
      *entry(r, k, l) -= f * p->ball[l].m_e * p->ball[l].R * cos_lk;
    }
    r->b[k] -= f * cimag(in->force * (c - I * sn));
  }
}

/* u'' + i v'' from the balls' accelerations. */
static double complex rotor_accel(const mdl_params *p, const instant *in, const double *acc) {
  double complex rows = in->force;
  for (int k = 0; k < p->n_balls; k++)
    rows -= p->ball[k].m_e * p->ball[k].R * acc[k] * (-in->sin_psi[k] + I * in->cos_psi[k]);
  return rows / p->M_tot;
}

/* Friction needs the normal load, which needs the accelerations: the load
 * of the frictionless solution acc, the friction added to the ball rows'
 * right-hand side b. Returns whether there is friction at all. */
static int add_friction(const mdl_params *p, const instant *in, const double *y, const double *acc,
                        double *b_rows, double *normal, double *friction) {
  int any = p->friction_model != AB_FRICTION_NONE || p->corr_family == AB_CORR_SLIP_RACE;
  double complex a_c = rotor_accel(p, in, acc) + in->accel_race;
  for (int k = 0; k < p->n_balls; k++) {
    const mdl_ball *b = &p->ball[k];
    double a_n = creal(a_c * (in->cos_psi[k] - I * in->sin_psi[k]));
    normal[k] = ball_normal_load(p, b, in->speed[k], y[mdl_fluid_index(p, b->race)], a_n, NULL);
    friction[k] = 0;
    if (any) {
      double v_slip = b->R * (in->speed[k] - in->omega);
      friction[k] = friction_force(p, normal[k], v_slip) + corr_friction_force(p, b, v_slip, normal[k]);
      b_rows[k] += friction[k];
    }
  }
  return any;
}

static void fill_aux(const mdl_params *p, const instant *in, const double *normal, const double *vrel,
                     const double *drag, const double *friction, mdl_aux *aux) {
  aux->phi = in->phi, aux->omega = in->omega, aux->alpha = in->alpha;
  for (int k = 0; k < p->n_balls; k++) {
    const mdl_ball *b = &p->ball[k];
    aux->normal[k] = normal[k];
    aux->re[k] = fabs(vrel[k]) * b->d / p->nu;
    aux->cd[k] = drag_cd(p, fmax(aux->re[k], 1e-6));
    aux->drag[k] = drag[k];
    aux->friction[k] = friction[k];
  }
}

int mdl_rhs(const mdl_params *p, const mdl_drive *drive, double t, const double *y,
            double *ydot, mdl_aux *aux) {
  const int nb = p->n_balls;
  double extra_ball[AB_MAX_BALLS] = {0}, extra_fluid[AB_MAX_BALLS] = {0};
  double drag[AB_MAX_BALLS], vrel[AB_MAX_BALLS], normal[AB_MAX_BALLS], friction[AB_MAX_BALLS];
  instant in;
  reduced r;
  begin_instant(p, drive, t, y, extra_ball, extra_fluid, &in);
  assemble(p, y, &in, extra_ball, extra_fluid, &r, drag, vrel);
  eliminate_rotor(p, &in, &r);
  if (lin_factor(r.n, r.m, r.piv) != 0) return 1;
  double acc[2 * AB_MAX_BALLS];
  memcpy(acc, r.b, sizeof(double) * (size_t)r.n);
  lin_solve(r.n, r.m, r.piv, acc);
  if (add_friction(p, &in, y, acc, r.b, normal, friction)) {
    memcpy(acc, r.b, sizeof(double) * (size_t)r.n);
    lin_solve(r.n, r.m, r.piv, acc);
  }
  double complex z_dd = rotor_accel(p, &in, acc);
  ydot[0] = y[2], ydot[1] = y[3];
  ydot[2] = creal(z_dd), ydot[3] = cimag(z_dd);
  for (int k = 0; k < nb; k++) {
    ydot[mdl_psi_index(k)] = in.speed[k] - in.omega;
    ydot[mdl_ball_speed_index(k)] = acc[k];
  }
  for (int j = 0; j < p->n_races; j++) ydot[mdl_fluid_index(p, j)] = acc[nb + j];
  if (p->bushing_on) {
    double complex rate = bushing_internal_rate(p, in.w, in.sigma, in.omega);
    ydot[mdl_bushing_index(p)] = creal(rate);
    ydot[mdl_bushing_index(p) + 1] = cimag(rate);
  }
  if (aux) fill_aux(p, &in, normal, vrel, drag, friction, aux);
  return 0;
}
