/* sim_values.c -- the design numbers an ab_sim holds and the model
 * parameters built from them.
 *
 * Invariant: sim->params (and a ramp drive) were built from sim->built;
 * sim_refresh_params rebuilds them whenever sim->value differs. Setting one
 * number (ab_sim_set_value) checks only that key and leaves the rebuild to
 * the next run, so a fit that moves a few keys per evaluation does not
 * revalidate the whole design each time. Neither integrate.c nor sim.c is
 * called from here: both call into this file, never the other way.
 */
#include <stdio.h>
#include <string.h>

#include "core/ctx.h"
#include "sim_impl.h"

int sim_refresh_params(ab_sim *sim, char *err, size_t errlen) {
  if (memcmp(sim->value, sim->built, sizeof sim->value) == 0) return 0;
  mdl_drag_table table = {sim->table_n, sim->table_re, sim->table_cd};
  if (mdl_params_build(sim->value, &table, &sim->params, err, errlen) != 0) return -1;
  memcpy(sim->built, sim->value, sizeof sim->value);
  sim->params.extra = sim->extra.fn ? &sim->extra : NULL;
  if (sim->drive.kind == MDL_DRIVE_RAMP) {
    sim->drive.accel = sim->params.accel;
    sim->drive.nominal = sim->params.nominal;
  }
  return 0;
}

/* The key id named by key, or key_id when key is NULL, into *id: a
 * numeric design key, or a failure. */
static int resolve_key(ab_sim *sim, const char *key, int key_id, const char *call, int *id) {
  *id = key ? des_key_id(key) : key_id;
  if (key && *id < 0) return des_fail_unknown(sim->ctx, call, key);
  if (*id < 0 || *id >= AB_N_KEYS)
    return ab_fail(sim->ctx, AB_ERR_ARG, "%s: key id %d is not a design key", call, *id);
  if (ab_keys[*id].type == AB_T_STR)
    return ab_fail(sim->ctx, AB_ERR_ARG, "%s: key '%s' is text, not a number", call, ab_keys[*id].name);
  return AB_OK;
}

int ab_sim_set_value(ab_sim *sim, const char *key, int key_id, double value) {
  if (!sim) return AB_ERR_ARG;
  int id, status = resolve_key(sim, key, key_id, "ab_sim_set_value", &id);
  if (status != AB_OK) return status;
  char where[320];
  snprintf(where, sizeof where, "%s: ab_sim_set_value %s=%.17g", sim->design_path, ab_keys[id].name, value);
  status = des_check_number(sim->ctx, id, value, where);
  if (status == AB_OK) sim->value[id] = value;
  return status;
}

int ab_sim_get_value(ab_sim *sim, const char *key, int key_id, double *value) {
  if (!sim || !value) return AB_ERR_ARG;
  int id, status = resolve_key(sim, key, key_id, "ab_sim_get_value", &id);
  if (status == AB_OK) *value = sim->value[id];
  return status;
}
