/* test_diagnose_washer.c -- hidden effects on a second rig,
 * designs/washer-drum.yaml (22 kg, omega_1 = 30 rad/s, one 22 g ball
 * whose capacity is 1.03 times the unbalance; see diagnose_cases.h),
 * recorded from a geometry 0.1 % off the design's. On this rig a missing
 * effect bends the base fit's unbalance and ball mass far from the
 * design's, which is what these cases hold the diagnosis to; and the
 * positioning phase is so sensitive to the geometry that its floor can
 * hide a named effect standing in for physics outside the library. */
#include "diagnose_cases.h"
#include "extra_forces.h"

#define WASHER "designs/washer-drum.yaml"

static const dx_case cases[] = {
    /* the base fit puts the unbalance at ~2500 g mm and the ball at
     * 19.6 g; from there only order 3 fitted afresh reaches the floor */
    {"race_lobes, n = 3, 40 um, on the washer-like drum",
     .record = {"race_lobes.enabled=true", "race_lobes.order=3", "race_lobes.amplitude_um=40", "race_lobes.phase_rad=0.5"},
     .expect = {"race_lobes"}, .truth_key = {"race_lobes.amplitude_um"}, .truth = {40}, .noise = 0.004, .seed = 423,
     .geometry_off = 1, .design = WASHER},
    /* a break-away peak's standard error says little: the static law must
     * beat rolling friction by their likelihood ratio */
    {"static_rolling_friction (mu_r 1e-3, mu_s 4e-3) on the washer-like drum",
     .record = {"friction.model=static_rolling", "friction.mu_r=1e-3", "friction.mu_s=4e-3"},
     .expect = {"static_rolling_friction"}, .truth_key = {"friction.mu_r"}, .truth = {1e-3}, .noise = 0.004,
     .seed = 431, .geometry_off = 1, .design = WASHER},
    /* outside the library: a viscoelastic bushing of unsure size took it
     * at the floor; the challenge of support_law on the base model must
     * replace it */
    {"dry friction in the rotor's bearing (0.2 N) on the washer-like drum", .seed = 45, .noise = 0.004,
     .extra = bearing_friction, .generic = "support_law", .must_explain = 1, .geometry_off = 1, .design = WASHER},
};

int main(int argc, char **argv) { return run_cases_argv(cases, sizeof cases / sizeof cases[0], argc, argv); }
