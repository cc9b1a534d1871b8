/* rotor.c -- unbalance and isotropic elastic support of the rotor. */
#include "rotor.h"

double complex rotor_unbalance_force(const mdl_params *p, double omega, double alpha) {
  return p->unbalance * (omega * omega - I * alpha);
}

double complex rotor_support_force(const mdl_params *p, double complex w, double complex w_dot,
                                   double complex sigma, double omega) {
  double complex f = p->k * w + p->c * (w_dot + I * omega * w);
  if (p->bushing_on) f += p->k2 * (w - sigma);
  return f;
}
