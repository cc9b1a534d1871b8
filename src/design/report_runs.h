/* report_runs.h -- the simulations a fluid design report shows beyond the
 * search's own: run-ups of the design's fluid, the knee and the front's
 * ends, and the tabulated front points at 0.9 and 1.1 times their
 * viscosity. Run here, in the design layer, and handed to the report,
 * which only draws them. Output depends only on the inputs.
 */
#ifndef AB_DESIGN_REPORT_RUNS_H
#define AB_DESIGN_REPORT_RUNS_H

#include "design/optimise.h"

#define DSG_FRONT_ROWS 16 /* tabulated points per front */
#define DSG_MAX_TRACES 4

/* What a run-up stands for: the report names and colours it by this. */
enum dsg_trace_role { DSG_TRACE_DESIGN, DSG_TRACE_KNEE, DSG_TRACE_SHORTEST, DSG_TRACE_LOWEST, DSG_N_TRACE_ROLES };

typedef struct dsg_traces {
  int n;
  dsg_trace tr[DSG_MAX_TRACES];
  int role[DSG_MAX_TRACES]; /* enum dsg_trace_role */
} dsg_traces;

/* The front's tabulated rows with the peak at +-10 % viscosity. */
typedef struct dsg_front_rows {
  size_t n;
  size_t pos[DSG_FRONT_ROWS];               /* positions in the front, ascending */
  dsg_point lo[DSG_FRONT_ROWS], hi[DSG_FRONT_ROWS]; /* at 0.9 nu and 1.1 nu */
} dsg_front_rows;

/* Everything an optimise report shows, per acceleration of the study. */
typedef struct dsg_study_shown {
  int n;
  dsg_traces traces[DSG_MAX_ACCELS];
  dsg_front_rows rows[DSG_MAX_ACCELS]; /* n = 0 for an empty front */
} dsg_study_shown;

/* Positions in front (of m points of pts) of at most max rows: both ends,
 * the knee, and points nearest evenly spaced arc lengths along the front
 * (objectives scaled to the front's range), ascending. */
size_t dsg_thin_front(const dsg_point *pts, const size_t *front, size_t m, int knee, size_t max,
                      size_t *pos);
/* Run-ups of the design's fluid, then (knee >= 0) of pts[front[knee]] and
 * of the front's two ends, each fluid once. A run that fails is left out
 * (ctx is cleared): a missing curve, not a failed report. */
void dsg_traces_run(ab_ctx *ctx, const dsg_problem *pb, const dsg_point *pts, const size_t *front,
                    size_t n_front, int knee, dsg_traces *out);
void dsg_traces_free(dsg_traces *t);
/* The trace of a role, or NULL. */
const dsg_trace *dsg_traces_find(const dsg_traces *t, int role);
/* Thin the search's front and evaluate each row at 0.9 and 1.1 nu, judged
 * as the search judges (dsg_evaluate_search_batch: worst case over the
 * temperature range; n_threads as dsg_evaluate_batch). */
int dsg_front_rows_run(ab_ctx *ctx, const dsg_search *r, const dsg_problem *pb, int n_threads,
                       dsg_front_rows *out);
/* All of it for a study; free with dsg_study_shown_free (also on failure). */
int dsg_study_shown_run(ab_ctx *ctx, const dsg_study *s, int n_threads, dsg_study_shown *out);
void dsg_study_shown_free(dsg_study_shown *out);

#endif
