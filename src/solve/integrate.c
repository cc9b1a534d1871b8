/* integrate.c -- one run-up with CVODES: BDF, dense direct linear solver
 * (small_dense.c), output on the requested grid read from CVODES's
 * interpolant (one-step mode), and optional forward sensitivities
 * (sensitivity.c: their right-hand side, tolerances and memory).
 *
 * The solver memory lives in sim->solver from the first run to
 * ab_sim_destroy: each run re-arms it (CVodeReInit, CVodeSensReInit) and
 * re-creates it only when the state size or the sensitivity count changed.
 *
 * With ab_sim_set_settled_restart (design search), once the ball has stayed
 * within 0.5 % of nominal speed for a second after the ramp, the run
 * restarts there (CVodeReInit) with BDF order at most 2:
 * the motion is then slow against the whirl modes, which keep orders 3-5
 * (unstable there) at small steps, while A-stable order 2 may take long
 * ones. 11 % less work on the reference rig, 34 % on an effect-laden one,
 * psi and Delta t unchanged (tests/test_accuracy.c). The error control is
 * the same in either phase, so a ball that leaves the band again is still
 * followed to tolerance. Off by default: the restart time moves in steps
 * with the parameters, small jumps in a least-squares cost; with it on,
 * bench_fit finds the same values in as many simulations, but the drive
 * bootstrap's standard errors move by up to 30 %, so fits keep it off.
 *
 * Tried and not kept (bench_simulate, instruction counts under callgrind):
 * CVodeSetStabLimDet takes 7 % fewer steps on the reference rig but costs
 * 15 % more work (its detector runs every step at order >= 3), and 9-12 %
 * more with a bushing, eccentricity or lobes; it pays only with static
 * rolling friction (-13 %). A maximum order of 2 or 3, for the whole run or
 * after the ramp, takes 1.3-2.6x the steps (the step is then set by
 * accuracy) and misses the 1e-4 rad psi bound (5.3e-4 rad). ARKODE's L-stable ESDIRK
 * methods (ARK548L2SA, ARK436L2SA, ESDIRK547L2SA) take 4x fewer steps but
 * 5-6x the right-hand sides (7 implicit stages, ~2 Newton iterations each),
 * 1.5-4x the time of BDF.
 *
 * Tried and not kept in the next round (callgrind instructions of one
 * run-up of the reference rig, 60.8e6 with the defaults below; the step
 * count itself moves by +-3 % under any small change of the run, so
 * only more than that counts): CVodeSetLSetupFrequency 5 / 10 / 40
 * (default 20): +8 / +2 / -2 %; CVodeSetJacEvalFrequency 20 / 200
 * (default 51): +5 / -0.5 %; CVodeSetNonlinConvCoef 0.3 / 0.03 (default
 * 0.1): -1 / +2 %, psi no closer to rtol 1e-9 either way;
 * CVodeSetDeltaGammaMaxLSetup 0.1 / 0.6 (default 0.3): +2 / +1 %.
 * CVodeSetStabLimDet: the same steps, +29 % instructions. Maximum order 4
 * with the rotor at the design's tolerances (instead of a tenth, see
 * error_weights): 5025 steps instead of 5487, but psi 0.4-1.1e-4 rad from
 * rtol 1e-9 (rtol 0.97-1.03e-6), over the bound once; with the rotor at
 * 0.3: 5760 steps, 1.9-2.6e-5 rad. Maximum order 3: 9825 steps.
 * CV_SIMULTANEOUS instead of CV_STAGGERED for the sensitivities (2
 * sensitivities, error control off as in fits): 3 % fewer right-hand
 * sides than staggered with sensitivity.c's Newton slack, but without the sensitivities in the error test their Newton
 * iteration is not checked and dpsi/dbeta_fl came out 42 % off
 * (test_sensitivity). Staggered, every step also evaluates f(t_n, y_n)
 * once for the sensitivities' quotients; that is CVODES's, not ours.
 *
 * The run is split at the time the rotor reaches nominal speed (a kink in
 * the ramp; a tstop keeps BDF from stepping across it). The synchronisation
 * delay is read from the samples (metrics.c): CVODES's root finding did the
 * same more exactly, but refused runs whose ball speed sat on the band edge
 * at the restart ("root found at and very near t"), about 0.5 % of a design
 * search at 10 rad/s^2.
 */
#include <cvodes/cvodes.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/clock.h"
#include "core/ctx.h"
#include "sim_impl.h"

