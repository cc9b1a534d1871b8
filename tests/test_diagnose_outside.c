/* test_diagnose_outside.c -- physics that is NOT in the model's library
 * (docs/model.md §4), written into the simulator through the test-only hook
 * (mdl_extra_force: not a design key, not a candidate), one from each of
 * several families. The diagnosis must claim no library effect for it,
 * and either pick the generic correction family of its kind and reach the
 * noise floor with it, or say that a mismatch remains (see
 * diagnose_cases.h). The tilted axis, the viscous film and the warming
 * fluid must be explained by their family with no library effect left
 * (must_explain), and so must the anisotropic support (15 % in x: the
 * critical speed splits; the base model's fit leaves 4.2 rad RMS), explained
 * since the families are also fitted on the base model from zero, and the
 * support's dry friction, a growing unbalance, turbulent spin-up and a
 * hardening support. The case before the last is no hook but a strong drag in one of
 * the correction's own laws (slip_fluid's square root, 5.4 mN at the slip
 * R Omega_nom: the ball synchronises 2.7 s sooner): the base fit bends so
 * far (beta_fl 3.2 times its value) that the family is ranked low and
 * screened from there in vain; it must still be found, from the design's
 * values, and its size recovered. Then an unbalance falling by 10 %,
 * which named effects took at the edge of the floor, windage, which
 * the time family took beside a race eccentricity, and an unbalance that
 * jumps, which unbalance_step must follow (its onset scanned) while the
 * named effects that entered first must go. */
#include "diagnose_cases.h"
#include "extra_forces.h"

#define G_M_S2 9.81

/* The rotor axis tilted by 0.2 degrees: gravity in the plane of the race
 * pulls the (buoyant) ball towards the low side, fixed in the laboratory. */
static void tilted_axis(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball, double *rotor,
                        double *fluid) {
  (void)u, (void)rotor, (void)fluid;
  double tilt = 0.2 * M_PI / 180, low_side = 0.7;
  for (int k = 0; k < s->n_balls; k++)
    ball[k] += -p->ball[k].m_e * G_M_S2 * sin(tilt) * sin(s->phi + s->psi[k] - low_side);
}

/* A viscous film between ball and race: a force proportional to the slip,
 * not the model's Coulomb law. */
static void viscous_race(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball, double *rotor,
                         double *fluid) {
  (void)u, (void)rotor, (void)fluid;
  double c_n_s_m = 2e-3;
  for (int k = 0; k < s->n_balls; k++) ball[k] += -c_n_s_m * p->ball[k].R * (s->ball_speed[k] - s->omega);
}

/* The support is 15 % stiffer in x than in y: anisotropic bearings. */
static void anisotropic_support(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball, double *rotor,
                                double *fluid) {
  (void)u, (void)ball, (void)fluid;
  rotor[0] += -0.15 * p->k * s->x;
}

/* The fluid warms during the run: its coupling grows by 40 % from start to end. */
static void warming_fluid(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball, double *rotor,
                          double *fluid) {
  (void)u, (void)ball, (void)rotor;
  for (int j = 0; j < p->n_races; j++)
    fluid[j] += 0.4 * (s->t / p->end) * p->race[j].beta * (s->omega - s->fluid_speed[j]);
}

/* Turbulent spin-up: an extra torque on the fluid growing with the square
 * of its lag behind the rotor (0.03 beta per rad/s of lag). */
static void turbulent_spinup(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball, double *rotor,
                             double *fluid) {
  (void)u, (void)ball, (void)rotor;
  for (int j = 0; j < p->n_races; j++) {
    double lag = s->omega - s->fluid_speed[j];
    fluid[j] += 0.03 * p->race[j].beta * lag * fabs(lag);
  }
}

/* A hardening support: a cubic spring 5 % of the linear one at 1 mm of
 * whirl. In support_law's units its term is 100 k3 eps^2 / k = 0.150288
 * (k3 = 0.05 k / (1 mm)^2, eps = 512 g mm / 2.9532 kg). */
static void hardening_support(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball, double *rotor,
                              double *fluid) {
  (void)u, (void)ball, (void)fluid;
  double k3_n_m3 = 0.05 * p->k / (1e-3 * 1e-3), r2 = s->x * s->x + s->y * s->y;
  rotor[0] += -k3_n_m3 * r2 * s->x;
  rotor[1] += -k3_n_m3 * r2 * s->y;
}

