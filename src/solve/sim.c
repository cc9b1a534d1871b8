/* sim.c -- the ab_sim handle: creation from a design, options, results. */
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "model/drag.h"
#include "sim_impl.h"

static const char *const column_names[AB_N_COLUMNS] = {
#define AB_X_COL(name, label) label,
    AB_COLUMN_LIST(AB_X_COL)
#undef AB_X_COL
};

const char *ab_column_name(int column) {
  return column >= 0 && column < AB_N_COLUMNS ? column_names[column] : "?";
}

static void free_results(ab_sim *sim) {
  for (int c = 0; c < AB_N_COLUMNS; c++) free(sim->col[c]), sim->col[c] = NULL;
  free(sim->ball_psi), sim->ball_psi = NULL;
  free(sim->ball_speed), sim->ball_speed = NULL;
  free(sim->ball_extra), sim->ball_extra = NULL;
  free(sim->sens_psi), sim->sens_psi = NULL;
  free(sim->sens_speed), sim->sens_speed = NULL;
  sim->have_run = 0;
}

/* Uniform grid 0, dt, ..., end from the design. */
static int default_grid(ab_sim *sim) {
  double dt = sim->value[AB_KEY_SOLVER_OUTPUT_DT], end = sim->value[AB_KEY_DRIVE_END];
  size_t n = (size_t)floor(end / dt + 1e-9) + 1;
  double *t = malloc(n * sizeof *t);
  if (!t) return ab_fail(sim->ctx, AB_ERR_NOMEM, "output grid of %zu points", n);
  for (size_t i = 0; i < n; i++) t[i] = (double)i * dt;
  free(sim->t_out);
  sim->t_out = t;
  sim->n_out = n;
  sim->custom_grid = 0;
  sim->grid_end = end, sim->grid_dt = dt;
  return AB_OK;
}

/* The default grid follows drive.end_s and solver.output_dt_s, however they
 * were set (ab_sim_update or ab_sim_set_value). */
static int refresh_grid(ab_sim *sim) {
  if (sim->custom_grid && sim->t_out) return AB_OK;
  if (sim->t_out && sim->grid_end == sim->value[AB_KEY_DRIVE_END] &&
      sim->grid_dt == sim->value[AB_KEY_SOLVER_OUTPUT_DT])
    return AB_OK;
  return default_grid(sim);
}

/* Take the design's drag table (read by the design store when drag.table
 * was set, whatever the law: ab_sim_set_value may switch to table later).
 * The sim keeps its own copy, so it does not depend on the design outliving
 * it. */
static int take_table(ab_sim *sim, const ab_design *d) {
  if (d->drag_n < 2) {
    if ((int)sim->value[AB_KEY_DRAG_LAW] != AB_DRAG_TABLE) return AB_OK;
    return ab_fail(sim->ctx, AB_ERR_SCHEMA, "%s: drag.law is table but no drag table is read (drag.table not set)",
                   sim->design_path);
  }
  size_t bytes = (size_t)d->drag_n * sizeof(double);
  double *re = malloc(bytes), *cd = malloc(bytes);
  if (!re || !cd) return free(re), free(cd), ab_fail(sim->ctx, AB_ERR_NOMEM, "drag table");
  memcpy(re, d->drag_log_re, bytes);
  memcpy(cd, d->drag_log_cd, bytes);
  free(sim->table_re), free(sim->table_cd);
  sim->table_re = re, sim->table_cd = cd, sim->table_n = d->drag_n;
  return AB_OK;
}

int ab_sim_update(ab_sim *sim, const ab_design *d) {
  if (!sim || !d) return AB_ERR_ARG;
  int status = ab_design_validate(sim->ctx, d);
  if (status != AB_OK) return status;
  memcpy(sim->value, d->value, sizeof sim->value);
  status = take_table(sim, d);
  if (status != AB_OK) return status;
  status = sim_drive_profile(sim, d);
  if (status != AB_OK) return status;
  char err[256];
  memset(sim->built, 0xff, sizeof sim->built); /* force a rebuild */
  if (sim_refresh_params(sim, err, sizeof err) != 0)
    return ab_fail(sim->ctx, AB_ERR_UNPHYSICAL, "%s: %s", sim->design_path, err);
  return refresh_grid(sim);
}

