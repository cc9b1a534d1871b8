/* test_diagnose_friction.c -- hidden drag law and friction models, and the
 * null case (see diagnose_cases.h). */
#include "diagnose_cases.h"

static const dx_case cases[] = {
    {"nothing hidden (null case)", {0}, {0}, {0}, {0}, {0}, 0.004, 11},
    {"drag_reynolds (the paper's case: constant C_D model, wall-law data)", {0},
     {"drag.law=constant", "drag.cd=0.74"}, {"drag_reynolds"}, {"drag.wall_kappa_inf"}, {1.6}, 0.004, 12},
    {"rolling_friction", {"friction.model=rolling", "friction.mu_r=2e-3"}, {0}, {"rolling_friction"},
     {"friction.mu_r"}, {2e-3}, 0.004, 13},
    {"static_rolling_friction", {"friction.model=static_rolling", "friction.mu_r=1e-3", "friction.mu_s=6e-3"},
     {0}, {"static_rolling_friction"}, {"friction.mu_r", "friction.mu_s"}, {1e-3, 6e-3}, 0.004, 14},
};

int main(void) { return run_cases(cases, sizeof cases / sizeof cases[0]); }
