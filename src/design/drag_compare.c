/* drag_compare.c -- Table 1 of the seed paper on any design.
 *
 * The paper compares its velocity-dependent drag (Jan & Chen's wall curve,
 * here docs/model.md's stand-in) with three constant C_D: 0.74 (the high-Re
 * limit), 3.7 (the mean C_D* after 13.8 s) and 2.0 in between, by the
 * synchronisation delay Delta t and its deviation from the wall law's.
 */
#include "drag_compare.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "core/design.h"

static const struct {
  const char *label;
  double cd;
  double paper;
} table1[DSG_DRAG_CASES] = {
    {"constant 0.74", 0.74, 4.66},
    {"constant 2.0", 2.0, 3.10},
    {"constant 3.7", 3.7, 2.22},
    {"wall law", NAN, 3.78},
};

/* What makes a design the paper's rig (docs/model.md section 6): the
 * values the paper states. Only there are its Table 1 numbers comparable. */
static const struct {
  int key;
  double value;
} paper_rig[] = {
    {AB_KEY_DRIVE_NOMINAL, 70},       {AB_KEY_DRIVE_ACCEL, 6},
    {AB_KEY_ROTOR_UNBALANCE, 512},    {AB_KEY_ROTOR_NATFREQ, 50},
    {AB_KEY_BALL_MASS, 7.6},          {AB_KEY_BALL_COUNT, 1},
    {AB_KEY_FLUID_DENSITY, 760},      {AB_KEY_FLUID_VISCOSITY, 0.65},
    {AB_KEY_FLUID_BETA, 720e-6},
};

static int is_paper_rig(const ab_design *d) {
  for (size_t i = 0; i < sizeof paper_rig / sizeof paper_rig[0]; i++)
    if (!(fabs(d->value[paper_rig[i].key] - paper_rig[i].value) <= 1e-3 * paper_rig[i].value))
      return 0;
  const char *profile = d->text[AB_KEY_DRIVE_PROFILE];
  return !(profile && *profile);
}

static int run_case(ab_ctx *ctx, const ab_design *base, dsg_drag_case *c) {
  ab_design *d = NULL;
  ab_sim *sim = NULL;
  int status = ab_design_copy(ctx, base, &d);
  if (status == AB_OK)
    status = ab_design_set(ctx, d, "drag.law", isnan(c->cd) ? "wall" : "constant");
  if (status == AB_OK && !isnan(c->cd)) status = ab_design_set_number(ctx, d, "drag.cd", c->cd);
  if (status == AB_OK) status = ab_sim_create(ctx, d, &sim);
  if (status == AB_OK) status = ab_sim_run(sim);
  if (status == AB_OK) status = ab_sim_metrics(sim, &c->metrics);
  if (status == AB_OK) {
    c->n = ab_sim_n_samples(sim);
    c->t = malloc(c->n * sizeof(double));
    c->ball_speed = malloc(c->n * sizeof(double));
    c->rotor_speed = malloc(c->n * sizeof(double));
    if (!c->t || !c->ball_speed || !c->rotor_speed) status = ab_fail(ctx, AB_ERR_NOMEM, "drag comparison");
    else {
      memcpy(c->t, ab_sim_column(sim, AB_COL_T), c->n * sizeof(double));
      memcpy(c->ball_speed, ab_sim_column(sim, AB_COL_BALL_SPEED), c->n * sizeof(double));
      memcpy(c->rotor_speed, ab_sim_column(sim, AB_COL_ROTOR_SPEED), c->n * sizeof(double));
    }
  }
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  return status;
}

int dsg_drag_compare_run(ab_ctx *ctx, const ab_design *d, dsg_drag_compare *out) {
  memset(out, 0, sizeof *out);
  for (int i = 0; i < DSG_DRAG_CASES; i++) {
    dsg_drag_case *c = &out->cases[i];
    c->label = table1[i].label;
    c->cd = table1[i].cd;
    c->paper_sync_delay_s = table1[i].paper;
    int status = run_case(ctx, d, c);
    if (status != AB_OK) {
      dsg_drag_compare_free(out);
      return status;
    }
  }
  out->paper_rig = is_paper_rig(d);
  double wall = out->cases[DSG_DRAG_CASES - 1].metrics.sync_delay_s;
  for (int i = 0; i < DSG_DRAG_CASES; i++)
    out->cases[i].deviation = wall > 0 ? out->cases[i].metrics.sync_delay_s / wall - 1.0 : NAN;
  return AB_OK;
}

void dsg_drag_compare_free(dsg_drag_compare *c) {
  for (int i = 0; i < DSG_DRAG_CASES; i++) {
    free(c->cases[i].t), free(c->cases[i].ball_speed), free(c->cases[i].rotor_speed);
    c->cases[i].t = c->cases[i].ball_speed = c->cases[i].rotor_speed = NULL;
  }
}
