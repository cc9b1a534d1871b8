/* race_eccentricity.c -- race centre offset by epsilon at rotor angle theta.
 *
 * The race centre sits at w + eps e^{i theta} in the rotor frame, so in the
 * fixed frame it accelerates by eps e^{i theta} (i alpha - Omega^2) relative
 * to the rotor centre; the balls feel that, and the rotor carries the
 * balls' and fluid's share (m_fl + m_b) eps (Omega^2 - i alpha) e^{i theta}.
 * The ball's equilibrium then moves off pi: a positioning error.
 */
#include "rotor.h"

double complex race_eccentricity_accel(const mdl_params *p, double omega, double alpha) {
  if (!p->ecc_on) return 0;
  return p->ecc_eps * cexp(I * p->ecc_theta) * (I * alpha - omega * omega);
}

double complex race_eccentricity_force(const mdl_params *p, double omega, double alpha) {
  if (!p->ecc_on) return 0;
  double carried = 0;
  for (int j = 0; j < p->n_races; j++) carried += p->race[j].m_fl;
  for (int k = 0; k < p->n_balls; k++) carried += p->ball[k].m_b;
  return carried * p->ecc_eps * (omega * omega - I * alpha) * cexp(I * p->ecc_theta);
}
