/* drive_profile.h -- reads a measured run-up (the design key drive.profile). */
#ifndef AB_IO_DRIVE_PROFILE_H
#define AB_IO_DRIVE_PROFILE_H

#include "core/design.h"

/* Read the CSV file rel (relative to the design's file) into out: '#'
 * comment lines, a header with t_s and one of rotor_speed_rad_s or
 * rotor_angle_rad (columns note_* ignored), then one row per sample. Errors
 * (AB_ERR_IO, AB_ERR_PARSE, AB_ERR_UNPHYSICAL) name the file, line and
 * column; on failure out is left empty. */
int io_drive_profile_load(ab_ctx *ctx, const ab_design *d, const char *rel, des_profile *out);

#endif
