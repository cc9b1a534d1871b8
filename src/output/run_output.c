/* run_output.c -- CSV of a run and JSON of its metrics. */
#include "run_output.h"

#include "core/atomic_file.h"
#include "core/ctx.h"

/* Columns of ball i >= 1, named ball<i>_<suffix> (ball 0 has the plain
 * names), as a recording names ball<i>_angle_rad. */
static const struct {
  int column;
  const char *suffix;
} ball_cols[] = {{AB_COL_BALL_ANGLE, "angle_rad"}, {AB_COL_BALL_SPEED, "speed_rad_s"},
                 {AB_COL_PSI, "psi_rad"},         {AB_COL_FLUID_SPEED, "fluid_speed_rad_s"},
                 {AB_COL_RE, "re"},               {AB_COL_CD, "cd"},
                 {AB_COL_NORMAL, "normal_force_n"}};
#define N_BALL_COLS ((int)(sizeof ball_cols / sizeof ball_cols[0]))

int io_run_csv_text(ab_ctx *ctx, const ab_sim *sim, ab_buf *out) {
  size_t n = ab_sim_n_samples(sim);
  if (n == 0) return ab_fail(ctx, AB_ERR_ARG, "nothing simulated to write");
  int nb = ab_sim_n_balls(sim);
  ab_buf b = *out;
  for (int c = 0; c < AB_N_COLUMNS; c++) ab_buf_printf(&b, "%s%s", c ? "," : "", ab_column_name(c));
  for (int k = 1; k < nb; k++)
    for (int q = 0; q < N_BALL_COLS; q++) ab_buf_printf(&b, ",ball%d_%s", k, ball_cols[q].suffix);
  ab_buf_printf(&b, "\n");
  for (size_t i = 0; i < n; i++) {
    for (int c = 0; c < AB_N_COLUMNS; c++)
      ab_buf_printf(&b, c ? ",%.9g" : "%.6f", ab_sim_column(sim, c)[i]);
    for (int k = 1; k < nb; k++)
      for (int q = 0; q < N_BALL_COLS; q++)
        ab_buf_printf(&b, ",%.9g", ab_sim_ball_column(sim, k, ball_cols[q].column)[i]);
    if (ab_buf_printf(&b, "\n") != AB_OK) {
      *out = b;
      return ab_fail(ctx, AB_ERR_NOMEM, "CSV text of %zu samples", n);
    }
  }
  *out = b;
  return AB_OK;
}

int io_write_run_csv(ab_ctx *ctx, const ab_sim *sim, const char *path) {
  ab_buf b = {0};
  int status = io_run_csv_text(ctx, sim, &b);
  if (status == AB_OK) status = ab_file_write_atomic(ctx, path, b.p, b.len);
  ab_buf_free(&b);
  return status;
}

void io_json_metrics(json_writer *w, const ab_metrics *m) {
  json_number(w, "sync_delay_s", m->sync_delay_s);
  json_bool(w, "synchronised", m->synchronised);
  json_number(w, "t_nominal_s", m->t_nominal_s);
  json_number(w, "peak_amplitude_m", m->peak_amplitude_m);
  json_number(w, "residual_amplitude_m", m->residual_amplitude_m);
  json_number(w, "positioning_error_rad", m->positioning_error_rad);
  json_int(w, "steps", m->steps);
  json_int(w, "rhs_evals", m->rhs_evals);
  json_int(w, "jac_evals", m->jac_evals);
  json_int(w, "newton_iters", m->newton_iters);
  json_int(w, "error_test_fails", m->error_test_fails);
  json_number(w, "wall_time_s", m->wall_time_s);
  json_number(w, "friction_v_eps_m_s", m->v_eps_m_s);
  json_number(w, "capacity_ratio", m->capacity_ratio);
  json_number(w, "unbalanced_amplitude_m", m->unbalanced_amplitude_m);
  json_bool(w, "balanced", m->balanced);
  json_number(w, "balanced_fraction", AB_BALANCED_FRACTION);
}
