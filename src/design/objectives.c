/* objectives.c -- evaluate one fluid on a design (docs/model.md §4 transfer, §5
 * objectives): copy of the design with the fluid's density, viscosity and
 * transferred beta_fl, one run-up, its metrics, the constraints checked.
 */
#include "objectives.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "core/design.h"
#include "fluid_law.h"
#include "model/fluid.h"
#include "model/params.h"

/* Hypervolume reference J1: the steady resonance amplitude of the rotor
 * with the balls' full capacity (at the lowest density searched) on the
 * heavy side, (m_u r_u + sum m_e R_b) omega_1 / c. A run-up passes the
 * resonance in finite time, so its peak stays below this worst case. */
static int reference_peak(ab_ctx *ctx, const ab_design *d, double rho_min, double *out) {
  double value[AB_N_KEYS];
  memcpy(value, d->value, sizeof value);
  value[AB_KEY_FLUID_DENSITY] = rho_min;
  value[AB_KEY_DRAG_LAW] = AB_DRAG_CONSTANT; /* no table needed for masses */
  mdl_params p;
  char err[256];
  if (mdl_params_build(value, NULL, &p, err, sizeof err) != 0)
    return ab_fail(ctx, AB_ERR_UNPHYSICAL, "%s: %s", ab_design_path(d), err);
  double capacity = 0;
  for (int k = 0; k < p.n_balls; k++) capacity += p.ball[k].m_e * p.ball[k].R;
  double w1 = sqrt(p.k / p.M_tot);
  *out = p.c > 0 ? (p.unbalance + capacity) * w1 / p.c : INFINITY;
  return AB_OK;
}

/* A measured run-up has no acceleration of its own: its mean to nominal
 * speed, nominal / t_nominal, from one run of the design itself. */
static int measured_accel(ab_ctx *ctx, const ab_design *d, double *accel) {
  ab_sim *sim = NULL;
  ab_metrics m;
  int status = ab_sim_create(ctx, d, &sim);
  if (status == AB_OK) status = ab_sim_run(sim);
  if (status == AB_OK) status = ab_sim_metrics(sim, &m);
  ab_sim_destroy(sim);
  if (status == AB_OK) *accel = d->value[AB_KEY_DRIVE_NOMINAL] / m.t_nominal_s;
  return status;
}

