/* drag.h -- drag laws C_D(Re) of docs/model.md §3 and the drag force on a ball. */
#ifndef AB_MODEL_DRAG_H
#define AB_MODEL_DRAG_H

#include "params.h"

/* C_D of the design's law at Reynolds number re > 0. */
double drag_cd(const mdl_params *p, double re);

/* |v| C_D(Re) for relative speed |v| (m/s) of a ball of diameter d.
 * Finite as |v| -> 0: laws with a Stokes term give 24 kappa nu / d there. */
double drag_speed_times_cd(const mdl_params *p, double speed, double d);

/* Drag force on a ball along the track, N: 1/2 rho A C_D v |v|, with v the
 * fluid speed relative to the ball (m/s, positive pushes the ball forward). */
double drag_force(const mdl_params *p, const mdl_ball *b, double v);

#endif
