/* fit_trace.h -- what a fit report draws besides the fit's own series,
 * computed here so the report only draws what it is handed. */
#ifndef AB_FIT_FIT_TRACE_H
#define AB_FIT_FIT_TRACE_H

#include "autobal.h"

#define FIT_DRAG_LAW_POINTS 161

/* The drag law of a fitted design on Re = 1 .. 1e5, log-spaced. */
typedef struct fit_drag_law {
  int have; /* 0: the law could not be evaluated (left out of the figure) */
  double re[FIT_DRAG_LAW_POINTS], cd[FIT_DRAG_LAW_POINTS];
} fit_drag_law;

/* Sample the drag law of fit's design into out. A law that cannot be
 * evaluated gives have = 0 and leaves ctx clear: it is not an error. */
void fit_drag_law_sample(ab_ctx *ctx, const ab_fit *fit, fit_drag_law *out);

#endif