int dsg_problem_init(ab_ctx *ctx, const ab_design *d, double accel, dsg_problem *pb) {
  memset(pb, 0, sizeof *pb);
  if (!d) return ab_fail(ctx, AB_ERR_ARG, "fluid design: design is NULL");
  int status = ab_design_validate(ctx, d);
  if (status != AB_OK) return status;
  const double *v = d->value;
  const char *path = ab_design_path(d);
  double accel0 = v[AB_KEY_DRIVE_ACCEL], nominal = v[AB_KEY_DRIVE_NOMINAL];
  const char *profile = d->text[AB_KEY_DRIVE_PROFILE];
  if (profile && *profile) {
    if (!isnan(accel))
      return ab_fail(ctx, AB_ERR_ARG,
                     "%s: key 'drive.profile': the run-up is measured ('%s'); an acceleration "
                     "(%g rad/s^2, --accel) cannot change it",
                     path, profile, accel);
    status = measured_accel(ctx, d, &accel0);
    if (status != AB_OK) return status;
    pb->measured_drive = 1;
  }
  pb->hold_s = v[AB_KEY_DRIVE_END] - nominal / accel0;
  if (!(pb->hold_s > 0))
    return ab_fail(ctx, AB_ERR_ARG,
                   "%s: key 'drive.end_s': the run ends at %.6g s, before nominal speed (%.6g s): "
                   "no time to synchronise",
                   path, v[AB_KEY_DRIVE_END], nominal / accel0);
  if (isnan(accel)) accel = accel0;
  if (!(accel > 0) || !isfinite(accel))
    return ab_fail(ctx, AB_ERR_ARG, "fluid design: acceleration %g rad/s^2 is not positive", accel);
  pb->accel_rad_s2 = accel;
  pb->design_accel_rad_s2 = accel0;
  pb->rho_ref = v[AB_KEY_FLUID_DENSITY];
  pb->nu_ref = v[AB_KEY_FLUID_VISCOSITY];
  pb->beta_ref = v[AB_KEY_FLUID_BETA];
  pb->rho_min = v[AB_KEY_SEARCH_RHO_MIN], pb->rho_max = v[AB_KEY_SEARCH_RHO_MAX];
  pb->nu_min = v[AB_KEY_SEARCH_NU_MIN], pb->nu_max = v[AB_KEY_SEARCH_NU_MAX];
  pb->ball_density = v[AB_KEY_BALL_DENSITY];
  pb->max_residual_m = v[AB_KEY_SEARCH_MAX_RESIDUAL];
  pb->max_pos_err_rad = v[AB_KEY_SEARCH_MAX_POS_ERR];
  /* The validator rejects these; a design built in memory may not have been validated. */
  if (!(pb->rho_min <= pb->rho_max) || !(pb->nu_min <= pb->nu_max))
    return ab_fail(ctx, AB_ERR_SCHEMA, "%s: search bounds: lower above upper", path);
  if (!(pb->rho_max < pb->ball_density))
    return ab_fail(ctx, AB_ERR_UNPHYSICAL, "%s: search.density_max_kg_m3 not below the ball density", path);
  if (!(pb->nu_ref > 0) || !(pb->rho_ref > 0))
    return ab_fail(ctx, AB_ERR_UNPHYSICAL,
                   "%s: the reference fluid needs a positive density and viscosity", path);
  status = reference_peak(ctx, d, pb->rho_min, &pb->ref_peak_m);
  if (status != AB_OK) return status;
  pb->ref_delay_s = pb->hold_s;
  pb->has_temps = !isnan(v[AB_KEY_FLUID_T_MIN]);
  pb->t_min_c = pb->has_temps ? v[AB_KEY_FLUID_T_MIN] : DSG_CATALOGUE_T_C;
  pb->t_max_c = pb->has_temps ? v[AB_KEY_FLUID_T_MAX] : DSG_CATALOGUE_T_C;
  pb->n_temps = pb->has_temps && pb->t_max_c > pb->t_min_c ? (int)v[AB_KEY_SEARCH_T_POINTS] : 1;
  pb->search_vtc = v[AB_KEY_SEARCH_VTC];

  status = ab_design_copy(ctx, d, &pb->base);
  if (status == AB_OK && !pb->measured_drive)
    status = ab_design_set_number(ctx, pb->base, "drive.accel_rad_s2", accel);
  if (status == AB_OK && !pb->measured_drive)
    status = ab_design_set_number(ctx, pb->base, "drive.end_s", nominal / accel + pb->hold_s);
  if (status != AB_OK) dsg_problem_free(pb);
  return status;
}

double dsg_problem_temp(const dsg_problem *pb, int k) {
  if (pb->n_temps <= 1) return pb->t_min_c;
  if (k == pb->n_temps - 1) return pb->t_max_c; /* exact ends */
  return pb->t_min_c + (pb->t_max_c - pb->t_min_c) * k / (pb->n_temps - 1);
}

double dsg_search_viscosity_at(const dsg_problem *pb, double nu, int k) {
  if (!pb->has_temps) return nu;
  dsg_visc_law law = {.kind = DSG_LAW_VTC, .vtc = pb->search_vtc};
  return dsg_law_viscosity(&law, nu, dsg_problem_temp(pb, k));
}

int dsg_at_bound(const dsg_problem *pb, double rho, double nu, const char **keys, int max) {
  const double tol = 1e-6;
  double dr = pb->rho_max - pb->rho_min, dl = log10(pb->nu_max) - log10(pb->nu_min);
  const struct { int on; const char *key; } side[4] = {
      {fabs(rho - pb->rho_min) <= tol * fmax(dr, 1), "search.density_min_kg_m3"},
      {fabs(rho - pb->rho_max) <= tol * fmax(dr, 1), "search.density_max_kg_m3"},
      {fabs(log10(nu / pb->nu_min)) <= tol * fmax(dl, 1), "search.viscosity_min_mm2_s"},
      {fabs(log10(nu / pb->nu_max)) <= tol * fmax(dl, 1), "search.viscosity_max_mm2_s"}};
  int n = 0;
  for (int i = 0; i < 4; i++)
    if (side[i].on && n < max) keys[n++] = side[i].key;
  return n;
}

