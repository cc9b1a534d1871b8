/* fit_trace.c -- the drag law a fit report sets beside the measured C_D*
 * (the paper's fig. 10), evaluated on the fitted design. */
#include "fit_trace.h"

#include <math.h>

void fit_drag_law_sample(ab_ctx *ctx, const ab_fit *fit, fit_drag_law *out) {
  for (int i = 0; i < FIT_DRAG_LAW_POINTS; i++)
    out->re[i] = pow(10.0, 5.0 * i / (FIT_DRAG_LAW_POINTS - 1));
  ab_sim *sim = NULL;
  out->have = fit && ab_sim_create(ctx, ab_fit_design(fit), &sim) == AB_OK &&
              ab_sim_drag_cd(sim, FIT_DRAG_LAW_POINTS, out->re, out->cd) == AB_OK;
  ab_sim_destroy(sim);
  ab_ctx_clear(ctx);
}
