/* correction.c -- the generic correction's basis families (correction.h).
 *
 * Each family is the least-committal form of one kind of missing physics:
 *   rotor_harmonic  m_e Omega^2 1e-6 sum_k (c cos k psi + s sin k psi), k = 1..4:
 *                   a force periodic in the rotor-fixed angle that grows with
 *                   the centrifugal field, as the race's form does (lobes and
 *                   eccentricity are its k = n and k = 1 terms);
 *   lab_harmonic    m_e 1e-3 sum_k (c cos k phi_b + s sin k phi_b), k = 1..2,
 *                   phi_b the ball's absolute angle: a force fixed in space;
 *   slip_race       -1e-3 sum_j c_j L_j(v), v the slip against the race: a
 *                   friction law, from the odd laws L_j every friction or drag
 *                   law is built of: Coulomb tanh(v / v_eps), viscous v / v_ref,
 *                   quadratic v |v| / v_ref^2, a break-away tanh(v / 0.01 v_ref)
 *                   and sign(v) sqrt(|v| / v_ref) (v_ref = R Omega_nom, the
 *                   largest slip of the run). The dry laws (Coulomb,
 *                   break-away) scale with the ball's normal load N / N_ref,
 *                   N_ref = m_e R Omega_nom^2, as dry friction does; the
 *                   others are a film's or a wiper's and do not. (Scaled
 *                   or not, a Stribeck law through the test hook, mu
 *                   falling with the slip times the load, was taken by
 *                   rotor_speed: in one run-up slip and load are both
 *                   functions of Omega);
 *   slip_fluid      the same laws of the slip against the fluid: a drag law;
 *   rotor_speed     1e-3 sum_j c_j B_j(Omega / Omega_nom): a speed-dependent push;
 *   time            1e-3 sum_j c_j B_j(t / t_end): a slow drift during the run;
 *   beta_time       beta_fl exp(0.01 sum_j c_j-1 (B_j(x) - B_j(0))), j = 1..5,
 *                   x = t / t_end: fluid coupling that changes during the run,
 *                   beta_fl its value at the start (c in % for small changes).
 *                   A change from the start, so that it is not the fitted
 *                   beta_fl itself: the six B_j sum to 1, and with all six
 *                   terms one direction of the coefficients was beta_fl's (a
 *                   warming fluid's B0..B5 came out +-7e4 % each, and
 *                   beta_fl's standard error with them). exp keeps the
 *                   coupling positive without the flat floor of a clip
 *                   (max(1 + 0.01 s, 0.01) left the warming fluid's fit 6 in
 *                   BIC worse);
 *   beta_speed      the same in x = Omega / Omega_nom: beta_fl at standstill;
 *   rotor_side      fixed-frame support terms -k 0.01 (c0 z + (c1 + i c2) conj z)
 *                   - c 0.01 (c3 z' + (c4 + i c5) conj z'): extra isotropic and
 *                   direction-dependent stiffness and damping;
 *   support_law     isotropic, nonlinear support: -k eps 0.01 (c0 u + c1 u |u|^2
 *                   + c2 v + c3 v / |v| + c4 v |v|), u = z / eps, v = z' / (eps
 *                   Omega_nom), eps = m_u r_u / M_tot the whirl radius of the
 *                   unbalance: linear, hardening, viscous, dry (friction in
 *                   the bearing, a rub or a shaft seal) and quadratic terms.
 *                   rotor_side's terms are linear in z and z' and so cannot
 *                   hold a force of constant size against the whirl: a
 *                   bearing's dry friction was diagnosed (through the test
 *                   hook) as a bushing plus race lobes plus a drift in time,
 *                   19 times the noise floor;
 *   unbalance_time  the rotor's unbalance changes during the run: 1e-6 sum_j
 *                   (c_2j-2 + i c_2j-1) x^j (Omega^2 - i alpha), x = t / t_end,
 *                   j = 1..4, rotor frame (real part along the unbalance):
 *                   a shaft's thermal bow, a shifting load, sediment. A
 *                   change from the start, so that it is not the fitted
 *                   unbalance itself (a constant term would be);
 *   fluid_slip      a spin-up torque nonlinear in the fluid's lag D = Omega -
 *                   omega_fl: 0.01 beta D_ref sum_j c_j N_j(D / D_ref), N =
 *                   dry, square root, quadratic, cubic (not linear: that is
 *                   beta_fl), D_ref the lag of the ramp, alpha J_fl / beta:
 *                   turbulent or nonlinear spin-up, a seal dragging the fluid;
 *   unbalance_step  the rotor's unbalance changes once, around one moment:
 *                   1e-6 (c0 + i c1) H(t) (Omega^2 - i alpha), H = (1 +
 *                   tanh((t - c2) / w)) / 2, w = hypot(c3, w_min): a load
 *                   that shifts, a part that comes loose, laundry that
 *                   moves. unbalance_time's powers of t cannot jump: on a
 *                   6 % jump over half a second they left a mismatch before
 *                   it. The onset c2 and the width c3 (s) are not linear in
 *                   the force; the diagnosis scans the onset (its start
 *                   values, src/diagnose). w_min keeps the step one the
 *                   integrator resolves in a few steps, and hypot keeps the
 *                   width's derivative smooth through c3 = 0.
 * B_j are uniform cubic B-splines covering [0, 1] (see bspline). A B-spline in the slip speed
 * was tried first: its knots cannot resolve both the creep of the
 * positioning phase and the run-up's metres per second, and a plain
 * viscous film (a force proportional to the slip) was not recovered; the
 * five laws above represent it, and Coulomb and quadratic drag, exactly.
 * The B-spline is evaluated here, in closed form, because
 * it runs in every right-hand side, where GSL's needs a workspace.
 */
