/* integrate.c -- one run-up with CVODES: BDF, dense direct linear solver,
 * output on the requested grid, and optional forward sensitivities by
 * CVODES's difference quotients.
 *
 * The run is split at the time the rotor reaches nominal speed (a kink in
 * the ramp; a tstop keeps BDF from stepping across it). The synchronisation
 * delay is read from the samples (metrics.c): CVODES's root finding did the
 * same more exactly, but refused runs whose ball speed sat on the band edge
 * at the restart ("root found at and very near t"), about 0.5 % of a design
 * search at 10 rad/s^2.
 */
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <time.h>

#include "core/ctx.h"
#include "sim_impl.h"


typedef struct run {
  ab_sim *sim;
  SUNContext sunctx;
  void *cvode;
  N_Vector y, atol;
  N_Vector *yS;
  SUNMatrix A;
  SUNLinearSolver LS;
  double pbar[SIM_MAX_SENS];
  int plist[SIM_MAX_SENS];
  char err[256];
} run_t;

static int rhs(realtype t, N_Vector y, N_Vector ydot, void *user_data) {
  run_t *run = user_data;
  ab_sim *sim = run->sim;
  /* CVODES's sensitivity difference quotients change sim->value directly. */
  if (sim_refresh_params(sim, run->err, sizeof run->err) != 0) return -1;
  int status = mdl_rhs(&sim->params, &sim->drive, t, N_VGetArrayPointer(y),
                       N_VGetArrayPointer(ydot), NULL);
  return status; /* 1 (singular mass matrix) is recoverable */
}

static void error_handler(int code, const char *module, const char *function, char *msg,
                          void *data) {
  (void)code;
  ab_sim *sim = data;
  snprintf(sim->solver_msg, sizeof sim->solver_msg, "%s/%s: %s", module, function, msg);
}

static int cv_fail(run_t *run, int flag, const char *call, double t) {
  char *name = CVodeGetReturnFlagName(flag);
  ab_sim *sim = run->sim;
  int code = ab_fail(sim->ctx, AB_ERR_SOLVER, "%s: %s failed at t = %.6g s: %s%s%s%s",
                     sim->design_path, call, t, name ? name : "?",
                     sim->solver_msg[0] ? " (" : "", sim->solver_msg,
                     sim->solver_msg[0] ? ")" : "");
  if (run->err[0]) ab_fail(sim->ctx, code, "%s; model: %s", sim->ctx->errmsg, run->err);
  free(name);
  return code;
}

static void destroy_run(run_t *run) {
  if (run->yS) N_VDestroyVectorArray(run->yS, run->sim->n_sens);
  if (run->cvode) CVodeFree(&run->cvode);
  if (run->LS) SUNLinSolFree(run->LS);
  if (run->A) SUNMatDestroy(run->A);
  if (run->y) N_VDestroy(run->y);
  if (run->atol) N_VDestroy(run->atol);
  if (run->sunctx) SUNContext_Free(&run->sunctx);
}

/* Absolute tolerances by state kind: metres for the rotor, radians else. */
static void set_atol(const ab_sim *sim, N_Vector atol) {
  const mdl_params *p = &sim->params;
  double *a = N_VGetArrayPointer(atol);
  int n = mdl_state_size(p);
  for (int i = 0; i < n; i++) a[i] = sim->value[AB_KEY_SOLVER_ATOL_RAD];
  for (int i = 0; i < 4; i++) a[i] = sim->value[AB_KEY_SOLVER_ATOL_M];
  if (p->bushing_on)
    a[mdl_bushing_index(p)] = a[mdl_bushing_index(p) + 1] = sim->value[AB_KEY_SOLVER_ATOL_M];
}

/* d y0 / d p by a forward difference of the initial state (only start
 * angles move it, but any key may be named). */
static int initial_sensitivities(run_t *run) {
  ab_sim *sim = run->sim;
  int n = mdl_state_size(&sim->params);
  double y0[MDL_MAX_STATE], y1[MDL_MAX_STATE];
  mdl_initial_state(&sim->params, y0);
  for (int j = 0; j < sim->n_sens; j++) {
    int key = sim->sens_key[j];
    double saved = sim->value[key], h = 1e-7 * fmax(fabs(saved), 1e-8);
    sim->value[key] = saved + h;
    int bad = sim_refresh_params(sim, run->err, sizeof run->err);
    if (!bad) mdl_initial_state(&sim->params, y1);
    sim->value[key] = saved;
    if (bad || sim_refresh_params(sim, run->err, sizeof run->err))
      return ab_fail(sim->ctx, AB_ERR_UNPHYSICAL, "%s: sensitivity of %s: %s", sim->design_path,
                     ab_keys[key].name, run->err);
    double *s = N_VGetArrayPointer(run->yS[j]);
    for (int i = 0; i < n; i++) s[i] = (y1[i] - y0[i]) / h;
    run->plist[j] = key;
    run->pbar[j] = fabs(saved) > 0 ? fabs(saved) : 1.0;
  }
  return AB_OK;
}