int ab_sim_create(ab_ctx *ctx, const ab_design *d, ab_sim **out) {
  if (!ctx || !d || !out) return ab_fail(ctx, AB_ERR_ARG, "ab_sim_create: NULL argument");
  *out = NULL;
  ab_sim *sim = calloc(1, sizeof *sim);
  if (!sim) return ab_fail(ctx, AB_ERR_NOMEM, "simulation handle");
  sim->ctx = ctx;
  sim->design_path = strdup(d->path ? d->path : "(design)");
  sim->drive.kind = MDL_DRIVE_RAMP;
  sim->sens_error_control = 1;
  int status = sim->design_path ? ab_sim_update(sim, d) : AB_ERR_NOMEM;
  if (status != AB_OK) {
    ab_sim_destroy(sim);
    return status;
  }
  *out = sim;
  return AB_OK;
}

void ab_sim_destroy(ab_sim *sim) {
  if (!sim) return;
  free_results(sim);
  sim_solver_free(&sim->solver);
  free(sim->t_out);
  free(sim->table_re);
  free(sim->table_cd);
  free(sim->spline_coef);
  free(sim->profile_path);
  free(sim->design_path);
  free(sim);
}

int sim_set_extra_force(ab_sim *sim, const mdl_extra_force *extra) {
  if (!sim) return AB_ERR_ARG;
  sim->extra = extra ? *extra : (mdl_extra_force){0};
  sim->params.extra = sim->extra.fn ? &sim->extra : NULL;
  return AB_OK;
}

int ab_sim_set_output_times(ab_sim *sim, size_t n, const double *t) {
  if (!sim || n < 2 || !t) return ab_fail(sim ? sim->ctx : NULL, AB_ERR_ARG, "output grid needs >= 2 times");
  for (size_t i = 1; i < n; i++)
    if (!(t[i] > t[i - 1]))
      return ab_fail(sim->ctx, AB_ERR_ARG, "output times not increasing at index %zu", i);
  if (t[0] < 0) return ab_fail(sim->ctx, AB_ERR_ARG, "output times start before 0");
  double *copy = malloc(n * sizeof *copy);
  if (!copy) return ab_fail(sim->ctx, AB_ERR_NOMEM, "output grid");
  memcpy(copy, t, n * sizeof *copy);
  free(sim->t_out);
  sim->t_out = copy;
  sim->n_out = n;
  sim->custom_grid = 1;
  return AB_OK;
}

int ab_sim_set_drive_samples(ab_sim *sim, size_t n, const double *t, const double *phi,
                             double knot_dt_s) {
  if (!sim) return AB_ERR_ARG;
  double *coef = NULL;
  mdl_drive drive;
  int status = sim_fit_drive_spline(sim->ctx, n, t, phi, knot_dt_s, &drive, &coef);
  if (status != AB_OK) return status;
  free(sim->spline_coef);
  sim->spline_coef = coef;
  drive.nominal = sim->params.nominal;
  drive.accel = sim->params.accel;
  sim->drive = drive;
  sim->drive_source = SIM_DRIVE_SAMPLES;
  return AB_OK;
}

int ab_sim_set_sensitivity(ab_sim *sim, int nparams, const char *const *keys) {
  if (!sim || nparams < 0 || nparams > SIM_MAX_SENS)
    return ab_fail(sim ? sim->ctx : NULL, AB_ERR_ARG, "sensitivities: 0 to %d parameters", SIM_MAX_SENS);
  for (int j = 0; j < nparams; j++) {
    int id = des_key_id(keys[j]);
    if (id < 0) return ab_fail(sim->ctx, AB_ERR_SCHEMA, "sensitivity parameter '%s' is not a design key", keys[j]);
    if (ab_keys[id].type != AB_T_NUM)
      return ab_fail(sim->ctx, AB_ERR_SCHEMA, "sensitivity parameter '%s' is not a real number", keys[j]);
    sim->sens_key[j] = id;
  }
  sim->n_sens = nparams;
  return AB_OK;
}

int ab_sim_set_settled_restart(ab_sim *sim, int on) {
  if (!sim) return AB_ERR_ARG;
  sim->settled_restart = on != 0;
  return AB_OK;
}

int ab_sim_set_sensitivity_error_control(ab_sim *sim, int on) {
  if (!sim) return AB_ERR_ARG;
  sim->sens_error_control = on != 0;
  return AB_OK;
}

size_t ab_sim_n_samples(const ab_sim *sim) { return sim && sim->have_run ? sim->n_out : 0; }

const double *ab_sim_column(const ab_sim *sim, int column) {
  if (!sim || !sim->have_run || column < 0 || column >= AB_N_COLUMNS) return NULL;
  return sim->col[column];
}

int ab_sim_n_balls(const ab_sim *sim) { return sim ? sim->params.n_balls : 0; }

const double *ab_sim_ball_psi(const ab_sim *sim, int ball) {
  if (!sim || !sim->have_run || ball < 0 || ball >= sim->params.n_balls) return NULL;
  return sim->ball_psi + (size_t)ball * sim->n_out;
}

