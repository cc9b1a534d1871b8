/* design.c -- the schema table and the design store.
 *
 * Owns ab_keys[] (keys.def expanded once, in key-id order), the text <-> code
 * pairs of the ENUM keys (enums.def), parsing a value's text by its key's
 * type, the range check, and the cross-key checks of ab_design_validate.
 *
 * Invariant: every value held by a design is NAN (not set) or of its key's
 * type and inside [lo, hi]; both setters go through des_check_number(), so the
 * model never sees a value the schema forbids. STR keys keep NAN in value[]
 * and their text in text[] (NULL = not set).
 */
#include "design.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctx.h"

/* ---- the schema -------------------------------------------------------- */

#define REQ AB_KF_REQ
#define OPT AB_KF_OPT
#define PERIODIC AB_KF_PERIODIC
#define KEY(id, name_, type_, def_, lo_, hi_, flags_, doc_) \
  {.name = name_,                                           \
   .type = AB_T_##type_,                                    \
   .def = def_,                                             \
   .lo = lo_,                                               \
   .hi = hi_,                                               \
   .flags = flags_,                                         \
   .doc = doc_},
/* Per-ball keys default to NAN: "take ball.*" (design.h). */
#define BALL_FIELD(K, FIELD, suffix, type_, lo_, hi_, doc_) \
  {.name = "balls." #K "." suffix,                          \
   .type = type_,                                           \
   .def = NAN,                                              \
   .lo = lo_,                                               \
   .hi = hi_,                                               \
   .flags = AB_KF_OPT,                                      \
   .doc = doc_},
#define BALL_ROW(F, K) AB_BALL_KEY_FIELDS(F, K)
#define BALL_KEYS AB_FOR_EACH_BALL(BALL_FIELD, BALL_ROW)
const ab_key_info ab_keys[] = {
#include "keys.def"
};
#undef BALL_KEYS
#undef BALL_ROW
#undef BALL_FIELD
#undef KEY
#undef OPT
#undef PERIODIC
#undef REQ
_Static_assert(sizeof ab_keys / sizeof ab_keys[0] == AB_N_KEYS,
               "keys.def expanded twice differently");

typedef struct enum_val {
  int key, code;
  const char *text;
} enum_val;

static const enum_val enum_vals[] = {
#define ENUMVAL(key, code, text) {AB_KEY_##key, code, text},
#include "enums.def"
#undef ENUMVAL
};
#define N_ENUM_VALS ((int)(sizeof enum_vals / sizeof enum_vals[0]))

int des_key_id(const char *name) {
  if (!name) return -1;
  for (int i = 0; i < AB_N_KEYS; i++)
    if (strcmp(ab_keys[i].name, name) == 0) return i;
  return -1;
}

const char *des_enum_text(int key, int code) {
  for (int i = 0; i < N_ENUM_VALS; i++)
    if (enum_vals[i].key == key && enum_vals[i].code == code) return enum_vals[i].text;
  return NULL;
}

int des_enum_code(int key, const char *text) {
  if (!text) return -1;
  for (int i = 0; i < N_ENUM_VALS; i++)
    if (enum_vals[i].key == key && strcmp(enum_vals[i].text, text) == 0) return enum_vals[i].code;
  return -1;
}

/* "a, b, c": the texts of an ENUM key, for messages. */
static void enum_list(int key, char *buf, size_t n) {
  size_t used = 0;
  buf[0] = '\0';
  for (int i = 0; i < N_ENUM_VALS && used < n; i++) {
    if (enum_vals[i].key != key) continue;
    int w = snprintf(buf + used, n - used, "%s%s", used ? ", " : "", enum_vals[i].text);
    if (w < 0) break;
    used += (size_t)w;
  }
}

/* ---- suggestions for unknown keys ------------------------------------- */

