/* extra_forces.h -- physics outside the model's library, written for the
 * test-only force hook (mdl_extra_force) in the fixed frame, shared by the
 * tests that diagnose it (test_diagnose_outside) and those that check a
 * correction family against it (test_corrections). */
#ifndef AB_TESTS_EXTRA_FORCES_H
#define AB_TESTS_EXTRA_FORCES_H

#include <math.h>

#include "model/params.h"

#define EXTRA_UNBALANCE_GROWTH 0.15 /* of m_u r_u over the run, along the mark */

/* The unbalance grows by EXTRA_UNBALANCE_GROWTH m_u r_u t / t_end along
 * its mark (a shaft's thermal bow, a shifting load): a force rotating with
 * the rotor, with its angular acceleration's part. */
static inline void growing_unbalance(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball,
                                     double *rotor, double *fluid) {
  (void)u, (void)ball, (void)fluid;
  double dU = EXTRA_UNBALANCE_GROWTH * p->unbalance * s->t / p->end, w2 = s->omega * s->omega;
  rotor[0] += dU * (w2 * cos(s->phi) + s->alpha * sin(s->phi));
  rotor[1] += dU * (w2 * sin(s->phi) - s->alpha * cos(s->phi));
}

#endif
