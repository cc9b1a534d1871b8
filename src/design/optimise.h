/* optimise.h -- the fluid design study of `autobal optimise`: one Pareto
 * front per run-up acceleration, optionally with a catalogue of real fluids
 * evaluated at each acceleration (and used as extra starting points), and
 * the knee point of each front with the reason it was chosen.
 */
#ifndef AB_DESIGN_OPTIMISE_H
#define AB_DESIGN_OPTIMISE_H

#include <stddef.h>

#include "search.h"
#include "sweep.h"

#define DSG_MAX_ACCELS 16

typedef struct dsg_study_front {
  dsg_problem problem;  /* owned */
  dsg_search search;    /* owned */
  int have_sweep;
  dsg_sweep sweep;      /* the catalogue at this acceleration (have_sweep) */
  char knee_why[1024];  /* a few sentences: why the knee, what it trades, how robust */
  dsg_point knee_lo, knee_hi; /* the knee's density at 0.9 and 1.1 times its viscosity */
  /* with a temperature range: the knee at each of problem.n_temps
   * temperatures, as the search judged it (a fluid following
   * search.viscosity_vtc, dsg_search_viscosity_at); its worst case is the
   * knee's J1 and J2 */
  int n_knee_temps;
  dsg_point knee_temps[DSG_MAX_TEMPS];
} dsg_study_front;

typedef struct dsg_study {
  int n;                /* accelerations */
  dsg_study_front front[DSG_MAX_ACCELS];
  long evaluations;     /* all simulations, searches and sweeps */
  double wall_time_s;
} dsg_study;

/* Run the search at each of accels[0..n) (NAN: the design's acceleration),
 * n <= DSG_MAX_ACCELS. With a catalogue (may be NULL) its fluids are
 * evaluated at every acceleration and those inside the bounds seed the
 * search (so the front is never worse than the catalogue; in the search a
 * seed is judged as any searched fluid, by search.viscosity_vtc, in the
 * catalogue table by its own law). The knee is also run at 0.9 and 1.1
 * times its viscosity (judged as the search judges), to show how sharp a
 * minimum it sits on. *out owns everything (dsg_study_free), also after a
 * failure. */
int dsg_study_run(ab_ctx *ctx, const ab_design *d, int n, const double *accels,
                  const dsg_catalogue *cat, const dsg_search_options *o, dsg_study *out);
void dsg_study_free(dsg_study *s); /* NULL-safe, idempotent */

/* Why the knee of s (a front of at least one point) was chosen, in words,
 * with the local trade-off towards its neighbours. */
void dsg_knee_explain(const dsg_search *s, char *buf, size_t n);

#endif
