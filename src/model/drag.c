/* drag.c -- C_D(Re) laws: constant, free sphere (Morrison 2013), the wall
 * contact stand-in, and a measured table interpolated in log-log.
 *
 * Each law is split into a Stokes part K/Re and a remainder, so that
 * |v| C_D = K nu / d + |v| * remainder stays smooth through v = 0, where the
 * ball and the fluid move together for long stretches of a run-up.
 */
#include "drag.h"

#include "autobal.h"

/* Morrison's curve without its 24/Re Stokes term. Both powers of Re come
 * from one logarithm (exp of a multiple of ln Re): two pow calls were 9 %
 * of a run-up's instructions, one log and two exp are ~60 % of that. At
 * Re = 0 ln Re = -inf and both powers are 0, as pow gives them. */
static double morrison_remainder(double re) {
  double ln_re = log(re);
  double term_a = 2.6 * (re / 5.0) / (1.0 + exp(1.52 * (ln_re - log(5.0))));
  /* 0.411 x^-7.94 / (1 + x^-8) rewritten as 0.411 x^0.06 / (x^8 + 1): the
   * original form overflows and is 0/0-prone for small Re. */
  double x = re / 263000.0;
  double x2 = x * x, x4 = x2 * x2;
  double term_b = 0.411 * exp(0.06 * (ln_re - log(263000.0))) / (x4 * x4 + 1.0);
  double term_c = 0.25 * (re / 1e6) / (1.0 + re / 1e6);
  return term_a + term_b + term_c;
}

double ab_cd_morrison(double re) { return 24.0 / re + morrison_remainder(re); }

static double wall_factor(double re, double kappa0, double kappa_inf, double re_t) {
  return kappa_inf + (kappa0 - kappa_inf) / (1.0 + re / re_t);
}

double ab_cd_wall(double re, double kappa0, double kappa_inf, double re_t) {
  return ab_cd_morrison(re) * wall_factor(re, kappa0, kappa_inf, re_t);
}

/* Linear interpolation of ln C_D over ln Re, clamped at both ends. */
static double table_cd(const mdl_drag_table *t, double re) {
  double x = log(fmax(re, 1e-300));
  if (x <= t->log_re[0]) return exp(t->log_cd[0]);
  if (x >= t->log_re[t->n - 1]) return exp(t->log_cd[t->n - 1]);
  int lo = 0, hi = t->n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (t->log_re[mid] <= x) lo = mid; else hi = mid;
  }
  double w = (x - t->log_re[lo]) / (t->log_re[hi] - t->log_re[lo]);
  return exp(t->log_cd[lo] + w * (t->log_cd[hi] - t->log_cd[lo]));
}

double drag_cd(const mdl_params *p, double re) {
  switch (p->drag_law) {
  case AB_DRAG_CONSTANT: return p->cd;
  case AB_DRAG_MORRISON: return ab_cd_morrison(re);
  case AB_DRAG_WALL: return ab_cd_wall(re, p->kappa0, p->kappa_inf, p->re_t);
  case AB_DRAG_TABLE: return table_cd(&p->table, re);
  }
  return NAN;
}

double drag_speed_times_cd(const mdl_params *p, double speed, double d) {
  double re = speed * d / p->nu;
  double stokes = 24.0 * p->nu / d; /* |v| * 24/Re */
  switch (p->drag_law) {
  case AB_DRAG_CONSTANT: return speed * p->cd;
  case AB_DRAG_MORRISON: return stokes + speed * morrison_remainder(re);
  case AB_DRAG_WALL:
    return wall_factor(re, p->kappa0, p->kappa_inf, p->re_t) *
           (stokes + speed * morrison_remainder(re));
  case AB_DRAG_TABLE: return speed * table_cd(&p->table, re);
  }
  return NAN;
}

double drag_force(const mdl_params *p, const mdl_ball *b, double v) {
  return 0.5 * p->rho_fl * b->area * drag_speed_times_cd(p, fabs(v), b->d) * v;
}
