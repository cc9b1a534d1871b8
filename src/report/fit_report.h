/* fit_report.h -- the HTML page of one identification (`autobal fit --report`).
 *
 * The page shows what a fit found and whether to believe it: the fitted
 * parameters with standard errors, measured and fitted speeds and psi, the
 * psi residuals against the noise band, the drag coefficient recovered from
 * the measurement beside the model's law (the seed paper's figs. 9 and 10),
 * and the parameter and correlation tables.  Self-contained: inline SVG and
 * CSS, no reference to anything outside the file.
 */
#ifndef AB_REPORT_FIT_REPORT_H
#define AB_REPORT_FIT_REPORT_H

#include "autobal.h"
#include "fit/fit_trace.h"

/* Write DIR/index.html for fit (dir is created if missing, one level or
 * more), with the drag law sampled by fit_drag_law_sample (the page only
 * draws; it runs nothing).  design_path and recording_path are only named
 * on the page.
 * The file is replaced atomically.  Returns AB_OK, AB_ERR_IO with
 * "path: reason" in ctx, AB_ERR_NOMEM, or AB_ERR_ARG for a NULL argument. */
int rp_fit_report_write(ab_ctx *ctx, const ab_fit *fit, const fit_drag_law *law,
                        const char *design_path, const char *recording_path, const char *dir);

/* A value v and its standard error e with one shared power of ten: the
 * returned exponent (a multiple of 3, or 0 when 0.01 <= |v| < 1000) and
 * mantissas in vtxt, etxt (n bytes each), with as many decimals as show e
 * to two significant figures (720.014e-6, 0.105e-6 -> "720.01", "0.10",
 * -6).  A non-finite or zero e gives v to five figures and etxt "-"; a
 * non-finite v gives "-" for both. */
int rp_fit_format(double v, double e, char *vtxt, char *etxt, size_t n);

#endif
