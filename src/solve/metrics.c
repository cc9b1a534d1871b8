/* metrics.c -- the summary quantities of docs/model.md §5 from a run's samples. */
#include "sim_impl.h"

#define RESIDUAL_WINDOW_S 2.0 /* docs/model.md §5: peak over the last 2 s */

/* Ideal balancing angle of the balls' resultant is pi (opposite the
 * unbalance); the positioning error is the resultant's angle minus pi. */
static double positioning_error(const ab_sim *sim, size_t last) {
  const mdl_params *p = &sim->params;
  double sx = 0, sy = 0;
  for (int k = 0; k < p->n_balls; k++) {
    double psi = sim->ball_psi[(size_t)k * sim->n_out + last] + p->mark_offset; /* from the unbalance */
    double cap = p->ball[k].m_e * p->ball[k].R;
    sx += cap * cos(psi), sy += cap * sin(psi);
  }
  return remainder(atan2(sy, sx) - M_PI, 2.0 * M_PI);
}

#define SYNC_BAND 0.01 /* docs/model.md §5: 1 % of nominal speed */

/* The last time after t_nominal the ball speed is outside the band: the
 * last sample outside, interpolated linearly to the band edge toward the
 * next sample (inside). NAN if it never leaves the band after t_nominal. */
static double last_crossing(const double *t, const double *speed, size_t n, double t_nominal,
                            double omega_n) {
  double band = SYNC_BAND * omega_n;
  size_t last_out = n;
  for (size_t i = 0; i < n; i++)
    if (t[i] >= t_nominal - 1e-12 && fabs(speed[i] - omega_n) > band) last_out = i;
  if (last_out == n) return NAN;
  if (last_out + 1 >= n) return t[n - 1];
  double a = fabs(speed[last_out] - omega_n) - band, b = fabs(speed[last_out + 1] - omega_n) - band;
  double w = a / (a - b); /* a > 0 >= b */
  return t[last_out] + w * (t[last_out + 1] - t[last_out]);
}

void sim_compute_metrics(ab_sim *sim, double t_nominal) {
  ab_metrics *m = &sim->metrics;
  size_t n = sim->n_out, last = n - 1;
  const double *t = sim->col[AB_COL_T], *amp = sim->col[AB_COL_AMPLITUDE];
  double t_end = t[last], omega_n = sim->params.nominal;

  m->t_nominal_s = t_nominal;
  m->peak_amplitude_m = 0;
  m->residual_amplitude_m = 0;
  for (size_t i = 0; i < n; i++) {
    if (t[i] <= t_nominal + 1e-12 && amp[i] > m->peak_amplitude_m) m->peak_amplitude_m = amp[i];
    if (t[i] >= t_end - RESIDUAL_WINDOW_S - 1e-12 && amp[i] > m->residual_amplitude_m)
      m->residual_amplitude_m = amp[i];
  }
  /* Delta t: the last band crossing of any ball after nominal speed.
   * Outside the band at the end means never synchronised: report the
   * whole remaining time. */
  m->synchronised = 1;
  double crossing = NAN;
  for (int k = 0; k < sim->params.n_balls; k++) {
    const double *speed = sim->ball_speed + (size_t)k * n;
    if (!(fabs(speed[last] - omega_n) <= SYNC_BAND * omega_n)) m->synchronised = 0;
    double c = last_crossing(t, speed, n, t_nominal, omega_n);
    if (!isnan(c) && (isnan(crossing) || c > crossing)) crossing = c;
  }
  if (!m->synchronised || t_nominal >= t_end) m->sync_delay_s = t_end - t_nominal;
  else if (isnan(crossing)) m->sync_delay_s = 0;
  else m->sync_delay_s = crossing - t_nominal;
  if (m->sync_delay_s < 0) m->sync_delay_s = 0;
  m->positioning_error_rad = positioning_error(sim, last);
  m->v_eps_m_s = sim->params.v_eps;
  m->capacity_ratio = mdl_capacity_ratio(&sim->params);
  m->unbalanced_amplitude_m = mdl_unbalanced_amplitude(&sim->params, omega_n);
  m->balanced = m->synchronised &&
                m->residual_amplitude_m < AB_BALANCED_FRACTION * m->unbalanced_amplitude_m;
}
