/* design_json.h -- the fluid design results as JSON members (for
 * `autobal optimise --json`, `autobal sweep --json` and autobal-mpi-sweep).
 * Every function writes into an object the caller has opened.
 */
#ifndef AB_DESIGN_DESIGN_JSON_H
#define AB_DESIGN_DESIGN_JSON_H

#include "io/json.h"
#include "optimise.h"

/* "a, b" naming the reasons in the dsg_infeasible bits ("" when feasible). */
const char *dsg_infeasible_text(int flags, char *buf, size_t n);

/* The members density_kg_m3, viscosity_mm2_s, beta_fl, peak_amplitude_m,
 * sync_delay_s, residual_amplitude_m, positioning_error_rad, synchronised
 * (and, with feasibility set, feasible and infeasible_because). */
void dsg_json_point_members(json_writer *w, const dsg_point *p, int feasibility);

/* What every result states: the reference fluid of the beta transfer, the
 * bounds, the constraints and how unsynchronised runs count. */
void dsg_json_problem(json_writer *w, const dsg_problem *pb);

/* fronts, hypervolume, knee, catalogue (if swept), evaluations, wall_time_s. */
/* "at_bound": the search.* bound keys the fluid p sits on ([] if none). */
void dsg_json_at_bound(json_writer *w, const dsg_problem *pb, const dsg_point *p);

void dsg_json_study(json_writer *w, const dsg_study *s, const dsg_catalogue *cat);

/* "sweeps": one entry per problem with every fluid of the catalogue, the
 * non-dominated ones and the hypervolumes. */
void dsg_json_sweeps(json_writer *w, int n, const dsg_problem *pb, const dsg_sweep *sw,
                     const dsg_catalogue *cat);

#endif
