/* ball.h -- forces on a ball along its track other than drag and friction. */
#ifndef AB_MODEL_BALL_H
#define AB_MODEL_BALL_H

#include "params.h"

/* Race form irregularity: -m_e Omega^2 n a_n sin(n psi + theta_n), N. */
double race_lobes_force(const mdl_params *p, const mdl_ball *b, double psi, double omega);
/* Penalty contact of balls in one race; adds the tangential force on each
 * ball (N) to force[]. psi and speed are per ball. */
void ball_contact_forces(const mdl_params *p, const double *psi, const double *speed,
                         double *force);
/* Normal force of the outer race on the ball and total contact load (N),
 * from the ball's and fluid's speeds and the race centre's normal
 * acceleration a_n (m/s^2). */
double ball_normal_load(const mdl_params *p, const mdl_ball *b, double omega_b,
                        double omega_fl, double a_n, double *n_race);

#endif
