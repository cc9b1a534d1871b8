/* results.h -- how a run's per-ball outputs are laid out in ab_sim's
 * ball_extra and sensitivity arrays (filled by integrate.c, read by sim.c):
 * quantity q of ball k at sample i. A header of its own so that neither file reaches
 * into the other for it. */
#ifndef AB_SOLVE_RESULTS_H
#define AB_SOLVE_RESULTS_H

#include <stddef.h>

/* Per-ball outputs beyond psi and speed, in ball_extra, in this order. */
enum { SIM_BX_ANGLE, SIM_BX_RE, SIM_BX_CD, SIM_BX_NORMAL, SIM_BX_FLUID, SIM_BALL_EXTRA };
static inline size_t sim_bx(size_t n_out, int n_balls, int q, int k, size_t i) {
  return ((size_t)q * (size_t)n_balls + (size_t)k) * n_out + i;
}

/* Sensitivities (sens_psi, sens_speed): ball k's block of n_out x n_sens,
 * row-major, one after the other, so ball 0's block is what
 * ab_sim_sens_psi has always returned. Index of sample i, parameter 0. */
static inline size_t sim_sens_at(size_t n_out, int n_sens, int k, size_t i) {
  return ((size_t)k * n_out + i) * (size_t)n_sens;
}

#endif
