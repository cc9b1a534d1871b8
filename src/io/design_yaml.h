/* design_yaml.h -- the YAML design-file reader (ab_design_load in autobal.h).
 * Resolving file names written inside a design (des_resolve_path) is the
 * design store's, core/design.h. */
#ifndef AB_IO_DESIGN_YAML_H
#define AB_IO_DESIGN_YAML_H

#include "autobal.h"

#include "core/design.h"

#endif
