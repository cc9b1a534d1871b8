/* effects.c -- the physics a design may leave out, one entry per effect:
 * where its signature shows (weights per phase), when it applies, how it is
 * switched on (settings and generic start values), what it adds to and
 * takes from the fit, which effect it contains, which it retires, its size
 * test and its global scan. select.c and candidate.c read this table; no
 * effect is special-cased by name anywhere else.
 *
 * Start values are deliberately generic (what an engineer would guess
 * without knowing the answer): the scan and the fit, not the start, must
 * find the value.
 */
#include <math.h>
#include <string.h>

#include "core/design.h"
#include "diagnose.h"

static double value(const ab_design *d, int key) { return d->value[key]; }
static int friction_is(const ab_design *d, int model) { return (int)value(d, AB_KEY_FRICTION_MODEL) == model; }

static int drag_applicable(const ab_design *d) { return (int)value(d, AB_KEY_DRAG_LAW) == AB_DRAG_CONSTANT; }
static int rolling_applicable(const ab_design *d) {
  return friction_is(d, AB_FRICTION_NONE) || friction_is(d, AB_FRICTION_COULOMB);
}
static int static_applicable(const ab_design *d) { return !friction_is(d, AB_FRICTION_STATIC_ROLLING); }
static int ecc_applicable(const ab_design *d) { return value(d, AB_KEY_ECC_ON) == 0; }
static int lobes_applicable(const ab_design *d) { return value(d, AB_KEY_LOBES_ON) == 0; }
static int ekman_applicable(const ab_design *d) { return value(d, AB_KEY_EKMAN_ON) == 0; }
static int vm_applicable(const ab_design *d) { return value(d, AB_KEY_VM_ON) == 0; }
static int bush_applicable(const ab_design *d) { return value(d, AB_KEY_BUSH_ON) == 0; }
static int mark_applicable(const ab_design *d) { return value(d, AB_KEY_ROTOR_MARK_OFFSET) == 0; }
static int delay_applicable(const ab_design *d) { return value(d, AB_KEY_ROTOR_MARK_DELAY) == 0; }
/* Static rolling starts from a fitted rolling model's mu_r when there is
 * one (the model it contains), else a typical rolling resistance. */
static int static_start(ab_ctx *ctx, ab_design *d) {
  double mu_r = friction_is(d, AB_FRICTION_ROLLING) ? value(d, AB_KEY_FRICTION_MU_R) : 1e-3;
  int s = ab_design_set_number(ctx, d, "friction.mu_r", mu_r);
  return s ? s : ab_design_set_number(ctx, d, "friction.mu_s", 5 * mu_r);
}

/* A Maxwell branch relaxing near omega_1, at 5 % of the support. */
static int bush_start(ab_ctx *ctx, ab_design *d) {
  double mass = value(d, AB_KEY_ROTOR_MASS), w1 = value(d, AB_KEY_ROTOR_NATFREQ);
  double k = isnan(value(d, AB_KEY_ROTOR_STIFFNESS)) ? mass * w1 * w1 : value(d, AB_KEY_ROTOR_STIFFNESS);
  if (!isfinite(k)) k = 1e4;
  double w = isfinite(w1) ? w1 : sqrt(k / mass);
  int s = ab_design_set_number(ctx, d, "bushing_viscoelastic.stiffness2_n_m", 0.05 * k);
  return s ? s : ab_design_set_number(ctx, d, "bushing_viscoelastic.damping2_n_s_m", 0.05 * k / w);
}

/* Its size is the break-away peak mu_s - mu_r, which must be a peak. */
static int static_size_ok(const dx_candidate *c, double sigmas) {
  double mu_r = NAN, mu_s = NAN, se = NAN;
  for (int j = 0; j < c->n_params; j++) {
    if (strcmp(c->param_name[j], "friction.mu_r") == 0) mu_r = c->param_value[j];
    if (strcmp(c->param_name[j], "friction.mu_s") == 0) mu_s = c->param_value[j], se = c->param_stderr[j];
  }
  return mu_s - mu_r > sigmas * se;
}

#define ANGLES8 8, {0, M_PI / 4, M_PI / 2, 3 * M_PI / 4, M_PI, 5 * M_PI / 4, 3 * M_PI / 2, 7 * M_PI / 4}

