/* sweep.h -- a catalogue of real fluids, and every fluid of it evaluated on
 * a design (one dsg_problem, i.e. one run-up acceleration).
 *
 * A catalogue is a CSV file: '#' comment lines, then the header
 * name,density_kg_m3,viscosity_mm2_s,source (any order; optional columns
 * viscosity_law and law_source, fluid_law.h; columns named note_* are
 * ignored), one fluid per row. Errors name the file, line and column.
 *
 * With a temperature range in the design (fluid.temperature_min_c ..
 * _max_c), every fluid is evaluated at search.temperature_points
 * temperatures across it and judged by its worst case: the largest J1 and
 * J2, infeasible if any temperature is.
 */
#ifndef AB_DESIGN_SWEEP_H
#define AB_DESIGN_SWEEP_H

#include <stddef.h>

#include "fluid_law.h"
#include "objectives.h"

typedef struct dsg_fluid {
  char *name;             /* malloc'd */
  double density_kg_m3;
  double viscosity_mm2_s; /* kinematic, at DSG_CATALOGUE_T_C */
  char *source;           /* malloc'd, may be "" */
  int line;               /* line in the file */
  dsg_visc_law law;       /* viscosity over temperature (column viscosity_law) */
  char *law_source;       /* malloc'd, may be "" (column law_source) */
} dsg_fluid;

typedef struct dsg_catalogue {
  dsg_fluid *fluid;
  size_t n;
  char *path;             /* malloc'd */
  char **warning;         /* values far outside their typical range ("FILE:LINE: ..."), malloc'd */
  size_t n_warning;
} dsg_catalogue;

/* Read a catalogue. Fails with AB_ERR_IO, AB_ERR_PARSE ("FILE:LINE: ...":
 * missing header or column, unknown column, wrong field count, a number
 * that is not one, density or viscosity not positive, empty name) or
 * AB_ERR_NOMEM; *out is then empty. */
int dsg_catalogue_load(ab_ctx *ctx, const char *path, dsg_catalogue *out);
void dsg_catalogue_free(dsg_catalogue *c); /* NULL-safe, idempotent */

typedef struct dsg_sweep {
  double accel_rad_s2;
  size_t n;               /* = catalogue size */
  dsg_point *points;      /* one per fluid, catalogue order */
  unsigned char *in_bounds; /* 1: inside the design's search.* bounds */
  size_t *front;          /* indices of non-dominated feasible fluids, J2 ascending */
  size_t n_front;
  size_t *front_in_bounds;/* the same among fluids inside the bounds */
  size_t n_front_in_bounds;
  double hypervolume_m_s;           /* of all feasible fluids */
  double hypervolume_in_bounds_m_s; /* of those inside the search bounds */
  double hypervolume_normalised;    /* all, over the reference box area */
  double ref_peak_m, ref_delay_s;
  double wall_time_s;
  /* over temperature: n_temps temperatures (1 = the catalogue's only) and
   * each fluid's point at each, fluid-major (n x n_temps) */
  size_t n_temps;
  double *temps_c;
  dsg_point *temp_points;
  char **why;             /* per fluid: why it failed (malloc'd), or NULL */
} dsg_sweep;

/* Evaluate every fluid (a parallel batch, n_threads 0: OpenMP's default).
 * Fluids the design rejects (e.g. denser than the ball) come back as
 * DSG_FAILED points, not errors. *out owns its arrays (dsg_sweep_free). */
int dsg_sweep_run(ab_ctx *ctx, const dsg_problem *pb, const dsg_catalogue *c, int n_threads,
                  dsg_sweep *out);
/* The same from points already evaluated elsewhere (an MPI gather):
 * takes a copy of points[0..c->n) and computes bounds, fronts, hypervolumes. */
int dsg_sweep_from_points(ab_ctx *ctx, const dsg_problem *pb, const dsg_catalogue *c,
                          const dsg_point *points, dsg_sweep *out);
/* The same from every fluid's points at each of pb->n_temps temperatures
 * (fluid-major, n x n_temps, evaluated at dsg_fluid_viscosity_at): each
 * fluid judged by its worst case, failures explained (a failed fluid is run
 * once more here to get its message). */
int dsg_sweep_from_temp_points(ab_ctx *ctx, const dsg_problem *pb, const dsg_catalogue *c,
                               const dsg_point *temp_points, dsg_sweep *out);
/* Viscosity of fluid f at temperature k of pb: the catalogue's without a
 * temperature range, else its law's (NAN outside a table), mm^2/s. */
double dsg_fluid_viscosity_at(const dsg_problem *pb, const dsg_fluid *f, int k);
void dsg_sweep_free(dsg_sweep *s); /* NULL-safe, idempotent */

#endif