static int setup(run_t *run) {
  ab_sim *sim = run->sim;
  const mdl_params *p = &sim->params;
  int n = mdl_state_size(p);
  if (SUNContext_Create(NULL, &run->sunctx) != 0)
    return ab_fail(sim->ctx, AB_ERR_NOMEM, "SUNContext_Create failed");
  run->y = N_VNew_Serial(n, run->sunctx);
  run->atol = N_VNew_Serial(n, run->sunctx);
  run->cvode = CVodeCreate(CV_BDF, run->sunctx);
  run->A = SUNDenseMatrix(n, n, run->sunctx);
  if (!run->y || !run->atol || !run->cvode || !run->A)
    return ab_fail(sim->ctx, AB_ERR_NOMEM, "CVODES memory for %d states", n);
  run->LS = SUNLinSol_Dense(run->y, run->A, run->sunctx);
  if (!run->LS) return ab_fail(sim->ctx, AB_ERR_NOMEM, "dense linear solver");
  mdl_initial_state(p, N_VGetArrayPointer(run->y));
  set_atol(sim, run->atol);
  sim->solver_msg[0] = '\0';
  CVodeSetErrHandlerFn(run->cvode, error_handler, sim);
  int flag = CVodeInit(run->cvode, rhs, sim->t_out[0], run->y);
  if (flag == CV_SUCCESS) flag = CVodeSVtolerances(run->cvode, sim->value[AB_KEY_SOLVER_RTOL], run->atol);
  if (flag == CV_SUCCESS) flag = CVodeSetUserData(run->cvode, run);
  if (flag == CV_SUCCESS) flag = CVodeSetLinearSolver(run->cvode, run->LS, run->A);
  if (flag == CV_SUCCESS) flag = CVodeSetMaxNumSteps(run->cvode, (long)sim->value[AB_KEY_SOLVER_MAX_STEPS]);
  if (flag != CV_SUCCESS) return cv_fail(run, flag, "CVODES setup", sim->t_out[0]);
  if (sim->n_sens > 0) {
    run->yS = N_VCloneVectorArray(sim->n_sens, run->y);
    if (!run->yS) return ab_fail(sim->ctx, AB_ERR_NOMEM, "sensitivity vectors");
    int status = initial_sensitivities(run);
    if (status != AB_OK) return status;
    flag = CVodeSensInit1(run->cvode, sim->n_sens, CV_STAGGERED, NULL, run->yS);
    if (flag == CV_SUCCESS) flag = CVodeSetSensParams(run->cvode, sim->value, run->pbar, run->plist);
    if (flag == CV_SUCCESS) flag = CVodeSensEEtolerances(run->cvode);
    if (flag == CV_SUCCESS) flag = CVodeSetSensErrCon(run->cvode, sim->sens_error_control ? SUNTRUE : SUNFALSE);
    /* one-sided quotients: half the right-hand sides of centred ones, and
     * still far more accurate than the 1e-4 a fit's Jacobian needs */
    if (flag == CV_SUCCESS) flag = CVodeSetSensDQMethod(run->cvode, CV_FORWARD, 0.0);
    if (flag != CV_SUCCESS) return cv_fail(run, flag, "CVODES sensitivity setup", sim->t_out[0]);
  }
  return AB_OK;
}

