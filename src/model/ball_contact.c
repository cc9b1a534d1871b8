/* ball_contact.c -- balls sharing a race may not pass through each other.
 *
 * A stiff penalty on the chord between centres, 2 R sin(|dpsi| / 2) >= d,
 * with damping on the approach; its tangential component pushes the pair
 * apart. CVODES's BDF takes the stiffness; balls in separate races never
 * interact.
 *
 * The onset is smooth (CONTACT_WIDTH_M): balls dragged alike rest against
 * each other at almost no force, i.e. on the contact's onset, for seconds,
 * and a kink there stalls CVODES's sensitivity corrector (the two-ball
 * spindle's beta_fl sensitivity took more than 1e5 steps by 3.5 s, the
 * state alone 1e4 for the whole run). 5 um of overlap is 1e-4 rad of psi
 * on a 45 mm track, far below a camera's noise.
 */
#include "ball.h"

#define CONTACT_WIDTH_M 5e-6 /* the contact's onset is smoothed over this overlap */

/* w log(1 + e^(x / w)): max(x, 0) with its kink rounded over w. */
static double smooth_positive(double x, double w) {
  double z = x / w;
  return z > 30 ? x : w * log1p(exp(z));
}

void ball_contact_forces(const mdl_params *p, const double *psi, const double *speed,
                         double *force) {
  const double w = CONTACT_WIDTH_M;
  for (int i = 0; i < p->n_balls; i++) {
    for (int j = i + 1; j < p->n_balls; j++) {
      const mdl_ball *bi = &p->ball[i], *bj = &p->ball[j];
      if (bi->race != bj->race) continue;
      double dpsi = remainder(psi[j] - psi[i], 2.0 * M_PI); /* (-pi, pi] */
      double R = 0.5 * (bi->R + bj->R), d = 0.5 * (bi->d + bj->d);
      double half = 0.5 * fabs(dpsi);
      double overlap = d - 2.0 * R * sin(half);
      if (overlap < -30 * w) continue; /* apart: e^-30 of a force is none */
      double dir = dpsi >= 0 ? 1.0 : -1.0; /* j ahead of i: push j forward */
      double approach = -R * cos(half) * dir * (speed[j] - speed[i]);
      double engaged = 1 / (1 + exp(-overlap / w)); /* 0 apart, 1 in contact */
      double push = p->contact_k * smooth_positive(overlap, w) + p->contact_c * approach * engaged;
      /* contacts push, never pull */
      push = engaged * smooth_positive(push, 0.01 * p->contact_k * w);
      double tangential = push * cos(half);
      force[j] += dir * tangential;
      force[i] -= dir * tangential;
    }
  }
}
