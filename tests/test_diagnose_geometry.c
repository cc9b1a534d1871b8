/* test_diagnose_geometry.c -- hidden race eccentricity and lobes, Ekman
 * spin-up, virtual mass and bushing viscoelasticity, a virtual-mass
 * coefficient other than the design's, the camera's mark off the unbalance
 * and the rotor angle taken late (mark_delay),
 * and a support stiffer than designed, as omega_1 and in N/m (see
 * diagnose_cases.h), recorded from
 * a geometry 0.1 % off the design's. */
#include "diagnose_cases.h"

static const dx_case cases[] = {
    {"race_eccentricity", .record = {"race_eccentricity.enabled=true", "race_eccentricity.eps_um=50", "race_eccentricity.theta_rad=1.0"},
     .expect = {"race_eccentricity"}, .truth_key = {"race_eccentricity.eps_um", "race_eccentricity.theta_rad"},
     .truth = {50, 1.0}, .noise = 0.004, .seed = 21, .geometry_off = 1},
    {"race_lobes", .record = {"race_lobes.enabled=true", "race_lobes.order=3", "race_lobes.amplitude_um=20", "race_lobes.phase_rad=0.5"},
     .expect = {"race_lobes"}, .truth_key = {"race_lobes.amplitude_um", "race_lobes.phase_rad"}, .truth = {20, 0.5},
     .noise = 0.004, .seed = 22, .geometry_off = 1},
    {"race_lobes alone, n = 3, 60 um (no eccentricity left)",
     .record = {"race_lobes.enabled=true", "race_lobes.order=3", "race_lobes.amplitude_um=60", "race_lobes.phase_rad=2.0"},
     .expect = {"race_lobes"}, .truth_key = {"race_lobes.amplitude_um", "race_lobes.phase_rad"}, .truth = {60, 2.0},
     .noise = 0.004, .seed = 26, .geometry_off = 1},
    {"ekman_spinup", .record = {"ekman_spinup.enabled=true"}, .expect = {"ekman_spinup"}, .truth_key = {"fluid.beta_fl"},
     .truth = {720e-6}, .noise = 0.004, .seed = 23, .geometry_off = 1},
    {"virtual_mass from C_A = 0, friction off its start", .record = {"friction.mu=2e-4"},
     .diagnose = {"virtual_mass.enabled=false"}, .expect = {"virtual_mass"}, .truth_key = {"virtual_mass.ca", "friction.mu"},
     .truth = {2.0, 2e-4}, .noise = 0.004, .seed = 24, .geometry_off = 1},
    {"bushing_viscoelastic", .record = {"bushing_viscoelastic.enabled=true", "bushing_viscoelastic.stiffness2_n_m=2200", "bushing_viscoelastic.damping2_n_s_m=44"},
     .expect = {"bushing_viscoelastic"}, .truth_key = {"bushing_viscoelastic.stiffness2_n_m"}, .truth = {2200},
     .noise = 0.004, .seed = 25, .geometry_off = 1},
    /* not missing but mis-set: the design has virtual mass on at the
     * paper's C_A = 2, the rig's is 0.5 */
    {"virtual_mass at C_A = 0.5 where the design says 2 (its values refitted)", .record = {"virtual_mass.ca=0.5"},
     .expect = {"virtual_mass_values"}, .truth_key = {"virtual_mass.ca"}, .truth = {0.5}, .noise = 0.004, .seed = 26,
     .geometry_off = 1},
    /* the set-up, not the physics: the camera's mark 2 degrees ahead of the
     * unbalance, so every recorded psi is 0.035 rad short */
    {"mark_offset: the rotor's mark 0.035 rad ahead of the unbalance", .record = {"rotor.mark_offset_rad=0.035"},
     .expect = {"mark_offset"}, .truth_key = {"rotor.mark_offset_rad"}, .truth = {0.035}, .noise = 0.004, .seed = 27,
     .geometry_off = 1},
    /* the rig, not an effect: its support 10 % stiffer than the design's
     * (omega_1 52.5 rad/s where the design says 50) */
    {"rotor_support: the support 10 % stiffer (omega_1 52.5 rad/s, the design's 50)",
     .record = {"rotor.natural_frequency_rad_s=52.5"}, .expect = {"rotor_support_values"},
     .truth_key = {"rotor.natural_frequency_rad_s"}, .truth = {52.5}, .noise = 0.004, .seed = 28, .geometry_off = 1},
    /* the same, for a design that gives its support in N/m and N s/m (the
     * reference rig's k = M_tot omega_1^2 = 7383 N/m, c = 23.63 N s/m):
     * those are the values refitted. The rig's damping keeps its ratio
     * (24.81 N s/m): with c unchanged the ratio fell to 0.076, and from the
     * positioning phase on psi then answered the geometry's 0.1 % so
     * strongly that the true model, fitted from the truth without the
     * track radius, stayed at 0.051 rad RMS (0.0044 with it fitted) */
    {"rotor_support in N/m: the support 10 % stiffer (8140 N/m, the design's 7383)",
     .record = {"rotor.stiffness_n_m=8140", "rotor.damping_n_s_m=24.81"},
     .diagnose = {"rotor.stiffness_n_m=7383", "rotor.damping_n_s_m=23.63"}, .expect = {"rotor_support_values"},
     .truth_key = {"rotor.stiffness_n_m"}, .truth = {8140}, .noise = 0.004, .seed = 29, .geometry_off = 1},
    /* the set-up again: the rotor angle taken 1.5 ms after the ball's (an
     * encoder on another clock), psi ahead by 0.11 rad at nominal speed;
     * without mark_delay an unbalance_time correction was named */
    {"mark_delay: the rotor angle taken 1.5 ms late (an encoder and a camera on separate clocks)",
     .record = {"rotor.mark_delay_ms=1.5"}, .expect = {"mark_delay"}, .truth_key = {"rotor.mark_delay_ms"},
     .truth = {1.5}, .noise = 0.004, .seed = 33, .geometry_off = 1},
    /* both of the set-up at once: each alone completes nothing, and a race
     * eccentricity and a lab_harmonic correction took their place (partly
     * explained); mark_delay frees the mark's offset beside it */
    {"mark_delay 1 ms and the mark 0.03 rad ahead of the unbalance",
     .record = {"rotor.mark_delay_ms=1", "rotor.mark_offset_rad=0.03"}, .expect = {"mark_delay"},
     .truth_key = {"rotor.mark_delay_ms", "rotor.mark_offset_rad"}, .truth = {1.0, 0.03}, .noise = 0.004,
     .seed = 43, .geometry_off = 1},
};

int main(int argc, char **argv) { return run_cases_argv(cases, sizeof cases / sizeof cases[0], argc, argv); }