/* Store sample i: the state, what the model derives from it, sensitivities. */
static int store_sample(run_t *run, size_t i, double t) {
  ab_sim *sim = run->sim;
  const mdl_params *p = &sim->params;
  const double *y = N_VGetArrayPointer(run->y);
  double ydot[MDL_MAX_STATE];
  mdl_aux aux;
  if (mdl_rhs(p, &sim->drive, t, y, ydot, &aux) != 0)
    return ab_fail(sim->ctx, AB_ERR_SOLVER, "%s: singular mass matrix at t = %g s", sim->design_path, t);
  double complex_x = y[0] * cos(aux.phi) - y[1] * sin(aux.phi);
  double complex_y = y[0] * sin(aux.phi) + y[1] * cos(aux.phi);
  double *const *c = sim->col;
  c[AB_COL_T][i] = t;
  c[AB_COL_ROTOR_ANGLE][i] = aux.phi;
  c[AB_COL_ROTOR_SPEED][i] = aux.omega;
  c[AB_COL_BALL_ANGLE][i] = aux.phi + y[mdl_psi_index(0)];
  c[AB_COL_BALL_SPEED][i] = y[mdl_ball_speed_index(0)];
  c[AB_COL_FLUID_SPEED][i] = y[mdl_fluid_index(p, p->ball[0].race)];
  c[AB_COL_PSI][i] = y[mdl_psi_index(0)];
  c[AB_COL_X][i] = complex_x;
  c[AB_COL_Y][i] = complex_y;
  c[AB_COL_AMPLITUDE][i] = hypot(y[0], y[1]);
  c[AB_COL_RE][i] = aux.re[0];
  c[AB_COL_CD][i] = aux.cd[0];
  c[AB_COL_NORMAL][i] = aux.normal[0];
  for (int k = 0; k < p->n_balls; k++) {
    sim->ball_psi[(size_t)k * sim->n_out + i] = y[mdl_psi_index(k)];
    sim->ball_speed[(size_t)k * sim->n_out + i] = y[mdl_ball_speed_index(k)];
    const double extra[SIM_BALL_EXTRA] = {aux.phi + y[mdl_psi_index(k)], aux.re[k], aux.cd[k],
                                          aux.normal[k], y[mdl_fluid_index(p, p->ball[k].race)]};
    for (int q = 0; q < SIM_BALL_EXTRA; q++)
      sim->ball_extra[sim_bx(sim->n_out, p->n_balls, q, k, i)] = extra[q];
  }
  for (int j = 0; j < sim->n_sens; j++) {
    const double *s = N_VGetArrayPointer(run->yS[j]);
    sim->sens_psi[i * (size_t)sim->n_sens + j] = s[mdl_psi_index(0)];
    sim->sens_speed[i * (size_t)sim->n_sens + j] = s[mdl_ball_speed_index(0)];
  }
  for (int k = 0; k < mdl_state_size(p); k++)
    if (!isfinite(y[k]))
      return ab_fail(sim->ctx, AB_ERR_SOLVER, "%s: state %d is not finite at t = %g s",
                     sim->design_path, k, t);
  return AB_OK;
}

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

static int advance(run_t *run, double t_out) {
  ab_sim *sim = run->sim;
  double t = 0;
  for (;;) {
    /* solver.max_steps bounds the whole run, not one output interval: a
     * fit or a search must not sit for minutes on one stiff trial point */
    long used = 0;
    CVodeGetNumSteps(run->cvode, &used);
    long budget = (long)sim->value[AB_KEY_SOLVER_MAX_STEPS] - used;
    if (budget <= 0) {
      CVodeGetCurrentTime(run->cvode, &t);
      return ab_fail(sim->ctx, AB_ERR_SOLVER, "%s: more than solver.max_steps = %.0f CVODES steps by t = %.6g s",
                     sim->design_path, sim->value[AB_KEY_SOLVER_MAX_STEPS], t);
    }
    CVodeSetMaxNumSteps(run->cvode, budget);
    int flag = CVode(run->cvode, t_out, run->y, &t, CV_NORMAL);
    if (flag == CV_SUCCESS) return AB_OK;
    if (flag == CV_TSTOP_RETURN) { /* past the ramp's kink: no more stops */
      CVodeSetStopTime(run->cvode, sim->t_out[sim->n_out - 1] + 1.0);
      if (t >= t_out) return AB_OK;
      continue;
    }
    return cv_fail(run, flag, "CVode", t);
  }
}

static void collect_stats(run_t *run, ab_metrics *m) {
  long v = 0;
  CVodeGetNumSteps(run->cvode, &v), m->steps = v;
  CVodeGetNumRhsEvals(run->cvode, &v), m->rhs_evals = v;
  CVodeGetNumLinRhsEvals(run->cvode, &v), m->rhs_evals += v;
  CVodeGetNumJacEvals(run->cvode, &v), m->jac_evals = v;
  CVodeGetNumNonlinSolvIters(run->cvode, &v), m->newton_iters = v;
  CVodeGetNumErrTestFails(run->cvode, &v), m->error_test_fails = v;
}

int sim_integrate(ab_sim *sim) {
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  run_t run = {.sim = sim};
  int status = setup(&run);
  double t_nominal = sim_nominal_time(sim);
  if (status == AB_OK) {
    if (t_nominal > sim->t_out[0] && t_nominal < sim->t_out[sim->n_out - 1])
      CVodeSetStopTime(run.cvode, t_nominal);
    status = store_sample(&run, 0, sim->t_out[0]);
  }
  for (size_t i = 1; status == AB_OK && i < sim->n_out; i++) {
    status = advance(&run, sim->t_out[i]);
    if (status == AB_OK) {
      if (sim->n_sens > 0) {
        double t;
        int flag = CVodeGetSens(run.cvode, &t, run.yS);
        if (flag != CV_SUCCESS) status = cv_fail(&run, flag, "CVodeGetSens", sim->t_out[i]);
      }
      if (status == AB_OK) status = store_sample(&run, i, sim->t_out[i]);
    }
  }
  if (status == AB_OK) {
    memset(&sim->metrics, 0, sizeof sim->metrics);
    collect_stats(&run, &sim->metrics);
  }
  destroy_run(&run);
  if (status != AB_OK) return status;
  clock_gettime(CLOCK_MONOTONIC, &t1);
  sim_compute_metrics(sim, t_nominal);
  sim->metrics.wall_time_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  return AB_OK;
}
