/* solver_error.c -- a CVODES failure as the sim's error: the call, the
 * time, CVODES's flag name and the message its error handler left
 * (integrate.c sets the handler), and the model's own reason if it gave
 * one. Its own file because integrate.c and sensitivity.c both report
 * through it, and sensitivity.c is called from integrate.c. */
#include <cvodes/cvodes.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/ctx.h"
#include "sim_impl.h"

int sim_cv_fail(ab_sim *sim, int flag, const char *call, double t) {
  char *name = CVodeGetReturnFlagName(flag);
  int code = ab_fail(sim->ctx, AB_ERR_SOLVER, "%s: %s failed at t = %.6g s: %s%s%s%s",
                     sim->design_path, call, t, name ? name : "?",
                     sim->solver_msg[0] ? " (" : "", sim->solver_msg,
                     sim->solver_msg[0] ? ")" : "");
  if (sim->solver.err[0]) {
    char first[AB_ERRMSG_LEN];
    snprintf(first, sizeof first, "%s", sim->ctx->errmsg);
    ab_fail(sim->ctx, code, "%s; model: %s", first, sim->solver.err);
  }
  free(name);
  return code;
}