/* Levenshtein distance; names longer than the row buffer count as far. */
static size_t edit_distance(const char *a, const char *b) {
  enum { MAXLEN = 127 };
  size_t la = strlen(a), lb = strlen(b);
  if (la > MAXLEN || lb > MAXLEN) return (size_t)-1;
  size_t row[MAXLEN + 1];
  for (size_t j = 0; j <= lb; j++) row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t up = row[j];
      size_t best = diag + (a[i - 1] != b[j - 1]);
      if (up + 1 < best) best = up + 1;
      if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[lb];
}

int des_suggest(const char *name) {
  if (!name || !*name) return -1;
  size_t len = strlen(name);
  /* a unit suffix left out ("fluid.viscosity") is the commonest slip */
  int prefix_hit = -1, n_prefix = 0;
  for (int i = 0; i < AB_N_KEYS; i++) {
    if (strncmp(ab_keys[i].name, name, len) == 0 && ab_keys[i].name[len] == '_') {
      prefix_hit = i;
      n_prefix++;
    }
  }
  if (n_prefix == 1) return prefix_hit;
  int best = -1;
  size_t best_d = (size_t)-1;
  for (int i = 0; i < AB_N_KEYS; i++) {
    size_t dist = edit_distance(name, ab_keys[i].name);
    if (dist < best_d) {
      best_d = dist;
      best = i;
    }
  }
  size_t limit = len / 4 > 2 ? len / 4 : 2;
  return best_d <= limit ? best : -1;
}

int des_fail_unknown(ab_ctx *ctx, const char *where, const char *name) {
  /* balls.9.mass_g is closest to balls.0.mass_g, but the slip is the index */
  char *end;
  if (strncmp(name, "balls.", 6) == 0 && isdigit((unsigned char)name[6]) &&
      strtol(name + 6, &end, 10) >= AB_MAX_BALLS && *end == '.')
    return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': balls are numbered 0 .. %d", where, name,
                   AB_MAX_BALLS - 1);
  int s = des_suggest(name);
  if (s >= 0)
    return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': not a design key (did you mean '%s'?)", where,
                   name, ab_keys[s].name);
  return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': not a design key (see docs/design-keys.md)",
                 where, name);
}

/* ---- parsing and checking one value ------------------------------------ */

static char *dup_text(const char *s) {
  size_t n = strlen(s) + 1;
  char *p = malloc(n);
  if (p) memcpy(p, s, n);
  return p;
}

/* A real number, the whole text (surrounding blanks allowed). Also YAML's
 * .inf spellings. NaN is refused: NAN means "not set" in the store. strtod
 * honours LC_NUMERIC; the library never changes the locale. */
static int parse_real(const char *text, double *v) {
  while (isspace((unsigned char)*text)) text++;
  const char *s = text;
  int neg = 0;
  if (*s == '+' || *s == '-') neg = *s++ == '-';
  if (strcmp(s, ".inf") == 0 || strcmp(s, ".Inf") == 0 || strcmp(s, ".INF") == 0) {
    *v = neg ? -INFINITY : INFINITY;
    return 1;
  }
  /* Decimal only: strtod would also take hex floats (0x1.8p1) and words
   * (infinity, nan), which in a design file are typos, not numbers. */
  if (strpbrk(s, "xXiInN")) return 0;
  char *end;
  double x = strtod(text, &end);
  if (end == text) return 0;
  while (isspace((unsigned char)*end)) end++;
  if (*end || isnan(x)) return 0;
  *v = x;
  return 1;
}

static int ieq(const char *a, const char *b) {
  for (; *a && *b; a++, b++)
    if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) return 0;
  return *a == *b;
}

static int parse_bool(const char *text, double *v) {
  static const char *const yes[] = {"true", "yes", "on", "1"};
  static const char *const no[] = {"false", "no", "off", "0"};
  for (int i = 0; i < 4; i++) {
    if (ieq(text, yes[i])) return *v = 1, 1;
    if (ieq(text, no[i])) return *v = 0, 1;
  }
  return 0;
}

