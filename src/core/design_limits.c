/* design_limits.c -- the range of one key over which a design stays valid
 * with its other values fixed: the validator's cross-key rules (design.c)
 * turned into bounds, so that a fit, which sets values without validating
 * each one, cannot walk out of the physical designs.
 *
 * Why: the diagnosis fits the ball's mass as a nuisance (a real rig's
 * geometry is never the design's). On a recording with a strongly
 * hardening support the base fit drove it to its factor-50 bound, a ball
 * of 157 kg/m^3 in a fluid of 760: the model ran (it does not validate per
 * run), and every candidate then failed validation. The one rule today is
 * buoyancy: every ball denser than the fluid (m_e = (rho_b - rho_fl) V > 0).
 */
#include <math.h>

#include "design.h"

#define LIMIT_MARGIN 1e-6 /* stay strictly inside a strict inequality */

double des_ball_field(const ab_design *d, int k, int field, int shared) {
  double v = d->value[AB_KEY_BALL_FIELD(k, field)];
  return isnan(v) ? d->value[shared] : v;
}

double des_sphere_m3(double d_mm) { return M_PI / 6 * pow(d_mm * 1e-3, 3); }

/* The densest ball's ceiling on the fluid density, kg/m^3. */
static double lightest_ball_density(const ab_design *d) {
  double rho = d->value[AB_KEY_BALL_DENSITY];
  int count = (int)d->value[AB_KEY_BALL_COUNT];
  for (int k = 0; k < count && k < AB_MAX_BALLS; k++) {
    double m_g = des_ball_field(d, k, 0, AB_KEY_BALL_MASS), d_mm = des_ball_field(d, k, 1, AB_KEY_BALL_DIAMETER);
    if (!isnan(m_g) && !isnan(d_mm)) rho = fmin(rho, 1e-3 * m_g / des_sphere_m3(d_mm));
  }
  return rho;
}

/* Does a mass (field 0) or diameter (field 1) key belong to ball k, the
 * shared ball.* key counting for every ball without its own value? */
static int is_ball_key(const ab_design *d, int id, int k, int field, int shared) {
  return id == AB_KEY_BALL_FIELD(k, field) || (id == shared && isnan(d->value[AB_KEY_BALL_FIELD(k, field)]));
}

void des_key_limits(const ab_design *d, int id, double *lo, double *hi) {
  double rho_fl = d->value[AB_KEY_FLUID_DENSITY], grow = 1 + LIMIT_MARGIN;
  if (id == AB_KEY_FLUID_DENSITY) *hi = fmin(*hi, lightest_ball_density(d) / grow);
  if (id == AB_KEY_BALL_DENSITY) *lo = fmax(*lo, rho_fl * grow);
  int count = (int)d->value[AB_KEY_BALL_COUNT];
  for (int k = 0; k < count && k < AB_MAX_BALLS; k++) {
    double m_g = des_ball_field(d, k, 0, AB_KEY_BALL_MASS), d_mm = des_ball_field(d, k, 1, AB_KEY_BALL_DIAMETER);
    if (isnan(m_g) || isnan(d_mm)) continue; /* diameter from the density: its own rule above */
    if (is_ball_key(d, id, k, 0, AB_KEY_BALL_MASS)) *lo = fmax(*lo, 1e3 * rho_fl * des_sphere_m3(d_mm) * grow);
    if (is_ball_key(d, id, k, 1, AB_KEY_BALL_DIAMETER))
      *hi = fmin(*hi, 1e3 * cbrt(1e-3 * m_g / (rho_fl * grow) / (M_PI / 6)));
  }
}
