/* drag_table.h -- a measured drag curve C_D(Re) from a CSV file. */
#ifndef AB_IO_DRAG_TABLE_H
#define AB_IO_DRAG_TABLE_H

#include "core/design.h"

/* Read "re,cd" rows (comment lines '#', one header line) from rel, resolved
 * against the design file's folder; Re strictly increasing, both positive.
 * Returns ln Re and ln C_D arrays (malloc'd). Errors name file and line. */
int drag_table_load(ab_ctx *ctx, const ab_design *d, const char *rel, int *n, double **log_re,
                    double **log_cd);

#endif
