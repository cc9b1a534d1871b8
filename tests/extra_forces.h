/* extra_forces.h -- physics outside the model's library, written for the
 * test-only force hook (mdl_extra_force) in the fixed frame, shared by the
 * tests that diagnose it (test_diagnose_outside) and those that check a
 * correction family against it (test_corrections). */
#ifndef AB_TESTS_EXTRA_FORCES_H
#define AB_TESTS_EXTRA_FORCES_H

#include <math.h>

#include "model/params.h"

#define EXTRA_UNBALANCE_GROWTH 0.15 /* of m_u r_u over the run, along the mark */

/* The force of an unbalance change of dU_kg_m along the mark: rotating
 * with the rotor, with its angular acceleration's part. */
static inline void unbalance_shift(double dU_kg_m, const mdl_extra_state *s, double *rotor) {
  double w2 = s->omega * s->omega;
  rotor[0] += dU_kg_m * (w2 * cos(s->phi) + s->alpha * sin(s->phi));
  rotor[1] += dU_kg_m * (w2 * sin(s->phi) - s->alpha * cos(s->phi));
}

/* The unbalance changes by share m_u r_u t / t_end along its mark (grown
 * by EXTRA_UNBALANCE_GROWTH: a shaft's thermal bow, a shifting load). */
static inline void unbalance_change(double share, const mdl_params *p, const mdl_extra_state *s, double *rotor) {
  unbalance_shift(share * p->unbalance * s->t / p->end, s, rotor);
}

static inline void growing_unbalance(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball,
                                     double *rotor, double *fluid) {
  (void)u, (void)ball, (void)fluid;
  unbalance_change(EXTRA_UNBALANCE_GROWTH, p, s, rotor);
}

/* The unbalance jumps by 6 % along its mark at 12 s, over half a second
 * (a load that shifts): unbalance_time's powers of t cannot follow it. */
#define EXTRA_JUMP_SHARE 0.06
#define EXTRA_JUMP_AT_S 12.0
#define EXTRA_JUMP_WIDTH_S 0.5
static inline void unbalance_jump(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball,
                                  double *rotor, double *fluid) {
  (void)u, (void)ball, (void)fluid;
  double share = EXTRA_JUMP_SHARE * 0.5 * (1 + tanh((s->t - EXTRA_JUMP_AT_S) / EXTRA_JUMP_WIDTH_S));
  unbalance_shift(share * p->unbalance, s, rotor);
}

/* The unbalance falls by 10 % over the run (a load that is flung off). */
static inline void shrinking_unbalance(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball,
                                       double *rotor, double *fluid) {
  (void)u, (void)ball, (void)fluid;
  unbalance_change(-0.10, p, s, rotor);
}

/* Dry friction in the rotor's bearing (a rub, a seal on the shaft): a
 * force of 0.2 N against the whirl's velocity in the fixed frame,
 * whatever its speed. Neither the bushing nor any linear support term has
 * this form. In support_law's units it is 0.2 N / (k eps) = 0.2 N /
 * (omega_1^2 m_u r_u): 15.625 % on the reference rig, 5.56 % on the
 * washer-like drum. */
static inline void bearing_friction(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball,
                                    double *rotor, double *fluid) {
  (void)u, (void)p, (void)ball, (void)fluid;
  double force_n = 0.2, v_smooth_m_s = 2e-4, speed = hypot(hypot(s->vx, s->vy), v_smooth_m_s);
  rotor[0] += -force_n * s->vx / speed;
  rotor[1] += -force_n * s->vy / speed;
}

#endif
