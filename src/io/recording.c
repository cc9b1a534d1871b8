/* recording.c -- camera recordings (docs/recording-format.md): the object,
 * its metadata, recordings built from frames in memory, and the getters.
 * Files are read in recording_read.c, written in recording_write.c; the
 * angles are checked and unwrapped in recording_unwrap.c; the helpers all
 * of them share (messages, locale, memory) are in recording_impl.c.
 */

#include "recording_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "core/design.h"
#include "core/csv_line.h"

static char *dup_n(const char *s, size_t n) {
  char *p = malloc(n + 1);
  if (!p) return NULL;
  memcpy(p, s, n);
  p[n] = '\0';
  return p;
}

/* ---- metadata ----------------------------------------------------------------- */

int rec_add_meta(ab_recording *r, const char *k, size_t kn, const char *v, size_t vn, size_t line) {
  if (r->n_meta == r->meta_cap) { /* doubling: 200 000 lines must not be quadratic */
    size_t cap = r->meta_cap ? 2 * r->meta_cap : 16;
    rec_meta *m = realloc(r->meta, cap * sizeof *m);
    if (!m) return AB_ERR_NOMEM;
    r->meta = m;
    r->meta_cap = cap;
  }
  rec_meta *m = &r->meta[r->n_meta];
  *m = (rec_meta){dup_n(k, kn), dup_n(v, vn), line};
  if (!m->key || !m->value) {
    free(m->key);
    free(m->value);
    return AB_ERR_NOMEM;
  }
  r->n_meta++;
  return AB_OK;
}

/* Metadata keys that hold numbers, with the design key giving their range
 * (NULL: only "positive"). A bad value is reported at its own line here,
 * not later as if it came from the command line. */
static const struct {
  const char *meta, *design_key, *unit;
} number_meta[] = {
    {"fps", NULL, "1/s"},
    {"fluid_density_kg_m3", "fluid.density_kg_m3", "kg/m^3"},
    {"fluid_viscosity_mm2_s", "fluid.viscosity_mm2_s", "mm^2/s"},
};

const char *rec_meta_value_problem(const char *k, const char *v, char *why, size_t n) {
  for (size_t i = 0; i < sizeof number_meta / sizeof number_meta[0]; i++) {
    if (strcmp(k, number_meta[i].meta) != 0) continue;
    double x;
    if (csv_number(v, 0, &x) != 0 || !(x > 0)) {
      snprintf(why, n, "metadata '%s': '%.40s' is not a positive number (%s)", k, v,
               number_meta[i].unit);
      return why;
    }
    int id = number_meta[i].design_key ? des_key_id(number_meta[i].design_key) : -1;
    if (id >= 0 && !(x >= ab_keys[id].lo && x <= ab_keys[id].hi)) {
      snprintf(why, n, "metadata '%s': %g %s is outside the physical range %g .. %g of '%s'", k,
               x, number_meta[i].unit, ab_keys[id].lo, ab_keys[id].hi, ab_keys[id].name);
      return why;
    }
  }
  return NULL;
}

/* The design's own message for a metadata value, without the "--set K=V: "
 * it starts with (the value came from the recording, not the command line). */
static const char *without_set(const char *msg) {
  if (strncmp(msg, "--set ", 6) != 0) return msg;
  const char *colon = strstr(msg, ": ");
  return colon ? colon + 2 : msg;
}

/* Metadata entry i of r that the failure message names (by its design
 * key), or -1. */
static long meta_named(const ab_recording *r, const char *msg, const size_t *applied, int n) {
  for (int k = 0; k < n; k++) {
    const char *key = NULL;
    for (size_t j = 0; j < sizeof number_meta / sizeof number_meta[0]; j++)
      if (strcmp(r->meta[applied[k]].key, number_meta[j].meta) == 0) key = number_meta[j].design_key;
    char quoted[80];
    snprintf(quoted, sizeof quoted, "'%s'", key ? key : "");
    if (key && strstr(msg, quoted)) return (long)applied[k];
  }
  return -1;
}

