/* sensitivity.c -- forward sensitivities d y / d p of a run-up: their
 * initial values, the CVODES memory for them, and their right-hand side.
 *
 * The right-hand side is CVODES's own one-sided difference quotient
 * (cvSensRhs1InternalDQ, CV_FORWARD, the same increment), done here:
 *   s_j' ~ (f(t, y + h s_j, p + h e_j) - f(t, y, p)) / h,
 *   h = pbar_j / max(|s_j|_WRMS pbar_j, 1 / sqrt(rtol)),
 * one right-hand side per sensitivity, J s_j and d f / d p_j in one. What
 * differs is where p + h e_j lives: CVODES's own quotient writes it into
 * sim->value, so every call rebuilt sim->params twice (perturbed, then
 * restored, with a memcmp of all design numbers to notice); here the
 * perturbed parameters go into a scratch copy (sim_solver.sens_params),
 * built once per call, and sim->params is never touched inside a step.
 *
 * Tried and not kept (bench_simulate --sens fluid.beta_fl,friction.mu;
 * callgrind instruction counts of the run-up): see integrate.c's top.
 */
#include <cvodes/cvodes.h>
#include <float.h>
#include <math.h>

#include "core/ctx.h"
#include "sim_impl.h"

#define SENS_NEWTON_SLACK 10.0 /* see set_tolerances */

/* d y0 / d p by a forward difference of the initial state (only start
 * angles move it, but any key may be named). */
static int initial_sensitivities(ab_sim *sim) {
  sim_solver *s = &sim->solver;
  int n = mdl_state_size(&sim->params);
  double y0[MDL_MAX_STATE], y1[MDL_MAX_STATE];
  mdl_initial_state(&sim->params, y0);
  for (int j = 0; j < sim->n_sens; j++) {
    int key = sim->sens_key[j];
    double saved = sim->value[key], h = 1e-7 * fmax(fabs(saved), 1e-8);
    sim->value[key] = saved + h;
    int bad = sim_refresh_params(sim, s->err, sizeof s->err);
    if (!bad) mdl_initial_state(&sim->params, y1);
    sim->value[key] = saved;
    if (bad || sim_refresh_params(sim, s->err, sizeof s->err))
      return ab_fail(sim->ctx, AB_ERR_UNPHYSICAL, "%s: sensitivity of %s: %s", sim->design_path,
                     ab_keys[key].name, s->err);
    double *v = N_VGetArrayPointer(s->yS[j]);
    for (int i = 0; i < n; i++) v[i] = (y1[i] - y0[i]) / h;
    s->pbar[j] = fabs(saved) > 0 ? fabs(saved) : 1.0;
  }
  return AB_OK;
}

/* The model parameters with design number key at value, into
 * s->sens_params, and the drive they imply (a ramp follows drive.*).
 * Returns 0, or -1 with the reason in s->err. */
static int perturbed_params(ab_sim *sim, int key, double value, mdl_drive *drive) {
  sim_solver *s = &sim->solver;
  double saved = sim->value[key];
  sim->value[key] = value;
  mdl_drag_table table = {sim->table_n, sim->table_re, sim->table_cd};
  int bad = mdl_params_build(sim->value, &table, &s->sens_params, s->err, sizeof s->err);
  sim->value[key] = saved;
  if (bad) return -1;
  s->sens_params.extra = sim->params.extra;
  *drive = sim->drive;
  if (drive->kind == MDL_DRIVE_RAMP) drive->accel = s->sens_params.accel, drive->nominal = s->sens_params.nominal;
  return 0;
}

/* CVSensRhsFn: ySdot_j for every sensitivity (see the top); ydot is
 * f(t, y). tmp1 holds the shifted state, tmp2 the weights of h: the
 * design's 1 / (rtol |y| + atol), not CVODES's error weights, which hold
 * the rotor to a tenth (integrate.c): h s_j then moved the rotor by 1e-12
 * of its whirl, below the rounding of its forces, and dpsi/dbeta_fl came
 * out 7 % off (test_sensitivity). */