/* Weights: acceleration, critical passage, approach, positioning, synchronous. */
const dx_effect dx_effects[DX_N_EFFECTS] = {
    {.name = "drag_reynolds",
     .signature = "ball speed and psi all through the run-up: C_D falls with Re while the ball lags (high Re) and "
                  "rises sharply in the positioning phase (low Re), changing the lag and the synchronisation time",
     .phase_weight = {0.8, 0.6, 0.8, 1.0, 0.3},
     .applicable = drag_applicable,
     .family = AB_CORR_SLIP_FLUID,
     .refit_name = "drag_reynolds_values",
     .sets = {{"drag.law", "wall"}},
     .params = {"drag.wall_kappa_inf"},
     .fresh = 1, .size = -1,
     .scan = {{"drag.wall_kappa_inf", 5, {0.5, 1.0, 1.6, 2.5, 4.0}}},
     .scan_horizon_s = 8},
    {.name = "rolling_friction",
     .signature = "positioning and synchronous running: the rolling ball's spin inertia and hysteresis damp its "
                  "oscillation about the rotor speed",
     .phase_weight = {0.1, 0.2, 0.3, 1.0, 0.7},
     .applicable = rolling_applicable,
     .family = AB_CORR_SLIP_RACE,
     .refit_name = "rolling_friction_values",
     /* a typical rolling resistance, not the Coulomb fit's mu: fitted with
      * the wrong law, mu is biased, and its bounds would exclude the answer */
     .sets = {{"friction.model", "rolling"}, {"friction.mu_r", "1e-3"}},
     .params = {"friction.mu_r"},
     .drops = {"friction.mu"},
     .retires = {"static_rolling_friction"},
     .fresh = 1, .size = -1,
     .scan = {{"friction.mu_r", 5, {1e-4, 3e-4, 1e-3, 3e-3, 1e-2}}}},
    {.name = "static_rolling_friction",
     .signature = "positioning and synchronous running: a break-away peak holds the ball short of balance (psi "
                  "settles off pi) and stops its slow creep",
     .phase_weight = {0.1, 0.1, 0.2, 1.0, 1.0},
     .applicable = static_applicable,
     .family = AB_CORR_SLIP_RACE,
     .refit_name = "static_rolling_friction_values",
     .start = static_start, /* before the settings: it reads the current law */
     .sets = {{"friction.model", "static_rolling"}},
     .params = {"friction.mu_r", "friction.mu_s"},
     .drops = {"friction.mu", "friction.mu_r"},
     .contains = "rolling_friction",
     .retires = {"rolling_friction"},
     .fresh = 1, .size = -1, .size_ok = static_size_ok,
     .scan = {{"friction.mu_r", 3, {3e-4, 1e-3, 3e-3}}, {"friction.mu_s", 5, {2e-3, 5e-3, 1e-2, 3e-2, 1e-1}}}},
    {.name = "race_eccentricity",
     .signature = "synchronous running: the balancing position moves off psi = pi (a constant psi offset), and "
                  "a once-per-slip-turn term while the ball slips",
     .phase_weight = {0.3, 0.3, 0.5, 0.8, 1.0},
     .harmonic_evidence = 1,
     .applicable = ecc_applicable,
     .family = AB_CORR_ROTOR_HARMONIC,
     .refit_name = "race_eccentricity_values",
     .sets = {{"race_eccentricity.enabled", "true"}, {"race_eccentricity.eps_um", "5"}},
     .params = {"race_eccentricity.eps_um", "race_eccentricity.theta_rad"},
     .nested = 1, .size = 0,
     .scan = {{"race_eccentricity.eps_um", 6, {2, 5, 10, 20, 50, 100}}, {"race_eccentricity.theta_rad", ANGLES8}}},
    {.name = "race_lobes",
     .signature = "while the ball slips relative to the race: a residual periodic in n psi; in synchronous "
                  "running the ball parks in a lobe, off pi",
     .phase_weight = {0.7, 0.7, 0.7, 0.8, 0.6},
     .harmonic_evidence = 1,
     .applicable = lobes_applicable,
     .family = AB_CORR_ROTOR_HARMONIC,
     .refit_name = "race_lobes_values",
     .sets = {{"race_lobes.enabled", "true"}, {"race_lobes.amplitude_um", "10"}},
     .params = {"race_lobes.amplitude_um", "race_lobes.phase_rad"},
     /* over the acceleration phase alone the orders look alike: the ball
      * slips past the lobes too fast to tell 2 from 3 or 4, so the scan
      * runs over the whole recording. Fitted locally from the scan's point
      * like the other race effects, not afresh from the base fit's five
      * starts: at 20 um and 60 um the same optimum (amplitude 20.046 and
      * 60.02 um, delta BIC equal to 0.1), in 8.7 s of one thread instead
      * of 28.5 s; as a losing candidate it took 15-31 s afresh. */
     .nested = 1, .size = 0,
     .scan = {{"race_lobes.order", 5, {2, 3, 4, 5, 6}}, {"race_lobes.amplitude_um", 5, {2, 5, 10, 20, 40}},
              {"race_lobes.phase_rad", ANGLES8}}},
    {.name = "ekman_spinup",
     .signature = "acceleration phase: at low speed the fluid spins up more slowly than a constant beta_fl "
                  "says, so the ball lags more early in the ramp",
     .phase_weight = {1.0, 0.6, 0.4, 0.3, 0.1},
     .applicable = ekman_applicable,
     .family = AB_CORR_BETA_SPEED,
     .sets = {{"ekman_spinup.enabled", "true"}},
     .fresh = 1, .size = -1},
    {.name = "virtual_mass",
     .signature = "where the ball accelerates relative to the fluid: the passage of the critical speed and the "
                  "positioning oscillation (its period)",
     .phase_weight = {0.4, 0.8, 0.6, 0.9, 0.2},
     .applicable = vm_applicable,
     .family = AB_CORR_NONE,
     .refit_name = "virtual_mass_values",
     .sets = {{"virtual_mass.enabled", "true"}, {"virtual_mass.ca", "0.5"}},
     .params = {"virtual_mass.ca"},
     .nested = 1, .size = 0,
     .scan = {{"virtual_mass.ca", 6, {0.25, 0.5, 1.0, 1.5, 2.0, 3.0}}}},
    {.name = "bushing_viscoelastic",
     .signature = "the passage of the critical speed: stiffer, more damped bushings at whirl frequency shift and "
                  "flatten the resonance (strongest in x, y where displacement is recorded)",
     .phase_weight = {0.2, 1.0, 0.6, 0.3, 0.1},
     .applicable = bush_applicable,
     .family = AB_CORR_ROTOR_SIDE,
     .refit_name = "bushing_viscoelastic_values",
     .sets = {{"bushing_viscoelastic.enabled", "true"}},
     .start = bush_start,
     .params = {"bushing_viscoelastic.stiffness2_n_m", "bushing_viscoelastic.damping2_n_s_m"},
     .nested = 1, .size = 0},
    /* Not an effect but the rig: a real support is never exactly the
     * design's (a stiffer mount, another bearing, other damping), and the
     * rotor is in every model, so this is always a refit of the design's
     * values. On a support 10 % stiffer (omega_1 52.5 rad/s against the
     * design's 50) the diagnosis without it named bushing_viscoelastic (a
     * Maxwell branch stiffens the support at whirl frequency) and added a
     * rotor_harmonic correction (244 s); the rotor's two values fitted from
     * the design's reach the floor in 3.3 s (omega_1 52.4995 +- 0.005).
     * A damping ratio 1.5x the design's went to a support_law correction.
     * From the current model's optimum (beta_fl and the nuisance values
     * bent to the wrong support) the refit stopped short of the floor
     * (damping ratio 0.0823 +- 0.0001 against 0.08): it is fitted as
     * afresh, a law of its own. Either value may be the one that is off
     * (size_any); 1 % of omega_1
     * moves the critical-speed passage by seconds of psi at 25 fps. */
    {.name = "rotor_support",
     .signature = "the passage of the critical speed: where and how sharply the rotor resonates (the "
                  "support's natural frequency and damping ratio are not the design's)",
     .phase_weight = {0.3, 1.0, 0.6, 0.3, 0.2},
     /* always in the model (applicable NULL), in the design's own terms */
     .family = AB_CORR_ROTOR_SIDE,
     .refit_name = "rotor_support_values",
     .params = {"rotor.natural_frequency_rad_s", "rotor.damping_ratio"},
     .given = {"rotor.stiffness_n_m", "rotor.damping_n_s_m"},
     .nested = 1, .fresh = 1, .size = 0, .size_any = 1, .min_change = 0.01},
    /* Not physics but the set-up: the recording's rotor angle is that of a
     * mark the camera follows, and a real rig's mark is never exactly at
     * the unbalance. psi is then off by a constant through the whole
     * run-up. Without this candidate an offset of 0.03 rad on the bundled
     * recording was taken by race_eccentricity and a slip_fluid correction
     * (partly explained, 203 s). Linear in the residual: one fit from 0.
     * A constant psi offset also takes a share of any misfit that shifts
     * psi (a tilted axis, a viscous race film), and added there it was
     * a detour (the same final model, 25 -> 61 s and 67 -> 179 s): as the
     * set-up, not physics, it enters only where it completes a model at
     * the floor, alone or beside the physics found before it. */
    {.name = "mark_offset",
     .signature = "the whole run-up: psi is off by a constant, while the ball slips as in synchronous running "
                  "(the mark the camera follows is not at the unbalance)",
     .phase_weight = {0.5, 0.5, 0.5, 0.8, 1.0},
     .applicable = mark_applicable,
     .family = AB_CORR_NONE,
     .refit_name = "mark_offset_values",
     .params = {"rotor.mark_offset_rad"},
     .nested = 1, .size = 0, .completes_only = 1,
     .advice = "mark_offset is the set-up, not physics: the mark the recording's rotor angle follows is not at "
               "the unbalance; the design can take the fitted rotor.mark_offset_rad."},
    /* The set-up too: the recording's rotor angle taken at another moment
     * than its ball angles (an encoder and a camera on separate clocks,
     * two trackers out of step). psi is then ahead by the ball's speed
     * times the delay (fit_recorded_psi): nothing at rest, the most at
     * nominal speed. Through a recording with the ball's angle 1.5 ms late
     * (0.11 rad at nominal speed) an unbalance_time correction was named,
     * "a shaft's thermal bow". Linear in the residual: one fit from 0.
     * The mark's offset is freed beside it: both are the set-up, each is
     * added only where it completes the model, and a recording with both
     * (1 ms and 0.03 rad) was taken by neither alone but by a race
     * eccentricity and a lab_harmonic correction (partly explained). */
    {.name = "mark_delay",
     .signature = "psi ahead by the ball's speed times a constant time: nothing at rest, the most at nominal "
                  "speed (the recording's rotor angle and ball angles are not taken at the same moment)",
     .phase_weight = {0.3, 0.5, 0.6, 0.8, 1.0},
     .applicable = delay_applicable,
     .family = AB_CORR_NONE,
     .refit_name = "mark_delay_values",
     .params = {"rotor.mark_delay_ms", "rotor.mark_offset_rad"},
     .nested = 1, .size = 0, .completes_only = 1,
     .advice = "mark_delay is the set-up, not physics: the recording's rotor angle is taken at another moment "
               "than its ball angles (separate clocks, trackers out of step), its mark's offset fitted beside "
               "it; the design can take the fitted rotor.mark_delay_ms and rotor.mark_offset_rad."},
};