#include "correction.h"

#include <math.h>

#define SLIP_V0_M_S 1e-3 /* v_ref is at least 10 x this (a rig that hardly turns) */
#define SUPPORT_EPS_MIN_M 1e-6   /* eps of a rotor without unbalance */
#define SUPPORT_DRY_SMOOTH 0.01  /* dry friction's tanh-like width, of v_ref */
#define SUPPORT_SHAPE_MAX 5.0    /* plotted whirl radii, of eps */
#define FLUID_LAG_MIN 0.01       /* D_ref at least this share of Omega_nom */
#define FLUID_SHAPE_MAX 3.0      /* plotted lags, of D_ref */
#define STEP_WIDTH_MIN_S 0.02    /* unbalance_step's sharpest change, s */

#define SPLINE6 {"B0", "B1", "B2", "B3", "B4", "B5"}
#define SPLINE_CHANGE5 {"B1", "B2", "B3", "B4", "B5"} /* each less its value at x = 0 */
#define SLIP_LAWS {"Coulomb", "viscous", "quadratic", "break-away", "square root"}

const corr_family_info corr_families[AB_N_CORR_FAMILIES] = {
    [AB_CORR_NONE] = {"none", 0, {0}, "", "", "", "", "no correction"},
    [AB_CORR_ROTOR_HARMONIC] =
        {"rotor_harmonic", 8, {"cos psi", "sin psi", "cos 2psi", "sin 2psi", "cos 3psi", "sin 3psi", "cos 4psi", "sin 4psi"},
         "um", "ball", "psi (rotor-fixed angle), rad", "um",
         "a force periodic in the ball's angle on the rotor that grows with the centrifugal field: the race's "
         "geometry (form error, waviness, a step or a bump in the race, a tilted or offset race), fixed to the rotor"},
    [AB_CORR_LAB_HARMONIC] =
        {"lab_harmonic", 4, {"cos phi_b", "sin phi_b", "cos 2phi_b", "sin 2phi_b"}, "mm/s^2", "ball",
         "phi_b (absolute ball angle), rad", "mm/s^2",
         "a force on the ball fixed in space, once (or twice) per revolution of the ball: gravity in the plane of "
         "the race (a tilted rotor axis), or an external field (a magnet, an air stream) on the laboratory side"},
    [AB_CORR_SLIP_RACE] =
        {"slip_race", 5, SLIP_LAWS, "mN", "ball", "slip speed against the race, m/s", "mN",
         "a force that depends on how fast the ball slides or rolls on the race: a friction or rolling-"
         "resistance law that differs from the model's (velocity-dependent friction, a seal or wiper, lubricant film)"},
    [AB_CORR_SLIP_FLUID] =
        {"slip_fluid", 5, SLIP_LAWS, "mN", "ball", "slip speed against the fluid, m/s", "mN",
         "a force that depends on the ball's speed through the fluid: a drag law that differs from the model's "
         "(wall effects, neighbouring balls, a non-Newtonian fluid, a wake)"},
    [AB_CORR_ROTOR_SPEED] =
        {"rotor_speed", 6, SPLINE6, "mN", "ball", "rotor speed / nominal speed", "mN",
         "a push on the ball that depends on the rotor speed alone: speed-dependent coupling between rotor and "
         "balls (windage, a flow through the annulus, a speed-dependent race contact)"},
    [AB_CORR_TIME] =
        {"time", 6, SPLINE6, "mN", "ball", "time, s", "mN",
         "a slow drift of the forces on the ball during the run, unrelated to speed or position: heating, a "
         "changing fill, a drifting camera or drive calibration"},
    [AB_CORR_BETA_TIME] =
        {"beta_time", 5, SPLINE_CHANGE5, "%", "fluid coupling", "time, s", "% of beta_fl",
         "the fluid's coupling to the rotor (beta_fl) changes during the run: the fluid warms and its viscosity "
         "falls, or the fill or its distribution changes"},
    [AB_CORR_BETA_SPEED] =
        {"beta_speed", 5, SPLINE_CHANGE5, "%", "fluid coupling", "rotor speed / nominal speed", "% of beta_fl",
         "the fluid's coupling to the rotor (beta_fl) depends on the speed: a spin-up law other than the model's "
         "(boundary layers, secondary flow, a free surface)"},
    [AB_CORR_ROTOR_SIDE] =
        {"rotor_side", 6, {"stiffness", "stiffness cos 2theta", "stiffness sin 2theta", "damping", "damping cos 2theta", "damping sin 2theta"},
         "%", "rotor", "direction theta in the laboratory frame, rad", "% of k",
         "a force on the rotor from its support that the model's isotropic spring and damper miss: direction-"
         "dependent (anisotropic) stiffness or damping of the bearings or the frame, or a stiffer/softer support"},
    [AB_CORR_SUPPORT_LAW] =
        {"support_law", 5, {"stiffness", "cubic stiffness", "damping", "dry friction", "quadratic damping"},
         "% of k eps", "rotor", "radius of a circular whirl at the nominal speed / eps", "% of k eps",
         "a force on the rotor from its support that is not linear in its displacement and velocity: dry "
         "friction in a bearing, a rub or a shaft seal, a hardening or softening spring, a squeeze-film damper"},
    [AB_CORR_UNBALANCE_TIME] =
        {"unbalance_time", 8, {"x t", "y t", "x t^2", "y t^2", "x t^3", "y t^3", "x t^4", "y t^4"}, "g mm",
         "rotor", "time, s", "g mm",
         "the rotor's unbalance changes during the run (x along the unbalance, y ahead of it; powers of t / "
         "t_end): a shaft's thermal bow, a load that shifts, sediment or liquid collecting in the rotor"},
    [AB_CORR_FLUID_SLIP] =
        {"fluid_slip", 4, {"dry", "square root", "quadratic", "cubic"}, "% of beta D_ref", "fluid coupling",
         "lag of the fluid behind the rotor, rad/s", "% of beta D_ref",
         "the fluid's spin-up torque is not proportional to its lag behind the rotor: turbulent or nonlinear "
         "spin-up (a torque growing with the square of the lag), a seal or baffle dragging the fluid"},
    [AB_CORR_UNBALANCE_STEP] =
        {"unbalance_step", 4, {"x", "y", "onset", "width"}, "g mm", "rotor", "time, s", "g mm",
         "the rotor's unbalance changes once, around one moment (x along the unbalance, y ahead of it): a load "
         "that shifts, a part that comes loose or moves, laundry that falls into place; or a steady force on the "
         "balls that starts then (debris, a wiper), which in synchronous running moves them as a change of the "
         "unbalance across its mark (y) does: the angles alone do not tell the two apart",
         {NULL, NULL, "s", "s"}},
};

