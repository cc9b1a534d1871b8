/* objectives.h -- one fluid on one design: the objectives of docs/model.md §5.
 *
 * A fluid design problem (dsg_problem) is a design at one run-up
 * acceleration with the search bounds, constraints and the reference fluid
 * its beta_fl is carried from. An evaluator (dsg_evaluator, one per thread:
 * its own ab_ctx, design copy and ab_sim) turns a fluid (density, viscosity)
 * into a dsg_point: the objectives J1 = peak whirl amplitude until nominal
 * speed and J2 = synchronisation delay, and the constrained quantities.
 *
 * Invariants: an evaluation depends only on the problem and the fluid (the
 * simulation handle re-arms its solver memory, carrying nothing between
 * runs: tests/test_sim_reuse.c), so the same fluid
 * gives the same bits on any thread, in any order. A run that does not
 * synchronise, that breaks a constraint, or whose simulation fails is
 * infeasible: it is kept (with its numbers) but never joins a front.
 */
#ifndef AB_DESIGN_OBJECTIVES_H
#define AB_DESIGN_OBJECTIVES_H

#include "autobal.h"

#define DSG_MAX_TEMPS 33 /* the largest search.temperature_points (keys.def) */

typedef struct dsg_problem {
  ab_design *base;        /* owned: the design with the acceleration and end time applied */
  double accel_rad_s2;    /* run-up acceleration of this problem */
  double design_accel_rad_s2; /* the design file's own drive.accel_rad_s2 */
  double hold_s;          /* time at nominal speed after the ramp (kept from the design), s */
  double rho_ref, nu_ref; /* reference fluid: kg/m^3, mm^2/s */
  double beta_ref;        /* its beta_fl, N m s/rad */
  double rho_min, rho_max;/* search bounds, kg/m^3 */
  double nu_min, nu_max;  /* search bounds, mm^2/s */
  double ball_density;    /* kg/m^3 */
  double max_residual_m, max_pos_err_rad; /* constraints (INFINITY = none) */
  double ref_peak_m;      /* hypervolume reference point: J1, m */
  double ref_delay_s;     /* and J2 (= hold_s, "never synchronised"), s */
  int measured_drive;     /* drive.profile: accel_rad_s2 is the profile's mean to nominal speed */
  int has_temps;          /* fluid.temperature_min_c .. _max_c given */
  double t_min_c, t_max_c;/* the range (both DSG_CATALOGUE_T_C without one), degC */
  int n_temps;            /* temperatures across it (search.temperature_points; 1 without) */
  double search_vtc;      /* search.viscosity_vtc: the law of a searched (generic) fluid */
} dsg_problem;

/* Temperature k of n_temps across the problem's range, degC. */
double dsg_problem_temp(const dsg_problem *pb, int k);
/* Viscosity at temperature k of a searched fluid whose viscosity at
 * DSG_CATALOGUE_T_C is nu (mm^2/s): nu itself without a temperature range,
 * else Andrade's law through search.viscosity_vtc (fluid_law.h, vtc). A
 * point of the continuous search (and the knee) is no catalogue fluid, so
 * it gets the law of the family the search stands for, a silicone oil. */
double dsg_search_viscosity_at(const dsg_problem *pb, double nu, int k);
/* Which search bounds the fluid (rho, nu) sits on (within 1e-6 of the
 * range, log scale for nu): names the keys into buf ("" if none); returns
 * the count. */
int dsg_at_bound(const dsg_problem *pb, double rho, double nu, const char **keys, int max);

/* Why a point is infeasible (0 = feasible). */
enum dsg_infeasible {
  DSG_FEASIBLE = 0,
  DSG_NOT_SYNCHRONISED = 1,
  DSG_RESIDUAL = 2,    /* residual vibration above search.max_residual_m */
  DSG_POSITIONING = 4, /* |positioning error| above search.max_positioning_error_rad */
  DSG_FAILED = 8,      /* no result: the simulation failed (or, with DSG_INVALID, never ran) */
  DSG_INVALID = 16,    /* the design refuses the fluid (e.g. denser than the ball); with DSG_FAILED */
};

