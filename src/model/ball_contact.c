/* ball_contact.c -- balls sharing a race may not pass through each other.
 *
 * A stiff penalty on the chord between centres, 2 R sin(|dpsi| / 2) >= d,
 * with damping on the approach; its tangential component pushes the pair
 * apart. CVODES's BDF takes the stiffness; balls in separate races never
 * interact.
 */
#include "ball.h"

void ball_contact_forces(const mdl_params *p, const double *psi, const double *speed,
                         double *force) {
  for (int i = 0; i < p->n_balls; i++) {
    for (int j = i + 1; j < p->n_balls; j++) {
      const mdl_ball *bi = &p->ball[i], *bj = &p->ball[j];
      if (bi->race != bj->race) continue;
      double dpsi = remainder(psi[j] - psi[i], 2.0 * M_PI); /* (-pi, pi] */
      double R = 0.5 * (bi->R + bj->R), d = 0.5 * (bi->d + bj->d);
      double half = 0.5 * fabs(dpsi);
      double overlap = d - 2.0 * R * sin(half);
      if (overlap <= 0) continue;
      double dir = dpsi >= 0 ? 1.0 : -1.0; /* j ahead of i: push j forward */
      double approach = -R * cos(half) * dir * (speed[j] - speed[i]);
      double push = p->contact_k * overlap + p->contact_c * approach;
      if (push <= 0) continue; /* contacts push, never pull */
      double tangential = push * cos(half);
      force[j] += dir * tangential;
      force[i] -= dir * tangential;
    }
  }
}