int dx_effect_index(const char *name) {
  for (int e = 0; e < DX_N_EFFECTS; e++)
    if (name && strcmp(dx_effects[e].name, name) == 0) return e;
  return -1;
}

int dx_effect_contained(int e) {
  for (int k = 0; k < DX_N_EFFECTS; k++)
    if (dx_effects[k].contains && strcmp(dx_effects[k].contains, dx_effects[e].name) == 0) return 1;
  return 0;
}

int dx_effect_has_param(const dx_effect *e, const char *key) {
  for (int j = 0; j < 3 && e->params[j]; j++)
    if (strcmp(e->params[j], key) == 0 || (e->given[j] && strcmp(e->given[j], key) == 0)) return 1;
  return 0;
}

const char *dx_effect_param(const dx_effect *e, const ab_design *d, int j) {
  if (j < 0 || j >= 3 || !e->params[j]) return NULL;
  int given = e->given[j] ? des_key_id(e->given[j]) : -1;
  return given >= 0 && d && isfinite(d->value[given]) ? e->given[j] : e->params[j];
}

int dx_effect_on(ab_ctx *ctx, const ab_design *d, int e) {
  const dx_effect *fx = &dx_effects[e];
  ab_design *probe = NULL;
  int s = ab_design_copy(ctx, d, &probe), on = 1;
  for (int k = 0; s == AB_OK && k < 3 && fx->sets[k].key; k++) {
    if (dx_effect_has_param(fx, fx->sets[k].key)) continue; /* a start value, not a switch */
    int key = des_key_id(fx->sets[k].key);
    s = ab_design_set(ctx, probe, fx->sets[k].key, fx->sets[k].value);
    if (s == AB_OK && key >= 0) on &= probe->value[key] == d->value[key];
  }
  ab_design_destroy(probe);
  return s == AB_OK ? on : s;
}