typedef struct dsg_point {
  double density_kg_m3, viscosity_mm2_s; /* the fluid */
  double beta_fl;                        /* transferred spin-up coefficient, N m s/rad */
  double peak_amplitude_m;               /* J1 */
  double sync_delay_s;                   /* J2; hold_s when never synchronised */
  double residual_amplitude_m, positioning_error_rad;
  int synchronised;
  int infeasible;                        /* dsg_infeasible bits, 0 = feasible */
} dsg_point;

/* Build the problem from a validated design: accel_rad_s2 (NAN: the
 * design's drive.accel_rad_s2) replaces the ramp acceleration and the run
 * ends hold_s after nominal speed, hold_s = drive.end_s - nominal / design
 * accel, so every acceleration has the same time to synchronise. Bounds
 * and constraints come from search.*; the reference fluid is the design's
 * fluid (beta_fl as set, e.g. by --set fluid.beta_fl=). Fails (message in
 * ctx) on bounds the validator would reject or a ramp that does not end
 * before drive.end_s. With drive.profile the run-up is the measured one:
 * accel_rad_s2 must be NAN and becomes the profile's mean acceleration to
 * nominal speed (measured_drive = 1). pb owns a design copy: free with
 * dsg_problem_free. */
int dsg_problem_init(ab_ctx *ctx, const ab_design *d, double accel_rad_s2, dsg_problem *pb);
void dsg_problem_free(dsg_problem *pb); /* NULL-safe, idempotent */

/* beta_fl of a fluid by the Ekman transfer of docs/model.md §4. */
double dsg_beta_for(const dsg_problem *pb, double rho, double nu);

/* Is the point feasible? */
static inline int dsg_feasible(const dsg_point *p) { return p->infeasible == 0; }

/* The worst of one fluid's points p[0..m) over temperature (m >= 1): the
 * largest J1, J2 and residual, the largest |positioning error|, infeasible
 * if any is (no numbers if any failed). Density, viscosity and beta_fl are
 * p[0]'s: the caller sets the fluid's own. */
dsg_point dsg_worst_case(const dsg_point *p, int m);

typedef struct dsg_evaluator {
  ab_ctx *ctx;           /* owned */
  ab_design *d;          /* owned copy of pb->base */
  ab_sim *sim;           /* owned; reused run to run */
  const dsg_problem *pb; /* borrowed */
  long n_evals;          /* simulations run */
  char why[512];         /* message of the last failed evaluation ("" after a good one) */
} dsg_evaluator;

/* One evaluator per thread. Returns AB_OK or AB_ERR_NOMEM/the failure of
 * creating the simulation (message in ctx, which may be NULL). */
int dsg_evaluator_init(ab_ctx *ctx, dsg_evaluator *ev, const dsg_problem *pb);
void dsg_evaluator_free(dsg_evaluator *ev); /* NULL-safe, idempotent */

/* Evaluate a fluid. A fluid the design rejects or a failing simulation is
 * not an error: the point comes back with DSG_FAILED and J1, J2 = NAN.
 * Always fills *out and returns AB_OK. */
int dsg_evaluate(dsg_evaluator *ev, double rho, double nu, dsg_point *out);

/* Evaluate a searched fluid (rho, nu at DSG_CATALOGUE_T_C) as the search
 * judges it: at each of pb->n_temps temperatures with
 * dsg_search_viscosity_at, the worst case (dsg_worst_case) into *out with
 * the fluid's own density, viscosity and beta_fl; one run without a range.
 * at (NULL, or room for pb->n_temps) gets the point at each temperature.
 * ev->why keeps the first failure's message. Always returns AB_OK. */
int dsg_evaluate_over_range(dsg_evaluator *ev, double rho, double nu, dsg_point *out,
                            dsg_point *at);

/* A run's time series for plots (malloc'd, n each; free with dsg_trace_free). */
typedef struct dsg_trace {
  dsg_point point;
  size_t n;
  double *t, *rotor_speed, *ball_speed, *amplitude; /* s, rad/s, rad/s, m */
} dsg_trace;

int dsg_trace_run(ab_ctx *ctx, const dsg_problem *pb, double rho, double nu, dsg_trace *out);
void dsg_trace_free(dsg_trace *tr);

#endif
