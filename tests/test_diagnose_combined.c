/* test_diagnose_combined.c -- two effects hidden at once, a hidden effect
 * at another acceleration and at twice the noise (see diagnose_cases.h),
 * recorded from a geometry 0.1 % off the design's. */
#include "diagnose_cases.h"

static const dx_case cases[] = {
    {"race_eccentricity + rolling_friction", .record = {"race_eccentricity.enabled=true", "race_eccentricity.eps_um=50",
      "race_eccentricity.theta_rad=1.0", "friction.model=rolling", "friction.mu_r=2e-3"},
     .expect = {"rolling_friction", "race_eccentricity"}, .truth_key = {"race_eccentricity.eps_um", "friction.mu_r"},
     .truth = {50, 2e-3}, .noise = 0.004, .seed = 31, .geometry_off = 1},
    {"drag law + race_eccentricity from a constant-C_D design",
     .record = {"race_eccentricity.enabled=true", "race_eccentricity.eps_um=50", "race_eccentricity.theta_rad=1.0"},
     .diagnose = {"drag.law=constant", "drag.cd=0.74"}, .expect = {"drag_reynolds", "race_eccentricity"},
     .truth_key = {"race_eccentricity.eps_um", "drag.wall_kappa_inf"}, .truth = {50, 1.6}, .noise = 0.004, .seed = 34,
     .geometry_off = 1},
    {"race_eccentricity at 10 rad/s^2", .record = {"drive.accel_rad_s2=10", "race_eccentricity.enabled=true",
      "race_eccentricity.eps_um=50", "race_eccentricity.theta_rad=1.0"},
     .diagnose = {"drive.accel_rad_s2=10"}, .expect = {"race_eccentricity"}, .truth_key = {"race_eccentricity.eps_um"},
     .truth = {50}, .noise = 0.004, .seed = 32, .geometry_off = 1},
    {"rolling_friction at noise 0.008 rad", .record = {"friction.model=rolling", "friction.mu_r=2e-3"},
     .expect = {"rolling_friction"}, .truth_key = {"friction.mu_r"}, .truth = {2e-3}, .noise = 0.008, .seed = 33,
     .geometry_off = 1},
    /* static rolling friction entered first under a floor its own
     * sensitivity earned (114 sigma^2 a frame at 21); then no round was
     * fitted (judge.c, dx_model_set_misfit), and once the eccentricity was
     * in, mu_s fell below mu_r and rolling friction had to take its place
     * (contained.c); the exact geometry, as `autobal record` makes it */
    {"race_eccentricity 49 um + rolling_friction 1.04e-3 at 0.008 rad",
     .record = {"race_eccentricity.enabled=true", "race_eccentricity.eps_um=49.4", "race_eccentricity.theta_rad=-1.08",
                "friction.model=rolling", "friction.mu_r=1.04e-03"},
     .expect = {"race_eccentricity", "rolling_friction"}, .truth_key = {"race_eccentricity.eps_um", "friction.mu_r"},
     .truth = {49.4, 1.04e-3}, .noise = 0.008, .seed = 590787},
    /* with Ekman spin-up in, the eccentricity's fit from the bent model was
     * stopped and lobes and a correction took its place; fitted afresh
     * it reaches the floor (select.c, rescue_fallen) */
    {"ekman_spinup + race_eccentricity 34.7 um",
     .record = {"ekman_spinup.enabled=true", "race_eccentricity.enabled=true", "race_eccentricity.eps_um=34.7",
                "race_eccentricity.theta_rad=-0.17"},
     .expect = {"ekman_spinup", "race_eccentricity"}, .truth_key = {"race_eccentricity.eps_um"}, .truth = {34.7},
     .noise = 0.004, .seed = 655270},
    /* beside unmodelled Ekman spin-up the eccentricity made the fit worse
     * (BIC +1.4e6) and was not tried again; a rotor_harmonic correction
     * took its place. Now every such effect gets a second try (select.c) */
    {"ekman_spinup + race_eccentricity 48.6 um",
     .record = {"ekman_spinup.enabled=true", "race_eccentricity.enabled=true", "race_eccentricity.eps_um=48.6",
                "race_eccentricity.theta_rad=1.25"},
     .expect = {"ekman_spinup", "race_eccentricity"}, .truth_key = {"race_eccentricity.eps_um"}, .truth = {48.6},
     .noise = 0.004, .seed = 903561},
    /* the support's refit reached 4.3 times the floor and, as a design's
     * values are called off only where that reaches the floor, nothing
     * was added and a support_law correction was left at 3.5 times; now
     * one more round is fitted from it (select.c, look_ahead) */
    {"rotor support 11 % stiffer (omega_1 55.7 rad/s) + race_eccentricity 47.9 um",
     .record = {"rotor.natural_frequency_rad_s=55.70", "race_eccentricity.enabled=true",
                "race_eccentricity.eps_um=47.9", "race_eccentricity.theta_rad=-1.60"},
     .expect = {"rotor_support_values", "race_eccentricity"},
     .truth_key = {"rotor.natural_frequency_rad_s", "race_eccentricity.eps_um"}, .truth = {55.70, 47.9},
     .noise = 0.004, .seed = 140859},
    /* beside rolling friction the lobes' fit from the scan's order stopped
     * at 25 times the floor; fitted afresh, order 3 was stopped on its
     * 12 s window at a local valley's cost (2.1e4) that the race took for
     * a bound; a fit afresh now faces the bar only as an unconverged stage
     * does (race_check.c) and reaches the floor */
    {"race_lobes n = 3, 58.6 um + rolling_friction 1.29e-3",
     .record = {"race_lobes.enabled=true", "race_lobes.order=3", "race_lobes.amplitude_um=58.6",
                "race_lobes.phase_rad=-0.02", "friction.model=rolling", "friction.mu_r=0.00129"},
     .expect = {"rolling_friction", "race_lobes"}, .truth_key = {"race_lobes.amplitude_um", "friction.mu_r"},
     .truth = {58.6, 1.29e-3}, .noise = 0.004, .seed = 750625},
    /* each law alone was stopped in the race against the bent base model,
     * nothing was added and a rotor_speed correction was left partly
     * explaining; the two fitted together reach the floor (pairs.c) */
    {"ekman_spinup + rolling_friction 1.74e-3 (a pair of laws)",
     .record = {"ekman_spinup.enabled=true", "friction.model=rolling", "friction.mu_r=1.74e-3"},
     .expect = {"rolling_friction", "ekman_spinup"}, .truth_key = {"friction.mu_r"}, .truth = {1.74e-3},
     .noise = 0.004, .seed = 260647},
    /* the bushing took 99.9 % of the misfit with the Coulomb mu on its
     * bound (so not identified), nothing was added and a beta_time
     * correction was left at 1090 times the floor (select.c, look_ahead) */
    {"bushing_viscoelastic + drag law from a constant-C_D design",
     .record = {"bushing_viscoelastic.enabled=true", "bushing_viscoelastic.stiffness2_n_m=1473",
                "bushing_viscoelastic.damping2_n_s_m=20", "drag.wall_kappa_inf=1.01"},
     .diagnose = {"drag.law=constant", "drag.cd=0.74"}, .expect = {"bushing_viscoelastic", "drag_reynolds"},
     .truth_key = {"bushing_viscoelastic.stiffness2_n_m", "drag.wall_kappa_inf"}, .truth = {1473, 1.01},
     .noise = 0.003, .seed = 128498},
    /* a race eccentricity of 431 um entered first and the result was
     * partly explained; the pairs of laws on the base model replace it
     * (pairs.c) */
    {"ekman_spinup + static_rolling_friction (a pair on the base model)",
     .record = {"friction.model=static_rolling", "friction.mu_r=0.00125", "friction.mu_s=0.00578",
                "ekman_spinup.enabled=true"},
     .expect = {"static_rolling_friction", "ekman_spinup"}, .truth_key = {"friction.mu_r"}, .truth = {1.25e-3},
     .noise = 0.003, .seed = 332921},
    /* rolling friction, then race lobes of 14 um entered, and a rotor_speed
     * correction was left partly explaining. The values are not checked:
     * 11 of the 23 drive-bootstrap replicates make this model jump (the
     * ball near its break-away), and the standard errors that holds
     * (mu_r 1.3849e-3 +- 0.11, kappa 1.3729 +- 3.2e2; truth 1.38e-3, 1.38)
     * would pass anything */
    {"drag law + static_rolling_friction from a constant-C_D design (a pair on the base model)",
     .record = {"friction.model=static_rolling", "friction.mu_r=0.00138", "friction.mu_s=0.0103",
                "drag.wall_kappa_inf=1.38"},
     .diagnose = {"drag.law=constant", "drag.cd=0.74"}, .expect = {"drag_reynolds", "static_rolling_friction"},
     .noise = 0.004, .seed = 44319},
    /* a bushing entered for the stiffer support and a rotor_speed correction
     * was left; the pair of the drag law and the support's values on the
     * base model replaces it (pairs.c) */
    {"drag law + rotor support 14.9 % stiffer from a constant-C_D design (a pair on the base model)",
     .record = {"rotor.natural_frequency_rad_s=57.43", "drag.wall_kappa_inf=2.23"},
     .diagnose = {"drag.law=constant", "drag.cd=0.74"}, .expect = {"drag_reynolds", "rotor_support_values"},
     .truth_key = {"rotor.natural_frequency_rad_s", "drag.wall_kappa_inf"}, .truth = {57.43, 2.23},
     .noise = 0.006, .seed = 653283},
};

int main(int argc, char **argv) { return run_cases_argv(cases, sizeof cases / sizeof cases[0], argc, argv); }