/* Uniform cubic B-spline j of n at x in [0, 1] (clamped there). The n
 * centres run from -h to 1 + h, h = 1 / (n - 3), so that on all of [0, 1]
 * the basis sums to one and reproduces every cubic: a constant or a linear
 * drift is exactly representable up to the ends of the run (centres on
 * [0, 1] alone sum to 5/6 at the ends, and a drift that grows to the end of
 * the run, like a warming fluid's, was bent there). */
static double bspline(int j, int n, double x) {
  x = fmin(fmax(x, 0.0), 1.0);
  double u = fabs(x * (n - 3) + 1 - j);
  if (u < 1) return 2.0 / 3.0 - u * u + 0.5 * u * u * u;
  if (u < 2) return (2 - u) * (2 - u) * (2 - u) / 6.0;
  return 0.0;
}

static double spline_sum(const mdl_params *p, double x) {
  int n = corr_families[p->corr_family].n_terms;
  double s = 0;
  for (int j = 0; j < n; j++) s += p->corr_c[j] * bspline(j, n, x);
  return s;
}

/* sum_j c_j-1 (B_j(x) - B_j(0)), j = 1..5, on the six B-splines of
 * spline_sum: every spline of them that is zero at x = 0. */
#define SPLINE_CHANGE_BASIS 6
static double spline_change(const double *c, double x) {
  double s = 0;
  for (int j = 1; j < SPLINE_CHANGE_BASIS; j++)
    s += c[j - 1] * (bspline(j, SPLINE_CHANGE_BASIS, x) - bspline(j, SPLINE_CHANGE_BASIS, 0.0));
  return s;
}

