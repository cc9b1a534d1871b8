/* test_diagnose_geometry.c -- hidden race eccentricity and lobes, Ekman
 * spin-up, virtual mass and bushing viscoelasticity (see diagnose_cases.h). */
#include "diagnose_cases.h"

static const dx_case cases[] = {
    {"race_eccentricity", {"race_eccentricity.enabled=true", "race_eccentricity.eps_um=50", "race_eccentricity.theta_rad=1.0"},
     {0}, {"race_eccentricity"}, {"race_eccentricity.eps_um", "race_eccentricity.theta_rad"}, {50, 1.0}, 0.004, 21},
    {"race_lobes", {"race_lobes.enabled=true", "race_lobes.order=3", "race_lobes.amplitude_um=20", "race_lobes.phase_rad=0.5"},
     {0}, {"race_lobes"}, {"race_lobes.amplitude_um", "race_lobes.phase_rad"}, {20, 0.5}, 0.004, 22},
    {"ekman_spinup", {"ekman_spinup.enabled=true"}, {0}, {"ekman_spinup"}, {"fluid.beta_fl"}, {720e-6}, 0.004, 23},
    {"virtual_mass", {0}, {"virtual_mass.enabled=false"}, {"virtual_mass"}, {"virtual_mass.ca"}, {2.0}, 0.004, 24},
    {"bushing_viscoelastic", {"bushing_viscoelastic.enabled=true", "bushing_viscoelastic.stiffness2_n_m=2200", "bushing_viscoelastic.damping2_n_s_m=44"},
     {0}, {"bushing_viscoelastic"}, {"bushing_viscoelastic.stiffness2_n_m"}, {2200}, 0.004, 25},
};

int main(void) { return run_cases(cases, sizeof cases / sizeof cases[0]); }
