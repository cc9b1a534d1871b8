/* run_plot.c -- run-up figures: speeds and whirl (fig. 9's layout), and the
 * drag-model comparison (fig. 11). Reports draw only what they are handed. */
#include "run_plot.h"

#include <stdio.h>
#include <math.h>
#include <stdlib.h>

#include "svg_plot.h"

/* One colour per ball (Okabe-Ito, colour-blind safe), the first the single ball's. */
static const char *const ball_colors[] = {"#d55e00", "#009e73", "#cc79a7", "#e69f00",
                                          "#0072b2", "#f0e442", "#56b4e9", "#999999"};
#define N_BALL_COLORS ((int)(sizeof ball_colors / sizeof ball_colors[0]))

/* psi of every ball (wrapped to a turn around pi, where balance is), for
 * several balls: where they settle is the point of the picture. */
static rp_plot *psi_plot(const ab_sim *sim, size_t n, const double *t, double *work) {
  rp_plot *p = rp_plot_create("Ball positions", "time t [s]", "\u03c8 (ball \u2212 rotor) [rad]");
  if (!p) return NULL;
  for (int k = 0; k < ab_sim_n_balls(sim); k++) {
    const double *psi = ab_sim_ball_psi(sim, k);
    for (size_t i = 0; i < n; i++) work[(size_t)k * n + i] = M_PI + remainder(psi[i] - M_PI, 2 * M_PI);
    char name[32];
    snprintf(name, sizeof name, "ball %d", k);
    rp_plot_add_line(p, name, n, t, work + (size_t)k * n, ball_colors[k % N_BALL_COLORS], 0);
  }
  rp_plot_set_size(p, 900, 260);
  return p;
}

char *rp_run_figure_svg(const ab_sim *sim, const char *title) {
  size_t n = ab_sim_n_samples(sim);
  const double *t = ab_sim_column(sim, AB_COL_T);
  ab_metrics m;
  if (n == 0 || ab_sim_metrics(sim, &m) != AB_OK) return NULL;
  int nb = ab_sim_n_balls(sim);
  double *amp_mm = malloc(n * (size_t)(1 + nb) * sizeof *amp_mm);
  if (!amp_mm) return NULL;
  const double *amp = ab_sim_column(sim, AB_COL_AMPLITUDE);
  for (size_t i = 0; i < n; i++) amp_mm[i] = 1e3 * amp[i];

  rp_figure *fig = rp_figure_create(title);
  rp_plot *speeds = rp_plot_create("Speeds", "time t [s]", "angular speed [rad/s]");
  rp_plot *whirl = rp_plot_create("Rotor whirl", "time t [s]", "whirl amplitude [mm]");
  char *svg = NULL;
  if (fig && speeds && whirl) {
    rp_plot_add_line(speeds, "rotor", n, t, ab_sim_column(sim, AB_COL_ROTOR_SPEED), "#000000", 0);
    rp_plot_add_line(speeds, "fluid", n, t, ab_sim_column(sim, AB_COL_FLUID_SPEED), "#56b4e9", 1);
    int nb = ab_sim_n_balls(sim);
    for (int k = 0; k < nb; k++) {
      char name[32];
      snprintf(name, sizeof name, nb > 1 ? "ball %d" : "ball", k);
      rp_plot_add_line(speeds, name, n, t, ab_sim_ball_speed(sim, k), ball_colors[k % N_BALL_COLORS], 0);
    }
    rp_plot_add_vline(speeds, m.t_nominal_s, "nominal speed");
    char label[64];
    snprintf(label, sizeof label, "synchronised (\u0394t = %.2f s)", m.sync_delay_s);
    if (m.synchronised) rp_plot_add_vline(speeds, m.t_nominal_s + m.sync_delay_s, label);
    rp_plot_add_line(whirl, "amplitude", n, t, amp_mm, "#0072b2", 0);
    rp_plot_add_vline(whirl, m.t_nominal_s, NULL);
    rp_plot_set_size(speeds, 900, 380);
    rp_plot_set_size(whirl, 900, 260);
    rp_figure_add(fig, speeds);
    rp_figure_add(fig, whirl);
    speeds = whirl = NULL;
    rp_plot *psi = nb > 1 ? psi_plot(sim, n, t, amp_mm + n) : NULL;
    if (psi) rp_figure_add(fig, psi);
    svg = nb > 1 && !psi ? NULL : rp_figure_svg(fig);
  }
  rp_plot_destroy(speeds);
  rp_plot_destroy(whirl);
  rp_figure_destroy(fig);
  free(amp_mm);
  return svg;
}

char *rp_drag_compare_svg(const dsg_drag_compare *c, const char *title) {
  static const char *colors[DSG_DRAG_CASES] = {"#e69f00", "#009e73", "#0072b2", "#d55e00"};
  rp_plot *p = rp_plot_create(title, "time t [s]", "ball speed [rad/s]");
  if (!p) return NULL;
  const dsg_drag_case *wall = &c->cases[DSG_DRAG_CASES - 1];
  rp_plot_add_line(p, "rotor", wall->n, wall->t, wall->rotor_speed, "#000000", 1);
  for (int i = 0; i < DSG_DRAG_CASES; i++) {
    const dsg_drag_case *k = &c->cases[i];
    char label[96];
    snprintf(label, sizeof label, "%s (\u0394t = %.2f s)", k->label, k->metrics.sync_delay_s);
    rp_plot_add_line(p, label, k->n, k->t, k->ball_speed, colors[i], 0);
  }
  rp_plot_add_vline(p, wall->metrics.t_nominal_s, "nominal speed");
  if (c->paper_rig) { /* the paper's fig. 11 window */
    rp_plot_set_xrange(p, 8, 25);
    rp_plot_set_yrange(p, 40, 80);
  }
  rp_plot_set_size(p, 900, 420);
  char *svg = rp_plot_svg(p);
  rp_plot_destroy(p);
  return svg;
}