static double harmonics(const double *c, int n_orders, double angle) {
  double s = 0;
  for (int k = 1; k <= n_orders; k++) s += c[2 * k - 2] * cos(k * angle) + c[2 * k - 1] * sin(k * angle);
  return s;
}

/* sum_j c_j L_j(v), the odd slip laws (see the top of the file); the dry
 * ones (Coulomb, break-away) times load, the share of the reference load
 * (1 against the fluid, where no load presses the ball). */
static double slip_law(const mdl_params *p, double v, double load) {
  double v_ref = fmax(p->ball[0].R * p->nominal, 10 * SLIP_V0_M_S), u = v / v_ref;
  const double *c = p->corr_c;
  return load * (c[0] * tanh(v / p->v_eps) + c[3] * tanh(100 * u)) + c[1] * u + c[2] * u * fabs(u) +
         c[4] * u / sqrt(fabs(u) + p->v_eps / v_ref);
}

/* The normal load of ball b turning with the rotor at the nominal speed,
 * m_e R Omega_nom^2: the scale of the race's dry friction terms. */
static double reference_load(const mdl_params *p, const mdl_ball *b) {
  return fmax(b->m_e * b->R * p->nominal * p->nominal, 1e-9);
}

double corr_ball_force(const mdl_params *p, const mdl_ball *b, double t, double phi, double omega, double psi) {
  switch (p->corr_family) {
  case AB_CORR_ROTOR_HARMONIC: return b->m_e * omega * omega * 1e-6 * harmonics(p->corr_c, 4, psi);
  case AB_CORR_LAB_HARMONIC: return b->m_e * 1e-3 * harmonics(p->corr_c, 2, phi + psi);
  case AB_CORR_ROTOR_SPEED: return 1e-3 * spline_sum(p, p->nominal > 0 ? omega / p->nominal : 0);
  case AB_CORR_TIME: return 1e-3 * spline_sum(p, p->end > 0 ? t / p->end : 0);
  default: return 0.0;
  }
}

