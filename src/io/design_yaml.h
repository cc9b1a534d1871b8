/* design_yaml.h -- the YAML design-file reader (ab_design_load in autobal.h)
 * and resolving file names written inside a design. */
#ifndef AB_IO_DESIGN_YAML_H
#define AB_IO_DESIGN_YAML_H

#include "autobal.h"

/* rel as seen from the directory of the design's file (d->path): absolute
 * paths and designs without a file give rel unchanged. Returns a malloc'd
 * string the caller frees, or NULL when out of memory (or rel is NULL). */
char *des_resolve_path(const ab_design *d, const char *rel);

#endif
