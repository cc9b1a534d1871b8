/* test_diagnose_friction.c -- hidden drag law and friction models, and the
 * null case (see diagnose_cases.h). Recordings are made from a geometry
 * 0.1 % off the design's (ball volume, track radius), as a real rig's is. */
#include "diagnose_cases.h"

static const dx_case cases[] = {
    {"nothing hidden (null case)", .noise = 0.004, .seed = 11, .geometry_off = 1},
    {"drag_reynolds (the paper's case: constant C_D model, wall-law data)", .diagnose = {"drag.law=constant", "drag.cd=0.74"},
     .expect = {"drag_reynolds"}, .truth_key = {"drag.wall_kappa_inf"}, .truth = {1.6}, .noise = 0.004, .seed = 12,
     .geometry_off = 1},
    {"rolling_friction", .record = {"friction.model=rolling", "friction.mu_r=2e-3"}, .expect = {"rolling_friction"},
     .truth_key = {"friction.mu_r"}, .truth = {2e-3}, .noise = 0.004, .seed = 13, .geometry_off = 1},
    {"static_rolling_friction", .record = {"friction.model=static_rolling", "friction.mu_r=1e-3", "friction.mu_s=6e-3"},
     .expect = {"static_rolling_friction"}, .truth_key = {"friction.mu_r", "friction.mu_s"}, .truth = {1e-3, 6e-3},
     .noise = 0.004, .seed = 14, .geometry_off = 1},
    {"static_rolling_friction at noise 0.006 with 8 % dropped frames",
     .record = {"friction.model=static_rolling", "friction.mu_r=1e-3", "friction.mu_s=6e-3"},
     .expect = {"static_rolling_friction"}, .truth_key = {"friction.mu_r", "friction.mu_s"}, .truth = {1e-3, 6e-3},
     .noise = 0.006, .seed = 15, .dropout = 0.08, .geometry_off = 1},
    /* the noise level's estimate from this recording reads 0.0035 rad
     * against the 0.00407 it holds: without its error in the floor's
     * variance the acceleration came out 1.66x its floor (p 4e-6) and the
     * diagnosis ended unexplained */
    {"nothing hidden, the noise level read 14 % low (seed 44)", .noise = 0.004, .seed = 44},
    /* rolling friction at the floor, and the static law below it with a
     * sticking ball (mu_s 0.058 +- 0.23) that does not answer the drive's
     * error: chi^2 60 lower, which once named static friction (select.c,
     * beats_contained); the exact geometry, as `autobal record` makes it */
    {"rolling_friction (mu_r 1.57e-3) where a sticking ball fits the drive's share", .record = {"friction.model=rolling", "friction.mu_r=1.57e-3"},
     .expect = {"rolling_friction"}, .truth_key = {"friction.mu_r"}, .truth = {1.57e-3}, .noise = 0.004, .seed = 685688},
};

int main(int argc, char **argv) { return run_cases_argv(cases, sizeof cases / sizeof cases[0], argc, argv); }
