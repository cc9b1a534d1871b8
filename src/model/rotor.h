/* rotor.h -- forces on the rotor centre, in the rotor-fixed frame.
 *
 * The rotor's displacement is carried in the frame that turns with the
 * rotor, w = (x + i y) e^{-i phi_R}: the synchronous response is then
 * constant, and CVODES takes long steps once the ball has settled instead of
 * resolving every revolution. The equations are those of docs/model.md §2,
 * multiplied through by e^{-i phi_R}; nothing is neglected.
 */
#ifndef AB_MODEL_ROTOR_H
#define AB_MODEL_ROTOR_H

#include <complex.h>

#include "params.h"

/* Unbalance force m_u r_u (Omega^2 - i alpha), rotor frame, N. */
double complex rotor_unbalance_force(const mdl_params *p, double omega, double alpha);
/* Support (bushing) force k w + c (w' + i Omega w) [+ Maxwell branch k2 (w - sigma)]. */
double complex rotor_support_force(const mdl_params *p, double complex w, double complex w_dot,
                                   double complex sigma, double omega);
/* Rate of the Maxwell branch's internal displacement sigma (rotor frame). */
double complex bushing_internal_rate(const mdl_params *p, double complex w, double complex sigma,
                                     double omega);
/* Race eccentricity: the race centre's acceleration relative to the rotor
 * centre (rotor frame), and the force it adds on the rotor. Zero when off. */
double complex race_eccentricity_accel(const mdl_params *p, double omega, double alpha);
double complex race_eccentricity_force(const mdl_params *p, double omega, double alpha);

#endif
