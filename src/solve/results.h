/* results.h -- how a run's per-ball outputs are laid out in ab_sim's
 * ball_extra array (filled by integrate.c, read by sim.c): quantity q of
 * ball k at sample i. A header of its own so that neither file reaches
 * into the other for it. */
#ifndef AB_SOLVE_RESULTS_H
#define AB_SOLVE_RESULTS_H

#include <stddef.h>

/* Per-ball outputs beyond psi and speed, in ball_extra, in this order. */
enum { SIM_BX_ANGLE, SIM_BX_RE, SIM_BX_CD, SIM_BX_NORMAL, SIM_BX_FLUID, SIM_BALL_EXTRA };
static inline size_t sim_bx(size_t n_out, int n_balls, int q, int k, size_t i) {
  return ((size_t)q * (size_t)n_balls + (size_t)k) * n_out + i;
}

#endif
