/* params.c -- design values (units in key names) to SI model parameters. */
#include "params.h"

#include <stdio.h>
#include <string.h>

/* Per-ball value: balls.K.field if set, else the ball.* default. */
static double ball_value(const double *value, int k, int field, double fallback) {
  double v = value[AB_KEY_BALL_FIELD(k, field)];
  return isnan(v) ? fallback : v;
}

static void build_balls(const double *value, mdl_params *p) {
  double rho_b = value[AB_KEY_BALL_DENSITY];
  double mass_g = value[AB_KEY_BALL_MASS];
  double d_mm = value[AB_KEY_BALL_DIAMETER];
  if (isnan(d_mm)) d_mm = 1e3 * cbrt(6.0 * mass_g * 1e-3 / (M_PI * rho_b));
  double R_mm = value[AB_KEY_BALL_TRACK_RADIUS];
  double spacing = value[AB_KEY_BALL_SPACING];
  if (isnan(spacing)) spacing = 2.0 * asin(fmin(1.0, 0.5 * d_mm / R_mm)) * 1.0001;
  int rolls = p->friction_model == AB_FRICTION_ROLLING ||
              p->friction_model == AB_FRICTION_STATIC_ROLLING;
  for (int k = 0; k < p->n_balls; k++) {
    mdl_ball *b = &p->ball[k];
    int race = (int)ball_value(value, k, 4, k % p->n_races);
    int index_in_race = k / p->n_races;
    b->m_b = 1e-3 * ball_value(value, k, 0, mass_g);
    b->d = 1e-3 * ball_value(value, k, 1, d_mm);
    b->R = 1e-3 * ball_value(value, k, 2, R_mm);
    b->V = M_PI * b->d * b->d * b->d / 6.0;
    b->area = M_PI * b->d * b->d / 4.0;
    /* docs/model.md: m_e = (rho_b - rho_fl) V with the design's ball density,
     * even where the given mass implies a slightly different one. */
    b->m_e = (rho_b - p->rho_fl) * b->V;
    b->i_star = rolls ? 0.4 * b->m_b : 0.0;
    b->start_psi = ball_value(value, k, 3, value[AB_KEY_BALL_START_PSI] + index_in_race * spacing);
    b->race = race;
  }
}

static void build_races(const double *value, mdl_params *p) {
  double V_fl = 1e-6 * value[AB_KEY_FLUID_VOLUME];
  double beta = value[AB_KEY_FLUID_BETA];
  for (int j = 0; j < p->n_races; j++) {
    double R_sum = 0;
    int count = 0;
    for (int k = 0; k < p->n_balls; k++)
      if (p->ball[k].race == j) R_sum += p->ball[k].R, count++;
    mdl_race *r = &p->race[j];
    r->R = count ? R_sum / count : p->ball[0].R;
    r->m_fl = p->rho_fl * V_fl / p->n_races;
    r->J_fl = r->m_fl * r->R * r->R;
    /* Fluid and beta are shared equally, which keeps each ring's spin-up
     * time J_fl / beta that of the single-race design. */
    r->beta = beta / p->n_races;
  }
}

int mdl_start_psi(const double *value, double *start_psi) {
  mdl_params p;
  memset(&p, 0, sizeof p);
  p.n_balls = (int)value[AB_KEY_BALL_COUNT];
  p.n_races = (int)value[AB_KEY_BALL_RACES];
  if (p.n_balls < 1 || p.n_balls > AB_MAX_BALLS || p.n_races < 1 || p.n_races > p.n_balls) return -1;
  p.rho_fl = value[AB_KEY_FLUID_DENSITY];
  build_balls(value, &p);
  for (int k = 0; k < p.n_balls; k++) start_psi[k] = p.ball[k].start_psi - value[AB_KEY_ROTOR_MARK_OFFSET];
  return p.n_balls;
}