/* Is v allowed for key id? NAN only for OPT keys (back to "derive it"). */
int des_check_number(ab_ctx *ctx, int id, double v, const char *where) {
  const ab_key_info *k = &ab_keys[id];
  if (isnan(v)) {
    if (k->flags & AB_KF_OPT) return AB_OK;
    return ab_fail(ctx, AB_ERR_ARG, "%s: key '%s': needs a value", where, k->name);
  }
  switch (k->type) {
    case AB_T_STR:
      return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': is text, not a number", where, k->name);
    case AB_T_BOOL:
      if (v != 0 && v != 1)
        return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': %.15g is not a boolean (0 or 1)", where,
                       k->name, v);
      return AB_OK;
    case AB_T_ENUM:
      if (v != floor(v) || !des_enum_text(id, (int)v)) {
        char list[256];
        enum_list(id, list, sizeof list);
        return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': %.15g is not a code of: %s", where,
                       k->name, v, list);
      }
      return AB_OK;
    case AB_T_INT:
      if (isfinite(v) && v != floor(v))
        return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': %.15g is not an integer", where, k->name,
                       v);
      break;
    default:
      break;
  }
  if (!(v >= k->lo && v <= k->hi))
    return ab_fail(ctx, AB_ERR_UNPHYSICAL,
                   "%s: key '%s': value %.15g is outside the physical range %g .. %g", where,
                   k->name, v, k->lo, k->hi);
  return AB_OK;
}

int des_set_text(ab_ctx *ctx, ab_design *d, int id, const char *text, const char *where, int line) {
  if (!d || !text || !where || id < 0 || id >= AB_N_KEYS)
    return ab_fail(ctx, AB_ERR_ARG, "des_set_text: bad argument");
  const ab_key_info *k = &ab_keys[id];
  double v = NAN;
  switch (k->type) {
    case AB_T_STR: {
      char *s = dup_text(text);
      if (!s) return ab_fail(ctx, AB_ERR_NOMEM, "%s: key '%s': out of memory", where, k->name);
      if (id == AB_KEY_DRAG_TABLE) { /* the design holds the table its text names */
        char *path = des_resolve_path(d, s);
        int rc = path ? des_drag_table_read(ctx, d, path, where)
                      : ab_fail(ctx, AB_ERR_NOMEM, "%s: key '%s': out of memory", where, k->name);
        free(path);
        if (rc) return free(s), rc;
      }
      free(d->text[id]);
      d->text[id] = s;
      d->line[id] = line;
      return AB_OK;
    }
    case AB_T_NUM:
    case AB_T_INT:
      if (!parse_real(text, &v))
        return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': '%s' is not a%s number", where, k->name,
                       text, k->type == AB_T_INT ? "n integral" : "");
      break;
    case AB_T_BOOL:
      if (!parse_bool(text, &v))
        return ab_fail(ctx, AB_ERR_SCHEMA,
                       "%s: key '%s': '%s' is not a boolean (true/false, yes/no, on/off, 1/0)",
                       where, k->name, text);
      break;
    case AB_T_ENUM: {
      int code = des_enum_code(id, text);
      if (code < 0) {
        char list[256];
        enum_list(id, list, sizeof list);
        return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': '%s' is not one of: %s", where, k->name,
                       text, list);
      }
      v = code;
      break;
    }
  }
  int rc = des_check_number(ctx, id, v, where);
  if (rc) return rc;
  d->value[id] = v;
  d->line[id] = line;
  return AB_OK;
}

/* ---- the public store -------------------------------------------------- */

int ab_design_create(ab_ctx *ctx, ab_design **out) {
  if (!out) return ab_fail(ctx, AB_ERR_ARG, "ab_design_create: out is NULL");
  *out = NULL;
  ab_design *d = calloc(1, sizeof *d);
  if (!d) return ab_fail(ctx, AB_ERR_NOMEM, "ab_design_create: out of memory");
  for (int i = 0; i < AB_N_KEYS; i++)
    d->value[i] = ab_keys[i].type == AB_T_STR ? NAN : ab_keys[i].def;
  *out = d;
  return AB_OK;
}