double corr_drag_force(const mdl_params *p, const mdl_ball *b, double v_rel) {
  (void)b;
  if (p->corr_family != AB_CORR_SLIP_FLUID) return 0.0;
  return 1e-3 * slip_law(p, v_rel, 1.0);
}

double corr_friction_force(const mdl_params *p, const mdl_ball *b, double v_slip, double normal_n) {
  if (p->corr_family != AB_CORR_SLIP_RACE) return 0.0;
  return -1e-3 * slip_law(p, v_slip, normal_n / reference_load(p, b));
}

double corr_beta_factor(const mdl_params *p, double t, double omega) {
  double x;
  if (p->corr_family == AB_CORR_BETA_TIME) x = p->end > 0 ? t / p->end : 0;
  else if (p->corr_family == AB_CORR_BETA_SPEED) x = p->nominal > 0 ? omega / p->nominal : 0;
  else return 1.0;
  return exp(0.01 * spline_change(p->corr_c, x));
}

static double complex rotor_side(const mdl_params *p, double complex w, double complex w_dot, double phi,
                                 double omega) {
  const double *c = p->corr_c;
  double complex turn = cexp(I * phi);
  double complex z = w * turn, z_dot = (w_dot + I * omega * w) * turn;
  double complex fixed = -p->k * 0.01 * (c[0] * z + (c[1] + I * c[2]) * conj(z)) -
                         p->c * 0.01 * (c[3] * z_dot + (c[4] + I * c[5]) * conj(z_dot));
  return fixed * conj(turn);
}

/* D_ref of fluid_slip: the fluid's lag on the design's ramp, rad/s. */
static double fluid_lag_ref(const mdl_params *p, const mdl_race *race) {
  double lag = race->beta > 0 ? fabs(p->accel) * race->J_fl / race->beta : 0;
  return fmax(lag, FLUID_LAG_MIN * fmax(p->nominal, 1.0));
}

/* The plot's D_ref: the first race's (the shape is one curve). */
static double plotted_lag_ref(const mdl_params *p) { return p->n_races > 0 ? fluid_lag_ref(p, &p->race[0]) : 1; }

/* sum_j c_j N_j(u), the odd lag laws of fluid_slip. */
static double fluid_lag_law(const double *c, double u) {
  return c[0] * tanh(100 * u) + c[1] * u / sqrt(fabs(u) + 1e-4) + c[2] * u * fabs(u) + c[3] * u * u * u;
}

double corr_fluid_torque(const mdl_params *p, const mdl_race *race, double lag_rad_s) {
  if (p->corr_family != AB_CORR_FLUID_SLIP) return 0.0;
  double ref = fluid_lag_ref(p, race);
  return 0.01 * race->beta * ref * fluid_lag_law(p->corr_c, lag_rad_s / ref);
}

/* unbalance_time's change of the unbalance at x = t / t_end, kg m, as a
 * complex number in the rotor frame. */
static double complex unbalance_change(const double *c, double x) {
  double complex u = 0;
  double power = 1;
  for (int j = 0; j < 4; j++) power *= x, u += (c[2 * j] + I * c[2 * j + 1]) * power;
  return 1e-6 * u;
}

/* unbalance_step's change of the unbalance at time t, kg m, rotor frame. */
static double complex unbalance_step(const double *c, double t) {
  double width_s = hypot(c[3], STEP_WIDTH_MIN_S);
  return 1e-6 * (c[0] + I * c[1]) * 0.5 * (1 + tanh((t - c[2]) / width_s));
}

static double support_eps(const mdl_params *p) {
  return fmax(p->M_tot > 0 ? p->unbalance / p->M_tot : 0, SUPPORT_EPS_MIN_M);
}

/* support_law's force in units of k eps, from u = z / eps, v = z' / v_ref. */
static double complex support_law(const double *c, double complex u, double complex v) {
  double speed = cabs(v);
  return -0.01 * (c[0] * u + c[1] * u * creal(u * conj(u)) + c[2] * v +
                  c[3] * v / hypot(speed, SUPPORT_DRY_SMOOTH) + c[4] * v * speed);
}

