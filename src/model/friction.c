/* friction.c -- Coulomb, rolling resistance and static rolling friction.
 *
 * A bare sign function would make the right-hand side discontinuous at
 * v_r = 0 and stall the BDF step-size control; tanh(v_r / v_eps) turns
 * sticking into a stiff creep slower than v_eps, which CVODES handles.
 */
#include "friction.h"

double friction_force(const mdl_params *p, double normal, double v_r) {
  double sgn = tanh(v_r / p->v_eps);
  switch (p->friction_model) {
  case AB_FRICTION_NONE: return 0.0;
  case AB_FRICTION_COULOMB: return -p->mu * normal * sgn;
  case AB_FRICTION_ROLLING: return -p->mu_r * normal * sgn;
  case AB_FRICTION_STATIC_ROLLING: {
    double s = v_r / p->v_s;
    return -normal * (p->mu_r + (p->mu_s - p->mu_r) * exp(-s * s)) * sgn;
  }
  }
  return 0.0;
}
