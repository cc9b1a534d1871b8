/* drive_profile.c -- the drive of a simulation from a design's measured
 * run-up (drive.profile, read by the design loader), and the check that a
 * run lasts long enough for its metrics to mean anything.
 *
 * A speed profile is interpolated linearly, so the rotor angle is its exact
 * integral, one quadratic per interval (stored in the piecewise-cubic form
 * of model/drive.h with a zero cubic term). An angle profile goes through
 * the least-squares B-spline a recording's rotor angle goes through. Either
 * way one piece is appended after the last sample with the last speed and
 * no acceleration; the model extends end pieces, so the rotor keeps that
 * speed for as long as the run lasts. Also when the drive reaches nominal
 * speed (sim_nominal_time), which the run-length check and the integrator
 * both need.
 */
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "sim_impl.h"

#define ANGLE_KNOT_DT_S 1.0 /* as a recording's drive (ab_fit_options.knot_dt_s) */

/* When the rotor reaches nominal speed: the ramp's kink, or for a measured
 * drive the first time its speed is within 0.5 % of nominal. */
double sim_nominal_time(const ab_sim *sim) {
  if (sim->drive.kind == MDL_DRIVE_RAMP) return mdl_drive_t_nominal(&sim->drive);
  double t_end = sim->t_out[sim->n_out - 1];
  for (double t = sim->t_out[0]; t <= t_end; t += 0.005) {
    double phi, omega, alpha;
    mdl_drive_eval(&sim->drive, t, &phi, &omega, &alpha);
    if (omega >= 0.995 * sim->params.nominal) return t;
  }
  return t_end;
}

/* in followed by a constant-speed piece of 1 s: a new block (breaks, then
 * 4 coefficients per interval) in *block, described by *out. */
static int append_hold(ab_ctx *ctx, const mdl_drive *in, mdl_drive *out, double **block) {
  int n = in->n + 1;
  double *b = malloc((size_t)(n + 1 + 4 * n) * sizeof *b);
  if (!b) return ab_fail(ctx, AB_ERR_NOMEM, "drive.profile: out of memory");
  double t_end = in->breaks[in->n], phi, omega, alpha;
  mdl_drive_eval(in, t_end, &phi, &omega, &alpha);
  memcpy(b, in->breaks, (size_t)(in->n + 1) * sizeof *b);
  b[n] = t_end + 1.0;
  double *coef = b + n + 1;
  memcpy(coef, in->coef, (size_t)(4 * in->n) * sizeof *coef);
  double *last = coef + 4 * in->n;
  last[0] = phi + 0.5 * omega, last[1] = omega, last[2] = last[3] = 0;
  *out = *in;
  out->kind = MDL_DRIVE_PIECEWISE, out->n = n, out->breaks = b, out->coef = coef;
  *block = b;
  return AB_OK;
}

/* Linear speed between samples: phi is exact, quadratic per interval. */
static int speed_pieces(ab_ctx *ctx, const des_profile *p, mdl_drive *out, double **block) {
  int n = (int)p->n - 1;
  double *b = malloc((size_t)(n + 1 + 4 * n) * sizeof *b);
  if (!b) return ab_fail(ctx, AB_ERR_NOMEM, "drive.profile: out of memory");
  double *coef = b + n + 1, phi = 0;
  for (int i = 0; i <= n; i++) b[i] = p->t[i];
  for (int i = 0; i < n; i++) {
    double h = p->t[i + 1] - p->t[i], a = (p->v[i + 1] - p->v[i]) / h;
    coef[4 * i + 0] = phi + p->v[i] * h / 2 + a * h * h / 8; /* at the midpoint */
    coef[4 * i + 1] = 0.5 * (p->v[i] + p->v[i + 1]);
    coef[4 * i + 2] = a / 2;
    coef[4 * i + 3] = 0;
    phi += h * 0.5 * (p->v[i] + p->v[i + 1]);
  }
  *out = (mdl_drive){.kind = MDL_DRIVE_PIECEWISE, .n = n, .breaks = b, .coef = coef};
  *block = b;
  return AB_OK;
}