/* Windage: a push on the ball growing with the square of the rotor speed,
 * 0.4 mN at nominal speed. */
static void windage(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball, double *rotor,
                    double *fluid) {
  (void)u, (void)rotor, (void)fluid;
  double r = s->omega / p->nominal;
  for (int k = 0; k < s->n_balls; k++) ball[k] += 0.4e-3 * r * r;
}

static const dx_case cases[] = {
    {"tilted rotor axis (lab-fixed force on the ball)", .seed = 41, .noise = 0.004, .extra = tilted_axis,
     .generic = "lab_harmonic", .must_explain = 1},
    {"viscous race film (a friction law)", .seed = 42, .noise = 0.004, .extra = viscous_race, .generic = "slip_race",
     .must_explain = 1},
    {"anisotropic support (rotor side)", .seed = 43, .noise = 0.004, .extra = anisotropic_support,
     .generic = "rotor_side", .must_explain = 1},
    {"warming fluid (coupling drifts in time)", .seed = 44, .noise = 0.004, .extra = warming_fluid,
     .generic = "beta_time", .must_explain = 1},
    {"dry friction in the rotor's bearing (rotor side, nonlinear)", .seed = 45, .noise = 0.004,
     .extra = bearing_friction, .generic = "support_law", .must_explain = 1,
     .truth_key = {"correction.c3"}, .truth = {15.625}},
    {"unbalance growing 15 % during the run (rotor side, in time)", .seed = 52, .noise = 0.004,
     .extra = growing_unbalance, .generic = "unbalance_time", .must_explain = 1},
    {"turbulent spin-up (fluid torque in the lag squared)", .seed = 55, .noise = 0.004, .extra = turbulent_spinup,
     .generic = "fluid_slip", .must_explain = 1},
    {"hardening support (a cubic spring, 5 % at 1 mm)", .seed = 51, .noise = 0.004, .extra = hardening_support,
     .generic = "support_law", .must_explain = 1, .truth_key = {"correction.c1"}, .truth = {0.150288}},
    {"a strong drag in slip_fluid's square-root law (5.4 mN)", .record = {"correction.family=slip_fluid",
     "correction.c4=5.4"}, .seed = 61, .noise = 0.004, .generic = "slip_fluid", .must_explain = 1,
     .truth_key = {"correction.c4"}, .truth = {5.4}},
    /* the challenge of named effects at the edge of the floor
     * (generic_round.c, at_floor_edge): a race eccentricity and race lobes
     * took it at 1.49 times the floor, p 1.1e-4, and were called explained */
    {"unbalance falling 10 % during the run (rotor side, in time)", .seed = 148, .noise = 0.004,
     .extra = shrinking_unbalance, .generic = "unbalance_time", .must_explain = 1},
    /* time and rotor_speed are one coordinate on the ramp: time was named,
     * beside a race eccentricity, before the twin of a family refitted on
     * the base model was refitted there too (generic_round.c, ramp_twin) */
    {"windage (a push on the ball in the rotor speed squared)", .seed = 151, .noise = 0.004, .extra = windage,
     .generic = "rotor_speed", .must_explain = 1},
    /* taken by unbalance_time with a race eccentricity and race lobes
     * beside it, called explained, while the covariance dropped the
     * directions in which the powers of t trade (ceres_adapter.cc): the
     * two passed their size tests beside them and stayed; then
     * unbalance_time alone, partly explained (powers of t cannot jump),
     * before unbalance_step, whose onset is scanned. The truth: 6 % of
     * 512 g mm along the mark, at 12 s, over a tanh width of 0.5 s
     * (hypot(c3, 0.02 s) = 0.5 s) */
    {"unbalance jumping 6 % at 12 s (rotor side, a step)", .seed = 165, .noise = 0.004, .extra = unbalance_jump,
     .generic = "unbalance_step", .must_explain = 1, .truth_key = {"correction.c0", "correction.c2", "correction.c3"},
     .truth = {30.72, 12.0, 0.4996}},
};

int main(int argc, char **argv) { return run_cases_argv(cases, sizeof cases / sizeof cases[0], argc, argv); }