const double *ab_sim_ball_speed(const ab_sim *sim, int ball) {
  if (!sim || !sim->have_run || ball < 0 || ball >= sim->params.n_balls) return NULL;
  return sim->ball_speed + (size_t)ball * sim->n_out;
}

const double *ab_sim_ball_column(const ab_sim *sim, int ball, int column) {
  if (!sim || !sim->have_run || ball < 0 || ball >= sim->params.n_balls) return NULL;
  static const int extra[AB_N_COLUMNS] = {
      [AB_COL_BALL_ANGLE] = SIM_BX_ANGLE + 1, [AB_COL_RE] = SIM_BX_RE + 1,
      [AB_COL_CD] = SIM_BX_CD + 1, [AB_COL_NORMAL] = SIM_BX_NORMAL + 1,
      [AB_COL_FLUID_SPEED] = SIM_BX_FLUID + 1};
  if (column == AB_COL_PSI) return ab_sim_ball_psi(sim, ball);
  if (column == AB_COL_BALL_SPEED) return ab_sim_ball_speed(sim, ball);
  if (column < 0 || column >= AB_N_COLUMNS || !extra[column]) return NULL;
  return sim->ball_extra + sim_bx(sim->n_out, sim->params.n_balls, extra[column] - 1, ball, 0);
}

/* Ball b's block of a sensitivity array, NULL without a run, without
 * sensitivities or for a ball the design does not have. */
static const double *sens_block(const ab_sim *sim, const double *sens, int ball) {
  if (!sim || !sim->have_run || !sens || ball < 0 || ball >= sim->params.n_balls) return NULL;
  return sens + sim_sens_at(sim->n_out, sim->n_sens, ball, 0);
}

const double *ab_sim_sens_psi(const ab_sim *sim) { return sim ? sens_block(sim, sim->sens_psi, 0) : NULL; }
const double *ab_sim_sens_ball_speed(const ab_sim *sim) { return sim ? sens_block(sim, sim->sens_speed, 0) : NULL; }
const double *ab_sim_sens_psi_of(const ab_sim *sim, int ball) {
  return sim ? sens_block(sim, sim->sens_psi, ball) : NULL;
}
const double *ab_sim_sens_ball_speed_of(const ab_sim *sim, int ball) {
  return sim ? sens_block(sim, sim->sens_speed, ball) : NULL;
}

int ab_sim_metrics(const ab_sim *sim, ab_metrics *m) {
  if (!sim || !m) return AB_ERR_ARG;
  if (!sim->have_run) return ab_fail(sim->ctx, AB_ERR_ARG, "no run yet");
  *m = sim->metrics;
  return AB_OK;
}

int ab_sim_run(ab_sim *sim) {
  if (!sim) return AB_ERR_ARG;
  free_results(sim);
  char err[256];
  if (sim_refresh_params(sim, err, sizeof err) != 0)
    return ab_fail(sim->ctx, AB_ERR_UNPHYSICAL, "%s: %s", sim->design_path, err);
  int status = refresh_grid(sim);
  if (status != AB_OK) return status;
  int check = sim_check_run_length(sim);
  if (check != AB_OK) return check;
  size_t n = sim->n_out;
  int nb = sim->params.n_balls;
  for (int c = 0; c < AB_N_COLUMNS; c++)
    if (!(sim->col[c] = calloc(n, sizeof(double)))) goto nomem;
  if (!(sim->ball_psi = calloc(n * (size_t)nb, sizeof(double)))) goto nomem;
  if (!(sim->ball_speed = calloc(n * (size_t)nb, sizeof(double)))) goto nomem;
  if (!(sim->ball_extra = calloc(n * (size_t)nb * SIM_BALL_EXTRA, sizeof(double)))) goto nomem;
  if (sim->n_sens > 0) {
    size_t ns = n * (size_t)nb * (size_t)sim->n_sens;
    if (!(sim->sens_psi = calloc(ns, sizeof(double)))) goto nomem;
    if (!(sim->sens_speed = calloc(ns, sizeof(double)))) goto nomem;
  }
  status = sim_integrate(sim);
  if (status != AB_OK) {
    free_results(sim);
    return status;
  }
  sim->have_run = 1;
  return AB_OK;
nomem:
  free_results(sim);
  return ab_fail(sim->ctx, AB_ERR_NOMEM, "results of %zu samples", n);
}

int ab_sim_drag_cd(const ab_sim *sim, size_t n, const double *re, double *cd) {
  if (!sim || !re || !cd) return AB_ERR_ARG;
  for (size_t i = 0; i < n; i++) cd[i] = re[i] > 0 ? drag_cd(&sim->params, re[i]) : NAN;
  return AB_OK;
}
