/* smooth.h -- a measured angle, smoothed: speed and acceleration from the
 * same least-squares cubic B-spline that drives a recording's simulation. */
#ifndef AB_SOLVE_SMOOTH_H
#define AB_SOLVE_SMOOTH_H

#include <stddef.h>

#include "autobal.h"

/* smooth[i], speed[i], accel[i] (any may be NULL) of the spline through the
 * finite (t, angle) samples, at every t[i]; the same spline a sim builds
 * from these samples with ab_sim_set_drive_samples. */
int sim_smooth_angle(ab_ctx *ctx, size_t n, const double *t, const double *angle,
                     double knot_dt, double *smooth, double *speed, double *accel);

#endif
