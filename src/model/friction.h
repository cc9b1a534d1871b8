/* friction.h -- friction of the race on a ball (docs/model.md §2 table). */
#ifndef AB_MODEL_FRICTION_H
#define AB_MODEL_FRICTION_H

#include "params.h"

/* Friction force along the track, N, for normal load N (N) and slip speed
 * v_r = R (omega_b - Omega) (m/s). sgn is regularised as tanh(v_r / v_eps). */
double friction_force(const mdl_params *p, double normal, double v_r);

#endif
