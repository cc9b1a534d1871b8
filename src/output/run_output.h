/* run_output.h -- a simulated run as CSV and its summary as JSON. */
#ifndef AB_OUTPUT_RUN_OUTPUT_H
#define AB_OUTPUT_RUN_OUTPUT_H

#include "autobal.h"
#include "core/atomic_file.h"
#include "io/json.h"

/* All columns of the run (ball 0), then ball<i>_angle_rad, _speed_rad_s,
 * _psi_rad, _fluid_speed_rad_s, _re, _cd, _normal_force_n of balls i >= 1,
 * as CSV text appended to out. */
int io_run_csv_text(ab_ctx *ctx, const ab_sim *sim, ab_buf *out);
/* The same, written atomically to path. */
int io_write_run_csv(ab_ctx *ctx, const ab_sim *sim, const char *path);
/* The §5 metrics and the CVODES statistics as members of the open object. */
void io_json_metrics(json_writer *w, const ab_metrics *m);

#endif