int ab_recording_check_design(ab_ctx *ctx, const ab_recording *r, const ab_design *d) {
  if (!r || !d) return ab_fail(ctx, AB_ERR_ARG, "ab_recording_check_design: NULL argument");
  ab_design *copy = NULL;
  int rc = ab_design_copy(ctx, d, &copy);
  size_t applied[sizeof number_meta / sizeof number_meta[0]];
  int n = 0;
  for (size_t j = 0; j < sizeof number_meta / sizeof number_meta[0] && !rc; j++) {
    int id = number_meta[j].design_key ? des_key_id(number_meta[j].design_key) : -1;
    if (id < 0 || copy->line[id] == -1) continue; /* a --set on the command line wins */
    for (size_t i = 0; i < r->n_meta; i++) {
      if (strcmp(r->meta[i].key, number_meta[j].meta) != 0) continue;
      applied[n++] = i;
      rc = ab_design_set(ctx, copy, number_meta[j].design_key, r->meta[i].value);
      break; /* the first of a repeated key, as ab_recording_meta */
    }
  }
  if (!rc) rc = ab_design_validate(ctx, copy);
  ab_design_destroy(copy);
  if (rc && rc != AB_ERR_NOMEM) {
    char msg[AB_ERRMSG_LEN];
    snprintf(msg, sizeof msg, "%s", without_set(ab_ctx_errmsg(ctx)));
    long i = meta_named(r, msg, applied, n);
    if (i >= 0 && r->meta[i].line)
      return ab_fail(ctx, rc, "%s:%zu: metadata '%s: %s' does not fit the design: %s", r->source,
                     r->meta[i].line, r->meta[i].key, r->meta[i].value, msg);
    if (i >= 0)
      return ab_fail(ctx, rc, "%s: metadata '%s: %s' does not fit the design: %s", r->source,
                     r->meta[i].key, r->meta[i].value, msg);
  }
  return rc;
}

/* ---- construction ------------------------------------------------------------- */

void ab_recording_destroy(ab_recording *r) {
  if (!r) return;
  free(r->t);
  free(r->rotor);
  for (int b = 0; b < AB_MAX_BALLS; b++) free(r->ball[b]), free(r->psi[b]), free(r->ball_speed[b]);
  for (int c = 0; c < REC_N_OPT; c++) free(r->opt[c]);
  for (size_t i = 0; i < r->n_meta; i++) free(r->meta[i].key), free(r->meta[i].value);
  free(r->meta);
  free(r->source);
  free(r);
}

static double *dup_d(const double *a, size_t n) {
  double *p = rec_alloc(n);
  if (p) memcpy(p, a, n * sizeof *p);
  return p;
}

/* Shared checks of the metadata in an ab_frames: NULL, empty key, and
 * characters that would break the "# key: value" line. NULL or why. */
static const char *meta_problem(const ab_frames *f, size_t i, char *why, size_t n) {
  const char *k = f->meta_keys[i], *v = f->meta_values[i];
  if (!k || !v) return "NULL key or value";
  if (!*k || strpbrk(k, ":\r\n")) return "key empty or containing ':' or a line break";
  if (strpbrk(v, "\r\n")) return "value containing a line break";
  return rec_meta_value_problem(k, v, why, n);
}

/* The ball angle and speed arrays of frames f (ball 0 included). */
static void frame_balls(const ab_frames *f, const double **angle, const double **speed) {
  angle[0] = f->ball_angle, speed[0] = f->ball_speed;
  for (int b = 1; b < AB_MAX_BALLS; b++) angle[b] = f->more_ball_angle[b], speed[b] = f->more_ball_speed[b];
}

/* Arguments of an ab_frames: NULL pointers, ball count, metadata. */
int rec_frames_check(ab_ctx *ctx, const ab_frames *f, const char *source, const char *fn,
                     int meta_code) {
  if (!f || !f->t || !f->rotor_angle || !f->ball_angle ||
      (f->n_meta && (!f->meta_keys || !f->meta_values)))
    return ab_fail(ctx, AB_ERR_ARG, "%s: NULL argument", fn);
  int nb = f->n_balls ? f->n_balls : 1;
  if (nb < 1 || nb > AB_MAX_BALLS)
    return ab_fail(ctx, AB_ERR_ARG, "%s: %s: n_balls %d is not 1..%d", fn, source, f->n_balls,
                   AB_MAX_BALLS);
  for (int b = 1; b < nb; b++)
    if (!f->more_ball_angle[b])
      return ab_fail(ctx, AB_ERR_ARG, "%s: %s: n_balls is %d but ball %d has no angles", fn, source,
                     nb, b);
  for (size_t i = 0; i < f->n_meta; i++) {
    char why[256];
    const char *bad = meta_problem(f, i, why, sizeof why);
    if (bad) return ab_fail(ctx, meta_code, "%s: metadata %zu: %s", source, i, bad);
  }
  if (f->n == 0) return ab_fail(ctx, AB_ERR_RECORDING, "%s: no frames", source);
  return AB_OK;
}

static int copy_frames(ab_recording *r, const ab_frames *f) {
  size_t n = f->n;
  const double *angle[AB_MAX_BALLS], *speed[AB_MAX_BALLS];
  frame_balls(f, angle, speed);
  const double *opt[REC_N_OPT] = {f->rotor_speed, f->x, f->y};
  int bad = !(r->t = dup_d(f->t, n)) || !(r->rotor = dup_d(f->rotor_angle, n));
  for (int b = 0; b < r->n_balls && !bad; b++)
    bad = !(r->ball[b] = dup_d(angle[b], n)) || !(r->psi[b] = rec_alloc(n)) ||
          (speed[b] && !(r->ball_speed[b] = dup_d(speed[b], n)));
  for (int c = 0; c < REC_N_OPT && !bad; c++) bad = opt[c] && !(r->opt[c] = dup_d(opt[c], n));
  for (size_t i = 0; i < f->n_meta && !bad; i++)
    bad = rec_add_meta(r, f->meta_keys[i], strlen(f->meta_keys[i]), f->meta_values[i],
                       strlen(f->meta_values[i]), 0) != AB_OK;
  return bad ? AB_ERR_NOMEM : AB_OK;
}

