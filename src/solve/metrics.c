/* metrics.c -- the summary quantities of MODEL.md §5 from a run's samples. */
#include "sim_impl.h"

#define RESIDUAL_WINDOW_S 2.0 /* MODEL.md §5: peak over the last 2 s */

/* Ideal balancing angle of the balls' resultant is pi (opposite the
 * unbalance); the positioning error is the resultant's angle minus pi. */
static double positioning_error(const ab_sim *sim, size_t last) {
  const mdl_params *p = &sim->params;
  double sx = 0, sy = 0;
  for (int k = 0; k < p->n_balls; k++) {
    double psi = sim->ball_psi[(size_t)k * sim->n_out + last];
    double cap = p->ball[k].m_e * p->ball[k].R;
    sx += cap * cos(psi), sy += cap * sin(psi);
  }
  return remainder(atan2(sy, sx) - M_PI, 2.0 * M_PI);
}

void sim_compute_metrics(ab_sim *sim, double t_nominal, double last_crossing) {
  ab_metrics *m = &sim->metrics;
  size_t n = sim->n_out, last = n - 1;
  const double *t = sim->col[AB_COL_T], *amp = sim->col[AB_COL_AMPLITUDE];
  const double *speed = sim->col[AB_COL_BALL_SPEED];
  double t_end = t[last], omega_n = sim->params.nominal;

  m->t_nominal_s = t_nominal;
  m->peak_amplitude_m = 0;
  m->residual_amplitude_m = 0;
  for (size_t i = 0; i < n; i++) {
    if (t[i] <= t_nominal + 1e-12 && amp[i] > m->peak_amplitude_m) m->peak_amplitude_m = amp[i];
    if (t[i] >= t_end - RESIDUAL_WINDOW_S - 1e-12 && amp[i] > m->residual_amplitude_m)
      m->residual_amplitude_m = amp[i];
  }
  /* Delta t: the last band crossing after nominal speed. Outside the band
   * at the end means never synchronised: report the whole remaining time. */
  m->synchronised = fabs(speed[last] - omega_n) <= 0.01 * omega_n;
  if (!m->synchronised || t_nominal >= t_end) m->sync_delay_s = t_end - t_nominal;
  else if (isnan(last_crossing)) m->sync_delay_s = 0;
  else m->sync_delay_s = last_crossing - t_nominal;
  if (m->sync_delay_s < 0) m->sync_delay_s = 0;
  m->positioning_error_rad = positioning_error(sim, last);
  m->v_eps_m_s = sim->params.v_eps;
}