int ab_design_copy(ab_ctx *ctx, const ab_design *src, ab_design **out) {
  if (!src || !out) return ab_fail(ctx, AB_ERR_ARG, "ab_design_copy: NULL argument");
  *out = NULL;
  ab_design *d = calloc(1, sizeof *d);
  if (!d) return ab_fail(ctx, AB_ERR_NOMEM, "ab_design_copy: out of memory");
  memcpy(d->value, src->value, sizeof d->value);
  memcpy(d->line, src->line, sizeof d->line);
  int ok = 1;
  for (int i = 0; i < AB_N_KEYS; i++)
    if (src->text[i] && !(d->text[i] = dup_text(src->text[i]))) ok = 0;
  if (src->path && !(d->path = dup_text(src->path))) ok = 0;
  for (int i = 0; i < src->n_warning; i++) des_warn(d, "%s", src->warning[i]);
  if (des_profile_copy(&d->profile, &src->profile) != 0) ok = 0;
  if (des_drag_table_copy(src, d) != AB_OK) ok = 0;
  if (!ok) {
    ab_design_destroy(d);
    return ab_fail(ctx, AB_ERR_NOMEM, "ab_design_copy: out of memory");
  }
  *out = d;
  return AB_OK;
}

void ab_design_destroy(ab_design *d) {
  if (!d) return;
  for (int i = 0; i < AB_N_KEYS; i++) free(d->text[i]);
  free(d->path);
  des_clear_warnings(d);
  des_profile_free(&d->profile);
  des_drag_table_free(d);
  free(d);
}

char *des_resolve_path(const ab_design *d, const char *rel) {
  if (!rel) return NULL;
  const char *path = d ? d->path : NULL;
  const char *slash = path ? strrchr(path, '/') : NULL;
  if (rel[0] == '/' || !slash) return dup_text(rel);
  size_t dir = (size_t)(slash - path) + 1; /* keeps the '/' */
  size_t n = strlen(rel) + 1;
  char *p = malloc(dir + n);
  if (!p) return NULL;
  memcpy(p, path, dir);
  memcpy(p + dir, rel, n);
  return p;
}

int ab_design_set(ab_ctx *ctx, ab_design *d, const char *key, const char *value) {
  if (!d || !key || !value) return ab_fail(ctx, AB_ERR_ARG, "ab_design_set: NULL argument");
  char where[512];
  snprintf(where, sizeof where, "--set %s=%s", key, value);
  int id = des_key_id(key);
  if (id < 0) return des_fail_unknown(ctx, where, key);
  return des_set_text(ctx, d, id, value, where, -1);
}

/* Copy of s[0..n) without surrounding blanks; NULL when out of memory. */
static char *trimmed(const char *s, size_t n) {
  while (n && isspace((unsigned char)*s)) s++, n--;
  while (n && isspace((unsigned char)s[n - 1])) n--;
  char *p = malloc(n + 1);
  if (p) {
    memcpy(p, s, n);
    p[n] = '\0';
  }
  return p;
}

int ab_design_set_assignment(ab_ctx *ctx, ab_design *d, const char *assignment) {
  if (!d || !assignment) return ab_fail(ctx, AB_ERR_ARG, "ab_design_set_assignment: NULL argument");
  const char *eq = strchr(assignment, '=');
  if (!eq) return ab_fail(ctx, AB_ERR_ARG, "--set %s: expected KEY=VALUE", assignment);
  char *key = trimmed(assignment, (size_t)(eq - assignment));
  char *value = trimmed(eq + 1, strlen(eq + 1));
  int rc;
  if (!key || !value)
    rc = ab_fail(ctx, AB_ERR_NOMEM, "--set %s: out of memory", assignment);
  else if (!*key)
    rc = ab_fail(ctx, AB_ERR_ARG, "--set %s: expected KEY=VALUE, the key is empty", assignment);
  else
    rc = ab_design_set(ctx, d, key, value);
  free(key);
  free(value);
  return rc;
}

