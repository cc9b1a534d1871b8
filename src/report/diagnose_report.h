/* diagnose_report.h -- a diagnosis as a self-contained HTML page. */
#ifndef AB_REPORT_DIAGNOSE_REPORT_H
#define AB_REPORT_DIAGNOSE_REPORT_H

#include "diagnose/diagnose.h"

/* Write DIR/index.html (DIR must exist). */
int rp_diagnose_report_write(ab_ctx *ctx, const dx_result *r, const char *design_path,
                             const char *recording_path, const char *dir);

#endif