void dsg_problem_free(dsg_problem *pb) {
  if (!pb) return;
  ab_design_destroy(pb->base);
  pb->base = NULL;
}

double dsg_beta_for(const dsg_problem *pb, double rho, double nu) {
  return fluid_beta_transfer(pb->beta_ref, pb->rho_ref, pb->nu_ref, rho, nu);
}

int dsg_evaluator_init(ab_ctx *ctx, dsg_evaluator *ev, const dsg_problem *pb) {
  memset(ev, 0, sizeof *ev);
  ev->pb = pb;
  ev->ctx = ab_ctx_create();
  if (!ev->ctx) return ab_fail(ctx, AB_ERR_NOMEM, "fluid design: evaluator context");
  int status = ab_design_copy(ev->ctx, pb->base, &ev->d);
  if (status == AB_OK) status = ab_sim_create(ev->ctx, ev->d, &ev->sim);
  if (status == AB_OK) status = ab_sim_set_settled_restart(ev->sim, 1); /* no fit: see autobal.h */
  if (status != AB_OK) {
    ab_fail(ctx, status, "%s", ab_ctx_errmsg(ev->ctx));
    dsg_evaluator_free(ev);
  }
  return status;
}

void dsg_evaluator_free(dsg_evaluator *ev) {
  if (!ev) return;
  ab_sim_destroy(ev->sim);
  ab_design_destroy(ev->d);
  ab_ctx_destroy(ev->ctx);
  ev->sim = NULL, ev->d = NULL, ev->ctx = NULL;
}

/* Set the fluid on d (density, viscosity, transferred beta). */
static int set_fluid(ab_ctx *ctx, const dsg_problem *pb, ab_design *d, double rho, double nu) {
  int status = ab_design_set_number(ctx, d, "fluid.density_kg_m3", rho);
  if (status == AB_OK) status = ab_design_set_number(ctx, d, "fluid.viscosity_mm2_s", nu);
  if (status == AB_OK) status = ab_design_set_number(ctx, d, "fluid.beta_fl", dsg_beta_for(pb, rho, nu));
  return status;
}

static void classify(const dsg_problem *pb, const ab_metrics *m, dsg_point *p) {
  p->peak_amplitude_m = m->peak_amplitude_m;
  p->sync_delay_s = m->sync_delay_s;
  p->residual_amplitude_m = m->residual_amplitude_m;
  p->positioning_error_rad = m->positioning_error_rad;
  p->synchronised = m->synchronised;
  p->infeasible = 0;
  if (!m->synchronised) p->infeasible |= DSG_NOT_SYNCHRONISED;
  if (!(m->residual_amplitude_m <= pb->max_residual_m)) p->infeasible |= DSG_RESIDUAL;
  if (!(fabs(m->positioning_error_rad) <= pb->max_pos_err_rad)) p->infeasible |= DSG_POSITIONING;
}

static void failed_point(dsg_point *p) {
  p->peak_amplitude_m = p->sync_delay_s = NAN;
  p->residual_amplitude_m = p->positioning_error_rad = NAN;
  p->synchronised = 0;
  p->infeasible = DSG_FAILED;
}

int dsg_evaluate(dsg_evaluator *ev, double rho, double nu, dsg_point *out) {
  memset(out, 0, sizeof *out);
  out->density_kg_m3 = rho;
  out->viscosity_mm2_s = nu;
  out->beta_fl = dsg_beta_for(ev->pb, rho, nu);
  ev->n_evals++;
  ab_metrics m;
  int status = set_fluid(ev->ctx, ev->pb, ev->d, rho, nu);
  if (status == AB_OK) status = ab_sim_update(ev->sim, ev->d);
  int invalid = status != AB_OK; /* the design refused the fluid: nothing ran */
  if (status == AB_OK) status = ab_sim_run(ev->sim);
  if (status == AB_OK) status = ab_sim_metrics(ev->sim, &m);
  if (status == AB_OK) classify(ev->pb, &m, out);
  else failed_point(out);
  if (invalid) out->infeasible |= DSG_INVALID;
  snprintf(ev->why, sizeof ev->why, "%s", status == AB_OK ? "" : ab_ctx_errmsg(ev->ctx));
  ab_ctx_clear(ev->ctx);
  return AB_OK;
}

