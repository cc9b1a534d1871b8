/* candidates.c -- the physics a design may leave out, one entry per effect:
 * where its signature shows (weights per phase), when it applies, and how
 * to switch it on with start values and the parameters to fit.
 *
 * Start values are deliberately generic (what an engineer would guess
 * without knowing the answer): the fit, not the start, must find the value.
 */
#include <math.h>
#include <stdio.h>

#include "core/design.h"
#include "diagnose.h"

static double value(const ab_design *d, int key) { return d->value[key]; }

static int set(ab_ctx *ctx, ab_design *d, const char *key, double v) {
  return ab_design_set_number(ctx, d, key, v);
}

static int set_text(ab_ctx *ctx, ab_design *d, const char *key, const char *v) {
  return ab_design_set(ctx, d, key, v);
}

/* ---- drag_reynolds: constant C_D replaced by the wall-contact law ---- */
static int drag_applicable(const ab_design *d) { return (int)value(d, AB_KEY_DRAG_LAW) == AB_DRAG_CONSTANT; }
static int drag_apply(ab_ctx *ctx, ab_design *d, const dx_mismatch *m, int *n, const char **extra, int *drops_mu) {
  (void)m, (void)drops_mu;
  *n = 1;
  extra[0] = "drag.wall_kappa_inf";
  return set_text(ctx, d, "drag.law", "wall");
}

/* ---- rolling_friction: Coulomb sliding replaced by rolling resistance ---- */
static int friction_is(const ab_design *d, int model) { return (int)value(d, AB_KEY_FRICTION_MODEL) == model; }
static int rolling_applicable(const ab_design *d) {
  return friction_is(d, AB_FRICTION_NONE) || friction_is(d, AB_FRICTION_COULOMB);
}
static int rolling_apply(ab_ctx *ctx, ab_design *d, const dx_mismatch *m, int *n, const char **extra, int *drops_mu) {
  (void)m;
  /* A typical rolling resistance, not the Coulomb fit's mu: fitted with the
   * wrong law, mu is biased, and its bounds would exclude the answer. */
  *n = 1;
  extra[0] = "friction.mu_r";
  *drops_mu = 1;
  int s = set_text(ctx, d, "friction.model", "rolling");
  return s ? s : set(ctx, d, "friction.mu_r", 1e-3);
}

/* ---- static_rolling_friction: rolling with a break-away peak ---- */
static int static_applicable(const ab_design *d) { return !friction_is(d, AB_FRICTION_STATIC_ROLLING); }
static int static_apply(ab_ctx *ctx, ab_design *d, const dx_mismatch *m, int *n, const char **extra, int *drops_mu) {
  (void)m;
  /* from a fitted rolling model its mu_r, else a typical value (see above) */
  double mu_r = friction_is(d, AB_FRICTION_ROLLING) ? value(d, AB_KEY_FRICTION_MU_R) : 1e-3;
  *n = 2;
  extra[0] = "friction.mu_r";
  extra[1] = "friction.mu_s";
  *drops_mu = 1;
  int s = set_text(ctx, d, "friction.model", "static_rolling");
  if (!s) s = set(ctx, d, "friction.mu_r", mu_r);
  return s ? s : set(ctx, d, "friction.mu_s", 5 * mu_r);
}

/* ---- race_eccentricity ---- */
static int ecc_applicable(const ab_design *d) { return value(d, AB_KEY_ECC_ON) == 0; }
static int ecc_apply(ab_ctx *ctx, ab_design *d, const dx_mismatch *m, int *n, const char **extra, int *drops_mu) {
  (void)m, (void)drops_mu;
  *n = 2;
  extra[0] = "race_eccentricity.eps_um";
  extra[1] = "race_eccentricity.theta_rad";
  int s = set_text(ctx, d, "race_eccentricity.enabled", "true");
  return s ? s : set(ctx, d, "race_eccentricity.eps_um", 5);
}

/* ---- race_lobes: the order with the strongest n psi harmonic ---- */
static int lobes_applicable(const ab_design *d) { return value(d, AB_KEY_LOBES_ON) == 0; }
static int lobes_apply(ab_ctx *ctx, ab_design *d, const dx_mismatch *m, int *n, const char **extra, int *drops_mu) {
  (void)drops_mu;
  int best = 1;
  double best_amp = -1;
  for (int k = 1; k < 6; k++) { /* n = 2..6: n = 1 is what eccentricity does */
    double amp = 0;
    for (int ph = 0; ph < DX_N_PHASES; ph++)
      if (isfinite(m->phase[ph].harmonic[k])) amp += m->phase[ph].harmonic[k] * m->phase[ph].n_frames;
    if (amp > best_amp) best_amp = amp, best = k;
  }
  *n = 2;
  extra[0] = "race_lobes.amplitude_um";
  extra[1] = "race_lobes.phase_rad";
  int s = set_text(ctx, d, "race_lobes.enabled", "true");
  if (!s) s = set(ctx, d, "race_lobes.amplitude_um", 10);
  char order[8];
  snprintf(order, sizeof order, "%d", best + 1);
  return s ? s : ab_design_set(ctx, d, "race_lobes.order", order);
}

