/* test_diagnose_balls.c -- the diagnosis on a two-ball recording (see
 * diagnose_cases.h): race eccentricity hidden in a recording of the
 * two-ball spindle, recorded from a geometry 0.1 % off the design's, is
 * found from both balls' residuals and its size recovered. */
#include "diagnose_cases.h"

static const dx_case cases[] = {
    {"race_eccentricity 50 um, two balls (two-ball spindle)",
     .record = {"race_eccentricity.enabled=true", "race_eccentricity.eps_um=50", "race_eccentricity.theta_rad=1.0"},
     .expect = {"race_eccentricity"}, .truth_key = {"race_eccentricity.eps_um", "race_eccentricity.theta_rad"},
     .truth = {50, 1.0}, .noise = 0.004, .seed = 31, .geometry_off = 1, .design = "designs/two-ball-spindle.yaml"},
};

int main(int argc, char **argv) { return run_cases_argv(cases, sizeof cases / sizeof cases[0], argc, argv); }
