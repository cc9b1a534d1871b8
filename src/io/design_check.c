/* design_check.c -- ab_design_review: what is legal but probably wrong.
 *
 * Two checks, both warnings kept in the design (the library never prints):
 * every key given in the file or by --set against its typical range
 * (core/plausible.def, naming the probable unit slip), and the balancing
 * capacity sum m_e R_b against the unbalance m_u r_u (docs/model.md §5):
 * below AB_CAPACITY_LOW the balls cannot cancel the unbalance, far above
 * AB_CAPACITY_HIGH one ball alone over-compensates it.
 */
#include <math.h>
#include <string.h>

#include "core/ctx.h"
#include "core/design.h"
#include "core/plausible.h"
#include "io/drive_profile.h"
#include "model/params.h"

static void review_ranges(ab_design *d) {
  for (int id = 0; id < AB_N_KEYS; id++) {
    if (d->line[id] == 0 || ab_keys[id].type != AB_T_NUM) continue; /* defaults are typical */
    char msg[512], where[512];
    if (!des_plausibility(ab_keys[id].name, d->value[id], msg, sizeof msg)) continue;
    des_where_key(d, id, where, sizeof where);
    des_warn(d, "%s: key '%s': %s", where, ab_keys[id].name, msg);
  }
}

/* The capacity needs only masses and radii: build the parameters with a
 * constant drag law, so no drag table has to be read. */
static void review_capacity(ab_design *d) {
  double value[AB_N_KEYS];
  memcpy(value, d->value, sizeof value);
  value[AB_KEY_DRAG_LAW] = AB_DRAG_CONSTANT;
  mdl_params p;
  char err[256];
  if (mdl_params_build(value, NULL, &p, err, sizeof err) != 0) return; /* validation reports it */
  double ratio = mdl_capacity_ratio(&p), capacity_g_mm = ratio * value[AB_KEY_ROTOR_UNBALANCE];
  char where[512];
  des_where_key(d, AB_KEY_ROTOR_UNBALANCE, where, sizeof where);
  if (isinf(ratio))
    des_warn(d, "%s: key 'rotor.unbalance_g_mm': no unbalance; the balls have nothing to cancel and "
                "will add their own", where);
  else if (ratio < AB_CAPACITY_LOW)
    des_warn(d,
             "%s: balancing capacity sum m_e R_b = %.4g g mm is %.3g x the unbalance m_u r_u = "
             "%.4g g mm: the balls cannot cancel it (they may synchronise, but the rotor stays "
             "unbalanced)",
             where, capacity_g_mm, ratio, value[AB_KEY_ROTOR_UNBALANCE]);
  else if (ratio > AB_CAPACITY_HIGH && p.n_balls == 1)
    des_warn(d,
             "%s: balancing capacity sum m_e R_b = %.4g g mm is %.3g x the unbalance m_u r_u = "
             "%.4g g mm: one ball that large over-compensates (settles with residual vibration)",
             where, capacity_g_mm, ratio, value[AB_KEY_ROTOR_UNBALANCE]);
  else if (ratio > AB_CAPACITY_HIGH)
    des_warn(d,
             "%s: balancing capacity sum m_e R_b = %.4g g mm is %.3g x the unbalance m_u r_u = "
             "%.4g g mm: far more than needed (the balls must spread out to cancel it; friction "
             "then holds them easily beside the ideal position)",
             where, capacity_g_mm, ratio, value[AB_KEY_ROTOR_UNBALANCE]);
}

/* Read drive.profile when it names a file other than the one read. */
static int review_profile(ab_ctx *ctx, ab_design *d) {
  const char *rel = d->text[AB_KEY_DRIVE_PROFILE];
  if (!rel || !*rel) {
    des_profile_free(&d->profile);
    return AB_OK;
  }
  if (d->profile.source && strcmp(d->profile.source, rel) == 0) return AB_OK;
  return io_drive_profile_load(ctx, d, rel, &d->profile);
}

int ab_design_review(ab_ctx *ctx, ab_design *d) {
  if (!d) return ab_fail(ctx, AB_ERR_ARG, "ab_design_review: design is NULL");
  des_clear_warnings(d);
  int status = ab_design_validate(ctx, d);
  if (status == AB_OK) status = review_profile(ctx, d);
  if (status != AB_OK) return status;
  review_ranges(d);
  review_capacity(d);
  return AB_OK;
}