int ab_design_set_number(ab_ctx *ctx, ab_design *d, const char *key, double value) {
  if (!d || !key) return ab_fail(ctx, AB_ERR_ARG, "ab_design_set_number: NULL argument");
  char where[512];
  snprintf(where, sizeof where, "--set %s=%.17g", key, value);
  int id = des_key_id(key);
  if (id < 0) return des_fail_unknown(ctx, where, key);
  int rc = des_check_number(ctx, id, value, where);
  if (rc) return rc;
  d->value[id] = value;
  d->line[id] = -1;
  return AB_OK;
}

int ab_design_get_number(ab_ctx *ctx, const ab_design *d, const char *key, double *value) {
  if (!d || !key || !value) return ab_fail(ctx, AB_ERR_ARG, "ab_design_get_number: NULL argument");
  int id = des_key_id(key);
  if (id < 0) return des_fail_unknown(ctx, "ab_design_get_number", key);
  if (ab_keys[id].type == AB_T_STR)
    return ab_fail(ctx, AB_ERR_ARG, "ab_design_get_number: key '%s': is text, not a number", key);
  *value = d->value[id];
  return AB_OK;
}

const char *ab_design_path(const ab_design *d) { return d && d->path ? d->path : ""; }

/* ---- validation --------------------------------------------------------- */

static int is_set(const ab_design *d, int id) {
  return ab_keys[id].type == AB_T_STR ? d->text[id] != NULL : !isnan(d->value[id]);
}

/* "FILE:LINE" (or "design" for a design that never had a file). */
static void at_line(const ab_design *d, int line, char *buf, size_t n) {
  if (d->path)
    snprintf(buf, n, "%s:%d", d->path, line > 0 ? line : 1);
  else
    snprintf(buf, n, "design");
}

/* Where key id got its value: its file line, its --set, or (default) the
 * file's first line. */
static void where_key(const ab_design *d, int id, char *buf, size_t n) {
  if (d->line[id] < 0) {
    if (ab_keys[id].type == AB_T_STR)
      snprintf(buf, n, "--set %s=%s", ab_keys[id].name, d->text[id] ? d->text[id] : "");
    else if (ab_keys[id].type == AB_T_ENUM && des_enum_text(id, (int)d->value[id]))
      snprintf(buf, n, "--set %s=%s", ab_keys[id].name, des_enum_text(id, (int)d->value[id]));
    else
      snprintf(buf, n, "--set %s=%.15g", ab_keys[id].name, d->value[id]);
  } else {
    at_line(d, d->line[id], buf, n);
  }
}

void des_where_key(const ab_design *d, int id, char *buf, size_t n) { where_key(d, id, buf, n); }

static int missing(ab_ctx *ctx, const ab_design *d, const int *sect_line, int id,
                   const char *also) {
  char at[512];
  at_line(d, sect_line ? sect_line[id] : 1, at, sizeof at);
  return ab_fail(ctx, AB_ERR_SCHEMA, "%s: missing required key '%s'%s", at, ab_keys[id].name, also);
}

/* The fluid must be lighter than every ball, or the ball is pushed inward
 * and cannot balance (m_e = (rho_b - rho_fl) V <= 0). A ball whose mass and
 * diameter are both given has density m_b / V, checked separately. */
