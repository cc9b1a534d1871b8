/* drive.h -- the prescribed rotor motion phi_R(t), Omega(t), alpha(t).
 *
 * Either the design's ramp (0 -> nominal at constant acceleration, then
 * constant speed) or a piecewise cubic on increasing breaks, which is how a
 * smoothed recorded rotor angle reaches the model (the fitting of that
 * spline lives in the solver layer; the model only evaluates it).
 */
#ifndef AB_MODEL_DRIVE_H
#define AB_MODEL_DRIVE_H

enum { MDL_DRIVE_RAMP, MDL_DRIVE_PIECEWISE };

typedef struct mdl_drive {
  int kind;
  double accel, nominal; /* ramp: rad/s^2, rad/s */
  /* piecewise: n intervals between breaks[0] < ... < breaks[n];
   * coef[4i..4i+3] are the Taylor coefficients phi, phi', phi''/2, phi'''/6
   * at interval i's midpoint (where a cubic spline's third derivative is
   * unambiguous) */
  int n;
  const double *breaks;
  const double *coef;
} mdl_drive;

void mdl_drive_eval(const mdl_drive *d, double t, double *phi, double *omega, double *alpha);
/* Time the rotor first reaches its nominal speed (ramp: nominal / accel). */
double mdl_drive_t_nominal(const mdl_drive *d);

#endif