int ab_recording_from_frames(ab_ctx *ctx, const ab_frames *f, const char *source,
                             ab_recording **out) {
  if (!out) return ab_fail(ctx, AB_ERR_ARG, "ab_recording_from_frames: NULL argument");
  *out = NULL;
  if (!source) source = "frames";
  int rc = rec_frames_check(ctx, f, source, "ab_recording_from_frames", AB_ERR_RECORDING);
  if (rc) return rc;
  ab_recording *r = calloc(1, sizeof *r);
  if (!r) return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", source);
  r->n = f->n;
  r->n_balls = f->n_balls ? f->n_balls : 1;
  if (!(r->source = dup_n(source, strlen(source))) || copy_frames(r, f))
    rc = ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory for %zu frames", source, f->n);
  if (!rc) {
    rec_where w = {source, NULL};
    rc = rec_unwrap(ctx, r, &w);
  }
  if (rc) {
    ab_recording_destroy(r);
    return rc;
  }
  *out = r;
  return AB_OK;
}

/* ---- getters ------------------------------------------------------------------ */

size_t ab_recording_n_frames(const ab_recording *r) { return r ? r->n : 0; }
const double *ab_recording_time(const ab_recording *r) { return r ? r->t : NULL; }
const double *ab_recording_rotor_angle(const ab_recording *r) { return r ? r->rotor : NULL; }
const double *ab_recording_ball_angle(const ab_recording *r) { return r ? r->ball[0] : NULL; }
const double *ab_recording_psi(const ab_recording *r) { return r ? r->psi[0] : NULL; }
int ab_recording_n_balls(const ab_recording *r) { return r ? r->n_balls : 0; }

static int has_ball(const ab_recording *r, int ball) { return r && ball >= 0 && ball < r->n_balls; }

const double *ab_recording_ball_angle_of(const ab_recording *r, int ball) {
  return has_ball(r, ball) ? r->ball[ball] : NULL;
}
const double *ab_recording_psi_of(const ab_recording *r, int ball) {
  return has_ball(r, ball) ? r->psi[ball] : NULL;
}
const double *ab_recording_ball_speed_of(const ab_recording *r, int ball) {
  return has_ball(r, ball) ? r->ball_speed[ball] : NULL;
}

/* Columns by name; the always-present series and psi_rad/ball<i>_psi_rad
 * answer too. */
const double *ab_recording_column(const ab_recording *r, const char *name) {
  if (!r || !name) return NULL;
  for (int c = 0; c < REC_N_OPT; c++)
    if (strcmp(name, rec_opt_name[c]) == 0) return r->opt[c];
  if (strcmp(name, "t_s") == 0) return r->t;
  if (strcmp(name, "rotor_angle_rad") == 0) return r->rotor;
  if (strcmp(name, "psi_rad") == 0) return r->psi[0];
  char buf[32];
  for (int b = 0; b < r->n_balls; b++) {
    if (strcmp(name, rec_ball_column(b, 0, buf, sizeof buf)) == 0) return r->ball[b];
    if (strcmp(name, rec_ball_column(b, 1, buf, sizeof buf)) == 0) return r->ball_speed[b];
    snprintf(buf, sizeof buf, "ball%d_psi_rad", b);
    if (b > 0 && strcmp(name, buf) == 0) return r->psi[b];
  }
  return NULL;
}

/* First value of KEY (metadata keys may repeat; all are kept in order). */
const char *ab_recording_meta(const ab_recording *r, const char *key) {
  if (!r || !key) return NULL;
  for (size_t i = 0; i < r->n_meta; i++)
    if (strcmp(r->meta[i].key, key) == 0) return r->meta[i].value;
  return NULL;
}

size_t ab_recording_n_meta(const ab_recording *r) { return r ? r->n_meta : 0; }
const char *ab_recording_meta_key(const ab_recording *r, size_t i) {
  return r && i < r->n_meta ? r->meta[i].key : NULL;
}
const char *ab_recording_meta_value(const ab_recording *r, size_t i) {
  return r && i < r->n_meta ? r->meta[i].value : NULL;
}
const char *ab_recording_source(const ab_recording *r) { return r && r->source ? r->source : ""; }
size_t ab_recording_meta_line(const ab_recording *r, size_t i) {
  return r && i < r->n_meta ? r->meta[i].line : 0;
}