static int check_buoyancy(ab_ctx *ctx, const ab_design *d) {
  char w[512];
  double rho_fl = d->value[AB_KEY_FLUID_DENSITY], rho_b = d->value[AB_KEY_BALL_DENSITY];
  where_key(d, AB_KEY_FLUID_DENSITY, w, sizeof w);
  if (!(rho_fl < rho_b))
    return ab_fail(ctx, AB_ERR_UNPHYSICAL,
                   "%s: key 'fluid.density_kg_m3': fluid density %.15g kg/m^3 is not below the "
                   "ball density %.15g kg/m^3 (ball.density_kg_m3); the ball would not balance",
                   w, rho_fl, rho_b);
  int count = (int)d->value[AB_KEY_BALL_COUNT];
  for (int k = 0; k < count && k < AB_MAX_BALLS; k++) {
    double m_g = des_ball_field(d, k, 0, AB_KEY_BALL_MASS);
    double d_mm = des_ball_field(d, k, 1, AB_KEY_BALL_DIAMETER);
    if (isnan(m_g) || isnan(d_mm)) continue; /* diameter derived from rho_b: checked above */
    double vol = des_sphere_m3(d_mm);
    double rho_k = m_g * 1e-3 / vol;
    if (!(rho_fl < rho_k))
      return ab_fail(ctx, AB_ERR_UNPHYSICAL,
                     "%s: key 'fluid.density_kg_m3': fluid density %.15g kg/m^3 is not below the "
                     "density %.6g kg/m^3 of ball %d (its mass_g over the volume of its "
                     "diameter_mm, balls.%d.* or ball.*)",
                     w, rho_fl, rho_k, k, k);
  }
  return AB_OK;
}

static int check_bounds(ab_ctx *ctx, const ab_design *d, int lo, int hi, const char *what) {
  if (d->value[lo] <= d->value[hi]) return AB_OK;
  char w[512];
  where_key(d, lo, w, sizeof w);
  return ab_fail(ctx, AB_ERR_SCHEMA,
                 "%s: key '%s': %s lower bound %.15g is above the upper bound %.15g (%s)", w,
                 ab_keys[lo].name, what, d->value[lo], d->value[hi], ab_keys[hi].name);
}

int des_validate(ab_ctx *ctx, const ab_design *d, const int *sect_line) {
  if (!d) return ab_fail(ctx, AB_ERR_ARG, "ab_design_validate: design is NULL");
  char w[512];
  for (int i = 0; i < AB_N_KEYS; i++)
    if ((ab_keys[i].flags & AB_KF_REQ) && !is_set(d, i)) return missing(ctx, d, sect_line, i, "");
  /* the ramp needs its acceleration; a measured profile replaces both */
  if (!is_set(d, AB_KEY_DRIVE_ACCEL) && !is_set(d, AB_KEY_DRIVE_PROFILE))
    return missing(ctx, d, sect_line, AB_KEY_DRIVE_ACCEL, " (or 'drive.profile')");
  /* k comes from one of the two; neither means no spring at all */
  if (!is_set(d, AB_KEY_ROTOR_NATFREQ) && !is_set(d, AB_KEY_ROTOR_STIFFNESS))
    return missing(ctx, d, sect_line, AB_KEY_ROTOR_NATFREQ, " (or 'rotor.stiffness_n_m')");
  int rc = check_buoyancy(ctx, d);
  if (rc) return rc;

  if ((int)d->value[AB_KEY_DRAG_LAW] == AB_DRAG_TABLE && !is_set(d, AB_KEY_DRAG_TABLE)) {
    where_key(d, AB_KEY_DRAG_LAW, w, sizeof w);
    return ab_fail(ctx, AB_ERR_SCHEMA,
                   "%s: key 'drag.law': the table law needs drag.table (a CSV file)", w);
  }

  int count = (int)d->value[AB_KEY_BALL_COUNT], races = (int)d->value[AB_KEY_BALL_RACES];
  if (races > count) {
    where_key(d, AB_KEY_BALL_RACES, w, sizeof w);
    return ab_fail(
        ctx, AB_ERR_SCHEMA,
        "%s: key 'ball.races': %d races for %d balls (ball.count); a race would stay empty", w,
        races, count);
  }
  for (int k = 0; k < count; k++) {
    int id = AB_KEY_BALL_FIELD(k, 4);
    if (is_set(d, id) && d->value[id] >= races) {
      where_key(d, id, w, sizeof w);
      return ab_fail(
          ctx, AB_ERR_SCHEMA,
          "%s: key '%s': race %.0f does not exist (ball.races is %d, races count from 0)", w,
          ab_keys[id].name, d->value[id], races);
    }
  }

  if (is_set(d, AB_KEY_FLUID_T_MIN) != is_set(d, AB_KEY_FLUID_T_MAX)) {
    int given = is_set(d, AB_KEY_FLUID_T_MIN) ? AB_KEY_FLUID_T_MIN : AB_KEY_FLUID_T_MAX;
    where_key(d, given, w, sizeof w);
    return ab_fail(ctx, AB_ERR_SCHEMA, "%s: key '%s': a temperature range needs both "
                   "fluid.temperature_min_c and fluid.temperature_max_c", w, ab_keys[given].name);
  }
  if (is_set(d, AB_KEY_FLUID_T_MIN)) {
    rc = check_bounds(ctx, d, AB_KEY_FLUID_T_MIN, AB_KEY_FLUID_T_MAX, "temperature");
    if (rc) return rc;
  }
  rc = check_bounds(ctx, d, AB_KEY_SEARCH_RHO_MIN, AB_KEY_SEARCH_RHO_MAX, "density");
  if (!rc) rc = check_bounds(ctx, d, AB_KEY_SEARCH_NU_MIN, AB_KEY_SEARCH_NU_MAX, "viscosity");
  if (rc) return rc;
  if (!(d->value[AB_KEY_SEARCH_RHO_MAX] < d->value[AB_KEY_BALL_DENSITY])) {
    where_key(d, AB_KEY_SEARCH_RHO_MAX, w, sizeof w);
    return ab_fail(ctx, AB_ERR_UNPHYSICAL,
                   "%s: key 'search.density_max_kg_m3': %.15g kg/m^3 is not below the ball density "
                   "%.15g kg/m^3 (ball.density_kg_m3)",
                   w, d->value[AB_KEY_SEARCH_RHO_MAX], d->value[AB_KEY_BALL_DENSITY]);
  }
  return AB_OK;
}

