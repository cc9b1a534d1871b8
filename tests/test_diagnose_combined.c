/* test_diagnose_combined.c -- two effects hidden at once, and a hidden
 * effect at a second run-up acceleration and at a second noise level. */
#include "diagnose_cases.h"

static const dx_case cases[] = {
    {"race_eccentricity + rolling_friction", {"race_eccentricity.enabled=true", "race_eccentricity.eps_um=50",
      "race_eccentricity.theta_rad=1.0", "friction.model=rolling", "friction.mu_r=2e-3"},
     {0}, {"rolling_friction", "race_eccentricity"}, {"race_eccentricity.eps_um"}, {50}, 0.004, 31},
    {"race_eccentricity at 10 rad/s^2", {"drive.accel_rad_s2=10", "race_eccentricity.enabled=true",
      "race_eccentricity.eps_um=50", "race_eccentricity.theta_rad=1.0"},
     {"drive.accel_rad_s2=10"}, {"race_eccentricity"}, {"race_eccentricity.eps_um"}, {50}, 0.004, 32},
    {"rolling_friction at noise 0.008 rad", {"friction.model=rolling", "friction.mu_r=2e-3"}, {0},
     {"rolling_friction"}, {"friction.mu_r"}, {2e-3}, 0.008, 33},
};

int main(void) { return run_cases(cases, sizeof cases / sizeof cases[0]); }