int mdl_params_build(const double *value, const mdl_drag_table *table, mdl_params *p,
                     char *err, size_t errlen) {
  memset(p, 0, sizeof *p);
  p->n_balls = (int)value[AB_KEY_BALL_COUNT];
  p->n_races = (int)value[AB_KEY_BALL_RACES];
  if (p->n_balls < 1 || p->n_balls > AB_MAX_BALLS || p->n_races < 1 || p->n_races > p->n_balls) {
    snprintf(err, errlen, "ball.count %d and ball.races %d do not fit", p->n_balls, p->n_races);
    return -1;
  }
  p->rho_fl = value[AB_KEY_FLUID_DENSITY];
  p->nu = 1e-6 * value[AB_KEY_FLUID_VISCOSITY];
  p->friction_model = (int)value[AB_KEY_FRICTION_MODEL];
  build_balls(value, p);
  for (int k = 0; k < p->n_balls; k++) {
    if (p->ball[k].race < 0 || p->ball[k].race >= p->n_races) {
      snprintf(err, errlen, "balls.%d.race %d outside 0..%d", k, p->ball[k].race, p->n_races - 1);
      return -1;
    }
    if (p->ball[k].m_e <= 0) {
      snprintf(err, errlen, "ball %d: fluid density %g kg/m^3 is not below the ball's %g kg/m^3",
               k, p->rho_fl, p->ball[k].m_b / p->ball[k].V);
      return -1;
    }
  }
  build_races(value, p);

  p->M_r = value[AB_KEY_ROTOR_MASS];
  p->unbalance = 1e-6 * value[AB_KEY_ROTOR_UNBALANCE];
  p->mark_offset = value[AB_KEY_ROTOR_MARK_OFFSET];
  p->M_tot = p->M_r;
  for (int j = 0; j < p->n_races; j++) p->M_tot += p->race[j].m_fl;
  for (int k = 0; k < p->n_balls; k++) p->M_tot += p->ball[k].m_b;
  p->k = value[AB_KEY_ROTOR_STIFFNESS];
  if (isnan(p->k)) {
    double w1 = value[AB_KEY_ROTOR_NATFREQ];
    if (isnan(w1)) {
      snprintf(err, errlen, "give rotor.natural_frequency_rad_s or rotor.stiffness_n_m");
      return -1;
    }
    p->k = p->M_tot * w1 * w1;
  }
  p->c = value[AB_KEY_ROTOR_DAMPING];
  if (isnan(p->c)) p->c = 2.0 * value[AB_KEY_ROTOR_DAMPING_RATIO] * sqrt(p->k * p->M_tot);

  p->drag_law = (int)value[AB_KEY_DRAG_LAW];
  p->cd = value[AB_KEY_DRAG_CD];
  p->kappa0 = value[AB_KEY_DRAG_KAPPA0];
  p->kappa_inf = value[AB_KEY_DRAG_KAPPA_INF];
  p->re_t = value[AB_KEY_DRAG_RE_T];
  if (p->drag_law == AB_DRAG_TABLE) {
    if (!table || table->n < 2) {
      snprintf(err, errlen, "drag.law is table but no drag table is loaded");
      return -1;
    }
    p->table = *table;
  }

  p->mu = value[AB_KEY_FRICTION_MU];
  p->mu_r = value[AB_KEY_FRICTION_MU_R];
  p->mu_s = value[AB_KEY_FRICTION_MU_S];
  p->v_s = value[AB_KEY_FRICTION_V_S];
  p->v_eps = value[AB_KEY_FRICTION_V_EPS];

  p->accel = value[AB_KEY_DRIVE_ACCEL];
  p->nominal = value[AB_KEY_DRIVE_NOMINAL];
  p->end = value[AB_KEY_DRIVE_END];

  p->ca = value[AB_KEY_VM_ON] != 0 ? value[AB_KEY_VM_CA] : 0.0;
  p->ecc_on = value[AB_KEY_ECC_ON] != 0;
  p->ecc_eps = 1e-6 * value[AB_KEY_ECC_EPS];
  p->ecc_theta = value[AB_KEY_ECC_THETA];
  p->lobes_on = value[AB_KEY_LOBES_ON] != 0;
  p->lobe_n = (int)value[AB_KEY_LOBES_ORDER];
  p->lobe_a = 1e-6 * value[AB_KEY_LOBES_AMP];
  p->lobe_phase = value[AB_KEY_LOBES_PHASE];
  p->corr_family = (int)value[AB_KEY_CORR_FAMILY];
  for (int j = 0; j < AB_CORR_MAX_TERMS; j++) p->corr_c[j] = value[AB_KEY_CORR_C0 + j];
  p->extra = NULL;
  p->ekman_on = value[AB_KEY_EKMAN_ON] != 0;
  p->omega_ref = value[AB_KEY_EKMAN_OMEGA_REF];
  if (isnan(p->omega_ref)) p->omega_ref = p->nominal;
  p->bushing_on = value[AB_KEY_BUSH_ON] != 0;
  p->k2 = value[AB_KEY_BUSH_K2];
  p->c2 = value[AB_KEY_BUSH_C2];
  p->contact_k = value[AB_KEY_BALL_CONTACT_STIFFNESS];
  p->contact_c = value[AB_KEY_BALL_CONTACT_DAMPING];
  return 0;
}

double mdl_capacity_ratio(const mdl_params *p) {
  double capacity = 0;
  for (int k = 0; k < p->n_balls; k++) capacity += p->ball[k].m_e * p->ball[k].R;
  return p->unbalance > 0 ? capacity / p->unbalance : INFINITY;
}

double mdl_unbalanced_amplitude(const mdl_params *p, double omega) {
  double w2 = omega * omega;
  return p->unbalance * w2 / hypot(p->k - p->M_tot * w2, p->c * omega);
}
