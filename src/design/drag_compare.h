/* drag_compare.h -- the paper's Table 1: the run-up with four drag models. */
#ifndef AB_DESIGN_DRAG_COMPARE_H
#define AB_DESIGN_DRAG_COMPARE_H

#include "autobal.h"

#define DSG_DRAG_CASES 4

typedef struct dsg_drag_case {
  const char *label;        /* "constant 0.74", ... , "wall law" */
  double cd;                /* constant C_D, or NAN for the wall law */
  double paper_sync_delay_s;/* Table 1 of the seed paper */
  ab_metrics metrics;       /* this model's run */
  double deviation;         /* (dt - dt_wall) / dt_wall */
  size_t n;                 /* samples of the run */
  double *t, *ball_speed, *rotor_speed; /* malloc'd, n each */
} dsg_drag_case;

typedef struct dsg_drag_compare {
  dsg_drag_case cases[DSG_DRAG_CASES]; /* 0.74, 2.0, 3.7, wall law */
  int paper_rig; /* the design is the paper's rig: its Table 1 numbers apply */
} dsg_drag_compare;

/* Run the design with drag.law = constant (0.74, 2.0, 3.7) and wall. */
int dsg_drag_compare_run(ab_ctx *ctx, const ab_design *d, dsg_drag_compare *out);
void dsg_drag_compare_free(dsg_drag_compare *c);

#endif