static int sens_rhs(int ns, realtype t, N_Vector y, N_Vector ydot, N_Vector *yS, N_Vector *ySdot,
                    void *user_data, N_Vector tmp1, N_Vector tmp2) {
  ab_sim *sim = user_data;
  sim_solver *s = &sim->solver;
  double inv_delta = 1.0 / sqrt(fmax(sim->value[AB_KEY_SOLVER_RTOL], DBL_EPSILON));
  const double *yd = N_VGetArrayPointer(y), *f0 = N_VGetArrayPointer(ydot);
  const double *atol = N_VGetArrayPointer(s->atol);
  double *shifted = N_VGetArrayPointer(tmp1), *w = N_VGetArrayPointer(tmp2);
  double rtol = sim->value[AB_KEY_SOLVER_RTOL];
  int n = (int)N_VGetLength(y);
  for (int i = 0; i < n; i++) w[i] = 1.0 / (rtol * fabs(yd[i]) + atol[i]);
  for (int j = 0; j < ns; j++) {
    double pbar = s->pbar[j];
    double h = pbar / fmax(N_VWrmsNorm(yS[j], tmp2) * pbar, inv_delta);
    const double *sj = N_VGetArrayPointer(yS[j]);
    for (int i = 0; i < n; i++) shifted[i] = yd[i] + h * sj[i];
    mdl_drive drive;
    int key = sim->sens_key[j];
    if (perturbed_params(sim, key, sim->value[key] + h, &drive) != 0) return -1;
    double *out = N_VGetArrayPointer(ySdot[j]);
    int status = mdl_rhs(&s->sens_params, &drive, t, shifted, out, NULL);
    if (status != 0) return status; /* 1: singular mass matrix, recoverable */
    for (int i = 0; i < n; i++) out[i] = (out[i] - f0[i]) / h;
  }
  return 0;
}

/* The sensitivities' tolerances: those CVODES estimates from the state's
 * (CVodeSensEEtolerances: rtol, atol / pbar_j), written out because the
 * state's error weights are integrate.c's own (the rotor at a tenth) and
 * the estimate would take that tenth too: the sensitivities' error test
 * then asked for more than their difference quotients hold (test_sensitivity
 * under error control: more than 10^6 steps, against 1.2e5 for its whole
 * 12 s with these, 1.3e5 before the tenth). Without error control the tolerances
 * only end the sensitivities' Newton iteration, and SENS_NEWTON_SLACK times
 * them ends it after one iteration in most steps: 1.05-1.1 per step
 * instead of 1.3, 8 % fewer right-hand sides, and the sensitivities no
 * less accurate (their difference from central differences of whole runs,
 * test_sensitivity, went from 1.5-3.3e-3 to 1.1-4.0e-5, the same as with
 * error control: a long Newton iteration on a lagged Jacobian is not more
 * exact). That was 100 x; on the two-ball spindle (balls pressed together,
 * a stiff contact) 100 x left psi's sensitivities 1e-2 to 1e-1 off, 10 x
 * holds them to 3e-4 and the reference rig's to 4e-5. The tolerance
 * vectors pass through ySout, which the run overwrites. */
static int set_tolerances(ab_sim *sim) {
  sim_solver *s = &sim->solver;
  double slack = sim->sens_error_control ? 1.0 : SENS_NEWTON_SLACK;
  for (int j = 0; j < sim->n_sens; j++) N_VScale(slack / s->pbar[j], s->atol, s->ySout[j]);
  return CVodeSensSVtolerances(s->cvode, slack * sim->value[AB_KEY_SOLVER_RTOL], s->ySout);
}

int sim_arm_sensitivities(ab_sim *sim) {
  sim_solver *s = &sim->solver;
  if (sim->n_sens == 0) {
    if (s->sens_on) CVodeSensToggleOff(s->cvode);
    s->sens_on = 0;
    return AB_OK;
  }
  int flag;
  if (s->n_sens_alloc != sim->n_sens) {
    if (s->yS) CVodeSensFree(s->cvode), N_VDestroyVectorArray(s->yS, s->n_sens_alloc);
    if (s->ySout) N_VDestroyVectorArray(s->ySout, s->n_sens_alloc);
    s->n_sens_alloc = 0;
    s->yS = N_VCloneVectorArray(sim->n_sens, s->y);
    s->ySout = N_VCloneVectorArray(sim->n_sens, s->y);
    if (!s->yS || !s->ySout) return ab_fail(sim->ctx, AB_ERR_NOMEM, "sensitivity vectors");
    s->n_sens_alloc = sim->n_sens;
    int status = initial_sensitivities(sim);
    if (status != AB_OK) return status;
    flag = CVodeSensInit(s->cvode, sim->n_sens, SIM_SENS_METHOD, sens_rhs, s->yS);
  } else {
    int status = initial_sensitivities(sim);
    if (status != AB_OK) return status;
    flag = CVodeSensReInit(s->cvode, SIM_SENS_METHOD, s->yS);
  }
  s->sens_on = flag == CV_SUCCESS;
  /* p is not needed: sens_rhs perturbs its own copy; pbar scales the
   * sensitivities' tolerances and increments */
  if (flag == CV_SUCCESS) flag = CVodeSetSensParams(s->cvode, NULL, s->pbar, NULL);
  if (flag == CV_SUCCESS) flag = set_tolerances(sim);
  if (flag == CV_SUCCESS) flag = CVodeSetSensErrCon(s->cvode, sim->sens_error_control ? SUNTRUE : SUNFALSE);
  return flag == CV_SUCCESS ? AB_OK : sim_cv_fail(sim, flag, "CVODES sensitivity setup", sim->t_out[0]);
}