int ab_design_validate(ab_ctx *ctx, const ab_design *d) { return des_validate(ctx, d, NULL); }

/* ---- schema introspection --------------------------------------------- */

int ab_schema_count(void) { return AB_N_KEYS; }

const char *ab_schema_name(int i) { return i >= 0 && i < AB_N_KEYS ? ab_keys[i].name : NULL; }

const char *ab_schema_doc(int i) { return i >= 0 && i < AB_N_KEYS ? ab_keys[i].doc : NULL; }

const char *ab_schema_type(int i) {
  static const char *const names[] = {"number", "integer", "bool", "enum", "string"};
  return i >= 0 && i < AB_N_KEYS ? names[ab_keys[i].type] : NULL;
}

/* The default as it would be written in a design file; NAN defaults say why
 * there is none. */
const char *ab_schema_default(int i, char *buf, size_t n) {
  if (i < 0 || i >= AB_N_KEYS || !buf || n == 0) return NULL;
  const ab_key_info *k = &ab_keys[i];
  if (k->type == AB_T_STR)
    snprintf(buf, n, "(none)");
  else if (isnan(k->def))
    snprintf(buf, n, "%s",
             k->flags & AB_KF_REQ   ? "(required)"
             : k->flags & AB_KF_OPT ? "(derived)"
                                    : "(none)");
  else if (k->type == AB_T_BOOL)
    snprintf(buf, n, "%s", k->def != 0 ? "true" : "false");
  else if (k->type == AB_T_ENUM)
    snprintf(buf, n, "%s", des_enum_text(i, (int)k->def));
  else if (isinf(k->def))
    snprintf(buf, n, "%s", k->def > 0 ? ".inf" : "-.inf");
  else
    snprintf(buf, n, "%.15g", k->def);
  return buf;
}
