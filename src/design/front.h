/* front.h -- Pareto fronts of two minimised objectives (J1 = peak whirl
 * amplitude, J2 = synchronisation delay): non-dominated filtering, the exact
 * 2-D hypervolume against a fixed reference point, and the knee point.
 *
 * Every function reads dsg_point arrays and refers to points by index, so
 * the caller's array order (the evaluation order) is never disturbed. Ties
 * are broken by index: the output depends only on the input, never on
 * qsort's instability.
 */
#ifndef AB_DESIGN_FRONT_H
#define AB_DESIGN_FRONT_H

#include <stddef.h>

#include "objectives.h"

/* Does a dominate b (no worse in both objectives, better in one)? */
int dsg_dominates(const dsg_point *a, const dsg_point *b);

/* Indices of the feasible, non-dominated points of pts[0..n) into idx
 * (room for n), ordered by J2 ascending (so J1 descending). Of points with
 * equal objectives only the first (lowest index) is kept. Returns the
 * count, or (size_t)-1 when out of memory. */
size_t dsg_front_filter(const dsg_point *pts, size_t n, size_t *idx);

/* Area dominated by the points idx[0..m) (any points, any order; infeasible
 * ones ignored) and bounded by the reference point (ref_j1 m, ref_j2 s):
 * the Lebesgue measure of { z : some point <= z <= ref }, in m s. Points not
 * strictly better than the reference in both objectives add nothing.
 * idx NULL means pts[0..m). Returns -1 when out of memory. */
double dsg_hypervolume(const dsg_point *pts, const size_t *idx, size_t m, double ref_j1,
                       double ref_j2);

/* The knee of a front (idx as from dsg_front_filter, J2 ascending): the
 * point farthest below the straight line between the front's two ends,
 * both objectives scaled to [0, 1] over the front. With fewer than three
 * points, or when no point lies below that line, the point nearest the
 * ideal corner (min J1, min J2) in the same scaling. Returns the position
 * in idx (-1 for an empty front); *distance gets the scaled distance below
 * the line (0 in the fallback cases), *rule a static text naming the rule
 * that chose it ("farthest from the line between the ends", "only point",
 * "nearest the ideal point"). Either may be NULL. */
int dsg_knee(const dsg_point *pts, const size_t *idx, size_t m, double *distance,
             const char **rule);

#endif