int sim_drive_profile(ab_sim *sim, const ab_design *d) {
  if (sim->drive_source == SIM_DRIVE_SAMPLES) return AB_OK; /* a recording's drive wins */
  const char *rel = d->text[AB_KEY_DRIVE_PROFILE];
  if (!rel || !*rel) {
    if (sim->drive_source == SIM_DRIVE_PROFILE) {
      free(sim->spline_coef), sim->spline_coef = NULL;
      free(sim->profile_path), sim->profile_path = NULL;
      sim->drive = (mdl_drive){.kind = MDL_DRIVE_RAMP, .accel = sim->params.accel,
                               .nominal = sim->params.nominal};
      sim->drive_source = SIM_DRIVE_RAMP;
    }
    return AB_OK;
  }
  if (!d->profile.source || strcmp(d->profile.source, rel) != 0 || d->profile.n < 2)
    return ab_fail(sim->ctx, AB_ERR_ARG,
                   "%s: key 'drive.profile': '%s' has not been read (ab_design_review reads it)",
                   sim->design_path, rel);
  if (sim->drive_source == SIM_DRIVE_PROFILE && strcmp(sim->profile_path, rel) == 0) return AB_OK;
  char *name = strdup(rel);
  if (!name) return ab_fail(sim->ctx, AB_ERR_NOMEM, "drive.profile: out of memory");
  mdl_drive raw;
  double *raw_block = NULL, *block = NULL;
  int status = d->profile.kind == DES_PROFILE_SPEED
                   ? speed_pieces(sim->ctx, &d->profile, &raw, &raw_block)
                   : sim_fit_drive_spline(sim->ctx, d->profile.n, d->profile.t, d->profile.v,
                                          ANGLE_KNOT_DT_S, &raw, &raw_block);
  if (status == AB_OK) status = append_hold(sim->ctx, &raw, &sim->drive, &block);
  free(raw_block);
  if (status != AB_OK) {
    free(name);
    return status;
  }
  free(sim->spline_coef), free(sim->profile_path);
  sim->spline_coef = block, sim->profile_path = name;
  sim->drive.nominal = sim->params.nominal, sim->drive.accel = sim->params.accel;
  sim->drive_source = SIM_DRIVE_PROFILE;
  return AB_OK;
}

/* Refuse runs whose metrics would mean nothing: a single output sample,
 * or an end before the rotor reaches nominal speed (Delta t, the residual
 * vibration and "synchronised" are all measured after it). */
int sim_check_run_length(const ab_sim *sim) {
  if (sim->drive_source == SIM_DRIVE_SAMPLES) return AB_OK; /* a recording is what it is */
  const double *v = sim->value;
  double t_last = sim->t_out[sim->n_out - 1], t_nom = sim_nominal_time(sim);
  double t_run = sim->custom_grid ? t_last : v[AB_KEY_DRIVE_END];
  if (sim->drive_source == SIM_DRIVE_RAMP && !(t_nom < t_run))
    return ab_fail(sim->ctx, AB_ERR_ARG,
                   "%s: key 'drive.end_s': the run ends at %g s, before the ramp reaches "
                   "drive.nominal_rad_s = %g rad/s at %g s (drive.accel_rad_s2 = %g): end it later",
                   sim->design_path, v[AB_KEY_DRIVE_END], v[AB_KEY_DRIVE_NOMINAL], t_nom,
                   v[AB_KEY_DRIVE_ACCEL]);
  if (sim->n_out < 2)
    return ab_fail(sim->ctx, AB_ERR_ARG,
                   "%s: key 'solver.output_dt_s': %g s is longer than the run (drive.end_s = %g s): "
                   "no sample after t = 0",
                   sim->design_path, v[AB_KEY_SOLVER_OUTPUT_DT], v[AB_KEY_DRIVE_END]);
  if (!(t_nom < t_last))
    return ab_fail(sim->ctx, AB_ERR_ARG,
                   "%s: key 'drive.profile': '%s' does not reach drive.nominal_rad_s = %g rad/s "
                   "before the run ends (drive.end_s = %g s)",
                   sim->design_path, sim->profile_path, v[AB_KEY_DRIVE_NOMINAL], v[AB_KEY_DRIVE_END]);
  return AB_OK;
}