dsg_point dsg_worst_case(const dsg_point *p, int m) {
  dsg_point w = p[0];
  for (int k = 1; k < m; k++) {
    w.infeasible |= p[k].infeasible;
    w.synchronised &= p[k].synchronised;
    w.peak_amplitude_m = fmax(w.peak_amplitude_m, p[k].peak_amplitude_m);
    w.sync_delay_s = fmax(w.sync_delay_s, p[k].sync_delay_s);
    w.residual_amplitude_m = fmax(w.residual_amplitude_m, p[k].residual_amplitude_m);
    if (fabs(p[k].positioning_error_rad) > fabs(w.positioning_error_rad))
      w.positioning_error_rad = p[k].positioning_error_rad;
  }
  if (w.infeasible & DSG_FAILED) /* one temperature without numbers: none for the fluid */
    w.peak_amplitude_m = w.sync_delay_s = w.residual_amplitude_m = w.positioning_error_rad = NAN;
  return w;
}

int dsg_evaluate_over_range(dsg_evaluator *ev, double rho, double nu, dsg_point *out,
                            dsg_point *at) {
  const dsg_problem *pb = ev->pb;
  if (!pb->has_temps) {
    dsg_evaluate(ev, rho, nu, out);
    if (at) at[0] = *out;
    return AB_OK;
  }
  dsg_point p[DSG_MAX_TEMPS];
  char why[sizeof ev->why] = "";
  int m = pb->n_temps;
  for (int k = 0; k < m; k++) {
    dsg_evaluate(ev, rho, dsg_search_viscosity_at(pb, nu, k), &p[k]);
    if (!why[0] && ev->why[0]) memcpy(why, ev->why, sizeof why);
  }
  *out = dsg_worst_case(p, m);
  out->density_kg_m3 = rho, out->viscosity_mm2_s = nu, out->beta_fl = dsg_beta_for(pb, rho, nu);
  memcpy(ev->why, why, sizeof why);
  if (at) memcpy(at, p, (size_t)m * sizeof *p);
  return AB_OK;
}

int dsg_trace_run(ab_ctx *ctx, const dsg_problem *pb, double rho, double nu, dsg_trace *out) {
  memset(out, 0, sizeof *out);
  out->point.density_kg_m3 = rho;
  out->point.viscosity_mm2_s = nu;
  out->point.beta_fl = dsg_beta_for(pb, rho, nu);
  ab_design *d = NULL;
  ab_sim *sim = NULL;
  ab_metrics m;
  int status = ab_design_copy(ctx, pb->base, &d);
  if (status == AB_OK) status = set_fluid(ctx, pb, d, rho, nu);
  if (status == AB_OK) status = ab_sim_create(ctx, d, &sim);
  if (status == AB_OK) status = ab_sim_set_settled_restart(sim, 1); /* as the evaluations */
  if (status == AB_OK) status = ab_sim_run(sim);
  if (status == AB_OK) status = ab_sim_metrics(sim, &m);
  if (status == AB_OK) {
    classify(pb, &m, &out->point);
    size_t n = out->n = ab_sim_n_samples(sim);
    double **dst[4] = {&out->t, &out->rotor_speed, &out->ball_speed, &out->amplitude};
    const int col[4] = {AB_COL_T, AB_COL_ROTOR_SPEED, AB_COL_BALL_SPEED, AB_COL_AMPLITUDE};
    for (int i = 0; i < 4 && status == AB_OK; i++) {
      *dst[i] = malloc(n * sizeof(double));
      if (!*dst[i]) status = ab_fail(ctx, AB_ERR_NOMEM, "fluid design: trace");
      else memcpy(*dst[i], ab_sim_column(sim, col[i]), n * sizeof(double));
    }
  }
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  if (status != AB_OK) dsg_trace_free(out);
  return status;
}

void dsg_trace_free(dsg_trace *tr) {
  if (!tr) return;
  free(tr->t), free(tr->rotor_speed), free(tr->ball_speed), free(tr->amplitude);
  tr->t = tr->rotor_speed = tr->ball_speed = tr->amplitude = NULL;
  tr->n = 0;
}