double complex corr_rotor_force(const mdl_params *p, double t, double complex w, double complex w_dot, double phi,
                                double omega, double alpha) {
  if (p->corr_family == AB_CORR_ROTOR_SIDE) return rotor_side(p, w, w_dot, phi, omega);
  if (p->corr_family == AB_CORR_UNBALANCE_TIME) /* as rotor_unbalance_force */
    return unbalance_change(p->corr_c, p->end > 0 ? fmin(fmax(t / p->end, 0.0), 1.0) : 0) *
           (omega * omega - I * alpha);
  if (p->corr_family == AB_CORR_UNBALANCE_STEP) return unbalance_step(p->corr_c, t) * (omega * omega - I * alpha);
  if (p->corr_family != AB_CORR_SUPPORT_LAW) return 0.0;
  /* isotropic: the law has the same form in the rotor frame, with the
   * fixed frame's velocity z' e^{-i phi} = w' + i Omega w */
  double eps = support_eps(p), v_ref = eps * fmax(p->nominal, 1.0);
  return p->k * eps * support_law(p->corr_c, w / eps, (w_dot + I * omega * w) / v_ref);
}

double corr_shape(const mdl_params *p, double x) {
  const double *c = p->corr_c;
  switch (p->corr_family) {
  case AB_CORR_ROTOR_HARMONIC: return harmonics(c, 4, x);
  case AB_CORR_LAB_HARMONIC: return harmonics(c, 2, x);
  case AB_CORR_SLIP_RACE: return -slip_law(p, x, 1.0); /* at the reference load */
  case AB_CORR_SLIP_FLUID: return slip_law(p, x, 1.0);
  case AB_CORR_ROTOR_SPEED: return spline_sum(p, x);
  case AB_CORR_TIME: return spline_sum(p, p->end > 0 ? x / p->end : 0);
  /* the change of the coupling, % of beta_fl */
  case AB_CORR_BETA_TIME: return 100 * expm1(0.01 * spline_change(c, p->end > 0 ? x / p->end : 0));
  case AB_CORR_BETA_SPEED: return 100 * expm1(0.01 * spline_change(c, x));
  /* stiffness along direction theta: z = e^{i theta}, the radial part */
  case AB_CORR_ROTOR_SIDE: return c[0] + c[1] * cos(2 * x) + c[2] * sin(2 * x);
  /* the size of the force on a circular whirl z = x eps e^{i Omega_nom t}:
   * one curve that every term shows in */
  case AB_CORR_SUPPORT_LAW: return 100 * cabs(support_law(c, x, I * x));
  case AB_CORR_UNBALANCE_TIME: return 1e6 * cabs(unbalance_change(c, p->end > 0 ? x / p->end : 0));
  case AB_CORR_FLUID_SLIP: return 100 * fluid_lag_law(c, x / plotted_lag_ref(p));
  case AB_CORR_UNBALANCE_STEP: return 1e6 * cabs(unbalance_step(c, x));
  default: return 0.0;
  }
}

void corr_shape_range(const mdl_params *p, double *lo, double *hi) {
  double v_max = p->ball[0].R * p->nominal;
  switch (p->corr_family) {
  case AB_CORR_SLIP_RACE: *lo = -v_max, *hi = 0.2 * v_max; return; /* the ball lags: slip < 0 */
  case AB_CORR_SLIP_FLUID: *lo = -0.2 * v_max, *hi = v_max; return;
  case AB_CORR_ROTOR_SPEED: case AB_CORR_BETA_SPEED: *lo = 0, *hi = 1; return;
  case AB_CORR_TIME: case AB_CORR_BETA_TIME: *lo = 0, *hi = p->end; return;
  case AB_CORR_SUPPORT_LAW: *lo = 0, *hi = SUPPORT_SHAPE_MAX; return;
  case AB_CORR_UNBALANCE_TIME: case AB_CORR_UNBALANCE_STEP: *lo = 0, *hi = p->end; return;
  case AB_CORR_FLUID_SLIP: *lo = 0, *hi = FLUID_SHAPE_MAX * plotted_lag_ref(p); return;
  default: *lo = 0, *hi = 2 * M_PI; return;
  }
}