/* ---- ekman_spinup: beta_fl then means beta at Omega_ref ---- */
static int ekman_applicable(const ab_design *d) { return value(d, AB_KEY_EKMAN_ON) == 0; }
static int ekman_apply(ab_ctx *ctx, ab_design *d, const dx_mismatch *m, int *n, const char **extra, int *drops_mu) {
  (void)m, (void)extra, (void)drops_mu;
  *n = 0;
  return set_text(ctx, d, "ekman_spinup.enabled", "true");
}

/* ---- virtual_mass ---- */
static int vm_applicable(const ab_design *d) { return value(d, AB_KEY_VM_ON) == 0; }
static int vm_apply(ab_ctx *ctx, ab_design *d, const dx_mismatch *m, int *n, const char **extra, int *drops_mu) {
  (void)m, (void)drops_mu;
  *n = 1;
  extra[0] = "virtual_mass.ca";
  int s = set_text(ctx, d, "virtual_mass.enabled", "true");
  return s ? s : set(ctx, d, "virtual_mass.ca", 0.5);
}

/* ---- bushing_viscoelastic: a Maxwell branch relaxing near omega_1 ---- */
static int bush_applicable(const ab_design *d) { return value(d, AB_KEY_BUSH_ON) == 0; }
static int bush_apply(ab_ctx *ctx, ab_design *d, const dx_mismatch *m, int *n, const char **extra, int *drops_mu) {
  (void)m, (void)drops_mu;
  double mass = value(d, AB_KEY_ROTOR_MASS), w1 = value(d, AB_KEY_ROTOR_NATFREQ);
  double k = isnan(value(d, AB_KEY_ROTOR_STIFFNESS)) ? mass * w1 * w1 : value(d, AB_KEY_ROTOR_STIFFNESS);
  if (!isfinite(k)) k = 1e4;
  double w = isfinite(w1) ? w1 : sqrt(k / mass);
  *n = 2;
  extra[0] = "bushing_viscoelastic.stiffness2_n_m";
  extra[1] = "bushing_viscoelastic.damping2_n_s_m";
  int s = set_text(ctx, d, "bushing_viscoelastic.enabled", "true");
  if (!s) s = set(ctx, d, "bushing_viscoelastic.stiffness2_n_m", 0.05 * k);
  return s ? s : set(ctx, d, "bushing_viscoelastic.damping2_n_s_m", 0.05 * k / w);
}

/* Weights: acceleration, critical passage, approach, positioning, synchronous. */
const dx_effect dx_effects[DX_N_EFFECTS] = {
    {"drag_reynolds",
     "ball speed and psi all through the run-up: C_D falls with Re while the ball lags (high Re) and "
     "rises sharply in the positioning phase (low Re), changing the lag and the synchronisation time",
     {0.8, 0.6, 0.8, 1.0, 0.3}, 0, drag_applicable, drag_apply, 0, 1},
    {"rolling_friction",
     "positioning and synchronous running: the rolling ball's spin inertia and hysteresis damp its "
     "oscillation about the rotor speed",
     {0.1, 0.2, 0.3, 1.0, 0.7}, 0, rolling_applicable, rolling_apply, 0, 1},
    {"static_rolling_friction",
     "positioning and synchronous running: a break-away peak holds the ball short of balance (psi "
     "settles off pi) and stops its slow creep",
     {0.1, 0.1, 0.2, 1.0, 1.0}, 0, static_applicable, static_apply, 0, 1},
    {"race_eccentricity",
     "synchronous running: the balancing position moves off psi = pi (a constant psi offset), and "
     "a once-per-slip-turn term while the ball slips",
     {0.3, 0.3, 0.5, 0.8, 1.0}, 1, ecc_applicable, ecc_apply, 1, 0},
    {"race_lobes",
     "while the ball slips relative to the race: a residual periodic in n psi; in synchronous "
     "running the ball parks in a lobe, off pi",
     {0.7, 0.7, 0.7, 0.8, 0.6}, 1, lobes_applicable, lobes_apply, 1, 1},
    {"ekman_spinup",
     "acceleration phase: at low speed the fluid spins up more slowly than a constant beta_fl "
     "says, so the ball lags more early in the ramp",
     {1.0, 0.6, 0.4, 0.3, 0.1}, 0, ekman_applicable, ekman_apply, 0, 1},
    {"virtual_mass",
     "where the ball accelerates relative to the fluid: the passage of the critical speed and the "
     "positioning oscillation (its period)",
     {0.4, 0.8, 0.6, 0.9, 0.2}, 0, vm_applicable, vm_apply, 1, 0},
    {"bushing_viscoelastic",
     "the passage of the critical speed: stiffer, more damped bushings at whirl frequency shift and "
     "flatten the resonance (strongest in x, y where displacement is recorded)",
     {0.2, 1.0, 0.6, 0.3, 0.1}, 0, bush_applicable, bush_apply, 1, 0},
};