#define SETTLED_BAND 0.005 /* of nominal speed: half the sync band of metrics.c */
#define SETTLED_HOLD_S 1.0
#define SETTLED_MAX_ORDER 2
#define MAX_ORDER 5
#define ROTOR_TOL_SHARE 0.1 /* of the design's tolerances, on the rotor's states: error_weights */



static int rhs(realtype t, N_Vector y, N_Vector ydot, void *user_data) {
  ab_sim *sim = user_data;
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

/* Everything but the context, which lives as long as the handle. */
static void free_memory(sim_solver *s) {
  if (s->yS) N_VDestroyVectorArray(s->yS, s->n_sens_alloc);
  if (s->ySout) N_VDestroyVectorArray(s->ySout, s->n_sens_alloc);
  if (s->cvode) CVodeFree(&s->cvode);
  if (s->LS) SUNLinSolFree(s->LS);
  if (s->A) SUNMatDestroy(s->A);
  if (s->y) N_VDestroy(s->y);
  if (s->atol) N_VDestroy(s->atol);
  if (s->yout) N_VDestroy(s->yout);
  s->yS = s->ySout = NULL, s->LS = NULL, s->A = NULL, s->y = s->atol = s->yout = NULL;
  s->n = 0, s->n_sens_alloc = 0, s->sens_on = 0;
}

void sim_solver_free(sim_solver *s) {
  free_memory(s);
  if (s->sunctx) SUNContext_Free(&s->sunctx);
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

/* CVODES's error weights: 1 / (rtol |y_i| + atol_i), the rotor's states
 * (its centre's position and velocity, the bushings' internal states) held
 * to ROTOR_TOL_SHARE of that. Why: the balls ride on the rotor, and the
 * rotor's error is what moves psi. With the design's tolerances alone psi
 * was 1.0-3.4e-4 rad from a run at rtol 1e-9 on the reference rig, as the
 * step sequence fell (rtol 0.97e-6 .. 1.03e-6; the 1e-4 rad of
 * test_accuracy held at exactly 1e-6 by chance, 7.2e-5). A tenth on the
 * rotor: 1.8-5.6e-5 rad for 24 % more steps. Tried and not kept: a tenth
 * of rtol alone on the rotor (0.8-1.5e-4), of atol_m alone (0.6-2.0e-4),
 * on the rotor's position alone (0.8-1.4e-4), half of rtol on every state
 * (0.8-1.6e-4), psi measured against half a turn instead of the unwrapped
 * angle (1.1-2.4e-4), a tighter Newton convergence coefficient (0.01:
 * 0.4-2.6e-4). */
static int error_weights(N_Vector y, N_Vector ewt, void *user_data) {
  const ab_sim *sim = user_data;
  const mdl_params *p = &sim->params;
  const double *yd = N_VGetArrayPointer(y), *a = N_VGetArrayPointer(sim->solver.atol);
  double *w = N_VGetArrayPointer(ewt), rtol = sim->value[AB_KEY_SOLVER_RTOL];
  int n = mdl_state_size(p);
  for (int i = 0; i < n; i++) {
    int rotor = i < 4 || (p->bushing_on && i >= mdl_bushing_index(p));
    double tol = (rtol * fabs(yd[i]) + a[i]) * (rotor ? ROTOR_TOL_SHARE : 1.0);
    if (!(tol > 0)) return -1;
    w[i] = 1.0 / tol;
  }
  return 0;
}

/* CVODES memory for n states: created at the first run or when n changed
 * (then with y holding the initial state), otherwise re-armed. */
static int arm_state(ab_sim *sim, int n) {
  sim_solver *s = &sim->solver;
  if (!s->sunctx && SUNContext_Create(NULL, &s->sunctx) != 0)
    return ab_fail(sim->ctx, AB_ERR_NOMEM, "SUNContext_Create failed");
  if (s->n == n) {
    mdl_initial_state(&sim->params, N_VGetArrayPointer(s->y));
    int flag = CVodeReInit(s->cvode, sim->t_out[0], s->y);
    return flag == CV_SUCCESS ? AB_OK : sim_cv_fail(sim, flag, "CVodeReInit", sim->t_out[0]);
  }
  free_memory(s);
  s->y = N_VNew_Serial(n, s->sunctx);
  s->atol = N_VNew_Serial(n, s->sunctx);
  s->yout = N_VNew_Serial(n, s->sunctx);
  s->cvode = CVodeCreate(CV_BDF, s->sunctx);
  s->A = SUNDenseMatrix(n, n, s->sunctx);
  if (!s->y || !s->atol || !s->yout || !s->cvode || !s->A)
    return free_memory(s), ab_fail(sim->ctx, AB_ERR_NOMEM, "CVODES memory for %d states", n);
  sim_vector_ops_small(s->y), sim_vector_ops_small(s->atol), sim_vector_ops_small(s->yout);
  sim_dense_matrix_ops(s->A);
  s->LS = sim_dense_solver(s->A, s->sunctx);
  if (!s->LS) return free_memory(s), ab_fail(sim->ctx, AB_ERR_NOMEM, "dense linear solver");
  mdl_initial_state(&sim->params, N_VGetArrayPointer(s->y));
  CVodeSetErrHandlerFn(s->cvode, error_handler, sim);
  int flag = CVodeInit(s->cvode, rhs, sim->t_out[0], s->y);
  if (flag == CV_SUCCESS) flag = CVodeSetUserData(s->cvode, sim);
  if (flag == CV_SUCCESS) flag = CVodeSetLinearSolver(s->cvode, s->LS, s->A);
  if (flag != CV_SUCCESS) {
    int code = sim_cv_fail(sim, flag, "CVODES setup", sim->t_out[0]);
    free_memory(s);
    return code;
  }
  s->n = n;
  return AB_OK;
}

/* Arm the solver for a run from t_out[0]: memory, tolerances, options. */
static int setup(ab_sim *sim, double t_nominal) {
  sim_solver *s = &sim->solver;
  sim->solver_msg[0] = '\0';
  s->err[0] = '\0';
  int status = arm_state(sim, mdl_state_size(&sim->params));
  if (status != AB_OK) return status;
  set_atol(sim, s->atol);
  int flag = CVodeWFtolerances(s->cvode, error_weights);
  if (flag == CV_SUCCESS) flag = CVodeSetMaxOrd(s->cvode, MAX_ORDER); /* a restart lowered it */
  /* a tstop keeps BDF from stepping across the ramp's kink */
  int kink_inside = t_nominal > sim->t_out[0] && t_nominal < sim->t_out[sim->n_out - 1];
  if (flag == CV_SUCCESS)
    flag = CVodeSetStopTime(s->cvode, kink_inside ? t_nominal : sim->t_out[sim->n_out - 1] + 1.0);
  if (flag != CV_SUCCESS) return sim_cv_fail(sim, flag, "CVODES setup", sim->t_out[0]);
  return sim_arm_sensitivities(sim);
}

int ab_sim_set_stall_limit(ab_sim *sim, double min_turns) {
  if (!sim || !(min_turns >= 0)) return AB_ERR_ARG;
  sim->stall_turns = min_turns;
  return AB_OK;
}

int ab_sim_set_force_columns(ab_sim *sim, int on) {
  if (!sim) return AB_ERR_ARG;
  sim->no_force_columns = !on;
  return AB_OK;
}

/* What the model derives at a sample: the whole right-hand side, or with
 * ab_sim_set_force_columns off only the drive (the force columns NaN). A
 * fit of a 60 000-frame recording samples 13 times per CVODES step, and
 * the model's evaluation was then half of a run-up's instructions. */
static int sample_aux(ab_sim *sim, double t, const double *y, mdl_aux *aux) {
  const mdl_params *p = &sim->params;
  if (sim->no_force_columns) {
    mdl_drive_eval(&sim->drive, t, &aux->phi, &aux->omega, &aux->alpha);
    for (int k = 0; k < p->n_balls; k++) aux->re[k] = aux->cd[k] = aux->normal[k] = NAN;
    return AB_OK;
  }
  double ydot[MDL_MAX_STATE];
  if (mdl_rhs(p, &sim->drive, t, y, ydot, aux) != 0)
    return ab_fail(sim->ctx, AB_ERR_SOLVER, "%s: singular mass matrix at t = %g s", sim->design_path, t);
  return AB_OK;
}

/* Store sample i: the state, what the model derives from it, sensitivities. */
static int store_sample(ab_sim *sim, size_t i, double t) {
  const sim_solver *sv = &sim->solver;
  const mdl_params *p = &sim->params;
  const double *y = N_VGetArrayPointer(sv->yout);
  mdl_aux aux;
  int status = sample_aux(sim, t, y, &aux);
  if (status != AB_OK) return status;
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
    const double *s = N_VGetArrayPointer(sv->ySout[j]);
    for (int k = 0; k < p->n_balls; k++) {
      size_t at = sim_sens_at(sim->n_out, sim->n_sens, k, i) + (size_t)j;
      sim->sens_psi[at] = s[mdl_psi_index(k)];
      sim->sens_speed[at] = s[mdl_ball_speed_index(k)];
    }
  }
  for (int k = 0; k < mdl_state_size(p); k++)
    if (!isfinite(y[k]))
      return ab_fail(sim->ctx, AB_ERR_SOLVER, "%s: state %d is not finite at t = %g s",
                     sim->design_path, k, t);
  return AB_OK;
}

/* The synchronised phase (see the top): where it starts, the restart;
 * and the start of the current block of steps (stalled()). */
typedef struct phase {
  double t_nominal, in_band_since; /* NAN: not in the band now */
  int settled;
  ab_metrics before;               /* statistics before the restart */
  long block_steps;                /* steps taken when the block began */
  double block_t;                  /* the solver's time then, s */
} phase;

/* With ab_sim_set_stall_limit (fits), a run stalls when
 * STALL_BLOCK_STEPS steps in a row advance it by less than the limit's
 * share of the fastest turn (the rotor at nominal speed or the support's
 * natural frequency). At the fits' 0.1, some 20 000 steps a turn, where BDF
 * at rtol 1e-6 takes 20-50. Such a run is a trial point where the model is
 * stiff or unstable, and would go on to solver.max_steps: on the
 * anisotropic support's diagnosis (tests/test_diagnose_outside.c) 67-71
 * fit runs (the race's timing varies) went to 100 000 steps and took 117 s
 * of 173 s; in one count 68 of 71 advanced less than 0.009 s (the bound on
 * that rig) in their slowest 2 000 steps, 24 of them 1e-10 s or less
 * (h ~ 1e-15 s). Of the 12 486 fit runs that ended, the slowest block
 * advanced 0.33 s. Off by default: at rtol 1e-8 with the
 * sensitivities under error control (tests/test_sensitivity.c) a run
 * that ends well took 2 000 steps for 0.00044 s. */
#define STALL_BLOCK_STEPS 2000

static int stalled(ab_sim *sim, phase *ph, long used) {
  if (!(sim->stall_turns > 0) || used - ph->block_steps < STALL_BLOCK_STEPS) return AB_OK;
  double t = 0, fastest_rad_s = fmax(sim->params.nominal, sqrt(sim->params.k / sim->params.M_tot));
  CVodeGetCurrentTime(sim->solver.cvode, &t);
  double advance_s = t - ph->block_t, bound_s = sim->stall_turns * 2 * M_PI / fastest_rad_s;
  ph->block_steps = used, ph->block_t = t;
  if (!(fastest_rad_s > 0) || advance_s >= bound_s) return AB_OK; /* no turn to measure by */
  return ab_fail(sim->ctx, AB_ERR_SOLVER,
                 "%s: CVODES stalled: %d steps advanced the run by %.3g s by t = %.6g s (less than %.2g s, %g of "
                 "the fastest turn): the model is too stiff or unstable at these values",
                 sim->design_path, STALL_BLOCK_STEPS, advance_s, t, bound_s, sim->stall_turns);
}

/* One CVODES step from the current time toward t_end, within the run's
 * step budget (ph->before: the steps taken before a restart; solver.max_steps
 * bounds the whole run, not one output interval: a fit or a search must not
 * sit for minutes on one stiff trial point) and unless it stalled. At the
 * ramp's kink (tstop) the stop is lifted. */
static int step(ab_sim *sim, double t_end, phase *ph, double *t) {
  void *cvode = sim->solver.cvode;
  long used = 0;
  CVodeGetNumSteps(cvode, &used);
  used += ph->before.steps;
  if (used >= (long)sim->value[AB_KEY_SOLVER_MAX_STEPS]) {
    CVodeGetCurrentTime(cvode, t);
    return ab_fail(sim->ctx, AB_ERR_SOLVER, "%s: more than solver.max_steps = %.0f CVODES steps by t = %.6g s",
                   sim->design_path, sim->value[AB_KEY_SOLVER_MAX_STEPS], *t);
  }
  int status = stalled(sim, ph, used);
  if (status != AB_OK) return status;
  int flag = CVode(cvode, t_end, sim->solver.y, t, CV_ONE_STEP);
  if (flag == CV_TSTOP_RETURN) /* past the ramp's kink: no more stops */
    flag = CVodeSetStopTime(cvode, t_end + 1.0);
  return flag == CV_SUCCESS ? AB_OK : sim_cv_fail(sim, flag, "CVode", *t);
}

/* Sample i at t_out[i] <= the solver's time: CVODES's interpolant of the
 * last step, for the state and the sensitivities. */
static int interpolate(ab_sim *sim, size_t i) {
  sim_solver *s = &sim->solver;
  double t = sim->t_out[i];
  int flag = CVodeGetDky(s->cvode, t, 0, s->yout);
  if (flag == CV_SUCCESS && sim->n_sens > 0) flag = CVodeGetSensDky(s->cvode, t, 0, s->ySout);
  if (flag != CV_SUCCESS) return sim_cv_fail(sim, flag, "CVodeGetDky", t);
  return store_sample(sim, i, t);
}

/* Add the statistics since the last (re)initialisation to m. */
static void add_stats(void *cvode, int n_sens, ab_metrics *m) {
  long v = 0;
  CVodeGetNumSteps(cvode, &v), m->steps += v;
  CVodeGetNumRhsEvals(cvode, &v), m->rhs_evals += v;
  CVodeGetNumLinRhsEvals(cvode, &v), m->rhs_evals += v;
  CVodeGetNumJacEvals(cvode, &v), m->jac_evals += v;
  CVodeGetNumNonlinSolvIters(cvode, &v), m->newton_iters += v;
  CVodeGetNumErrTestFails(cvode, &v), m->error_test_fails += v;
  if (n_sens > 0) { /* sensitivity.c: one model evaluation per sensitivity per call */
    CVodeGetSensNumRhsEvals(cvode, &v), m->rhs_evals += v * n_sens;
    CVodeGetSensNumNonlinSolvIters(cvode, &v), m->newton_iters += v;
  }
}

/* After a step to t: restart at low order once settled. Samples up to t
 * are taken from the interpolant first (*next is the next sample), since
 * the restart drops CVODES's history. */
static int maybe_settle(ab_sim *sim, phase *ph, double t, size_t *next) {
  if (!sim->settled_restart || ph->settled || !(t > ph->t_nominal)) return AB_OK;
  sim_solver *s = &sim->solver;
  double w = N_VGetArrayPointer(s->y)[mdl_ball_speed_index(0)], nominal = sim->params.nominal;
  if (fabs(w - nominal) >= SETTLED_BAND * nominal) {
    ph->in_band_since = NAN;
    return AB_OK;
  }
  if (isnan(ph->in_band_since)) ph->in_band_since = t;
  if (t - ph->in_band_since < SETTLED_HOLD_S) return AB_OK;
  int status = AB_OK;
  for (; status == AB_OK && *next < sim->n_out && sim->t_out[*next] <= t; (*next)++)
    status = interpolate(sim, *next);
  if (status != AB_OK) return status;
  double tret;
  int flag = sim->n_sens > 0 ? CVodeGetSens(s->cvode, &tret, s->yS) : CV_SUCCESS;
  add_stats(s->cvode, sim->n_sens, &ph->before);
  if (flag == CV_SUCCESS) flag = CVodeSetMaxOrd(s->cvode, SETTLED_MAX_ORDER);
  if (flag == CV_SUCCESS) flag = CVodeReInit(s->cvode, t, s->y);
  if (flag == CV_SUCCESS && sim->n_sens > 0) flag = CVodeSensReInit(s->cvode, SIM_SENS_METHOD, s->yS);
  ph->settled = 1;
  return flag == CV_SUCCESS ? AB_OK : sim_cv_fail(sim, flag, "CVODES restart at synchronisation", t);
}

int sim_integrate(ab_sim *sim) {
  double t0_s = ab_clock_s();
  double t_nominal = sim_nominal_time(sim), t_end = sim->t_out[sim->n_out - 1];
  int status = setup(sim, t_nominal);
  if (status == AB_OK) {
    N_VScale(1.0, sim->solver.y, sim->solver.yout);
    for (int j = 0; j < sim->n_sens; j++) N_VScale(1.0, sim->solver.yS[j], sim->solver.ySout[j]);
    status = store_sample(sim, 0, sim->t_out[0]);
  }
  /* CVODES steps on its own and every output time it passed is read from
   * the interpolant: one call per step, not one per sample */
  double t = sim->t_out[0];
  phase ph = {.t_nominal = t_nominal, .in_band_since = NAN, .block_t = sim->t_out[0]};
  for (size_t i = 1; status == AB_OK && i < sim->n_out;) {
    /* the first output time bounds CVODES's initial step, as it would in
     * CV_NORMAL mode */
    status = step(sim, i == 1 ? sim->t_out[1] : t_end, &ph, &t);
    if (status == AB_OK) status = maybe_settle(sim, &ph, t, &i);
    for (; status == AB_OK && i < sim->n_out && sim->t_out[i] <= t; i++) status = interpolate(sim, i);
  }
  if (status != AB_OK) return status;
  sim->metrics = ph.before;
  add_stats(sim->solver.cvode, sim->n_sens, &sim->metrics);
  double t1_s = ab_clock_s();
  sim_compute_metrics(sim, t_nominal);
  sim->metrics.wall_time_s = t1_s - t0_s;
  return AB_OK;
}
