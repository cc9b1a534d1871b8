/* ball_normal.c -- the load that friction acts through (docs/model.md §2).
 *
 * N_r = m_b R omega_b^2 - rho_fl V R omega_fl^2 - (m_b - rho_fl V) a_n is the
 * outer race's push (the fluid's pressure field takes its share); the groove
 * floor carries the buoyancy-corrected weight, the axis being vertical.
 */
#include "ball.h"

double ball_normal_load(const mdl_params *p, const mdl_ball *b, double omega_b,
                        double omega_fl, double a_n, double *n_race) {
  double rho_V = p->rho_fl * b->V;
  double nr = b->m_b * b->R * omega_b * omega_b - rho_V * b->R * omega_fl * omega_fl -
              (b->m_b - rho_V) * a_n;
  if (n_race) *n_race = nr;
  double radial = fmax(nr, 0.0), weight = b->m_e * MDL_GRAVITY;
  return sqrt(radial * radial + weight * weight);
}
