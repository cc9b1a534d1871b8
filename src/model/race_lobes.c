/* race_lobes.c -- a race of radius R_b + a_n cos(n psi + theta_n).
 *
 * To first order in a_n the centrifugal field m_e Omega^2 R(psi) has a
 * tangential component -m_e Omega^2 dR/dpsi: the ball is pushed toward the
 * race's widest points, n stable spots per turn instead of a smooth track.
 */
#include "ball.h"

double race_lobes_force(const mdl_params *p, const mdl_ball *b, double psi, double omega) {
  if (!p->lobes_on) return 0.0;
  int n = p->lobe_n;
  return -b->m_e * omega * omega * n * p->lobe_a * sin(n * psi + p->lobe_phase);
}
