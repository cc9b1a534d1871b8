/* design_yaml.c -- reads a YAML design file into the design store.
 *
 * libyaml's event API walked by recursive descent. Nested mappings flatten
 * to dotted keys (fluid: {density_kg_m3: 760} -> fluid.density_kg_m3), the
 * list under `balls:` to balls.0.*, balls.1.*, ... Every value goes through
 * des_set_text with "FILE:LINE" so each message names where it is, and each
 * key keeps the line of its value in d->line[] (> 0 means "from this file",
 * which is also how a key given twice is caught). The caller gets the design
 * only after the whole file has been read and validated.
 */
#include "io/design_yaml.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "core/ctx.h"
#include "core/design.h"

#define NAME_LEN 256    /* longest dotted key accepted (schema names are < 64) */
#define MAX_SECTIONS 64 /* distinct sections in one file; the schema has ~25 */

typedef struct reader {
  ab_ctx *ctx;
  yaml_parser_t parser;
  const char *path;
  ab_design *d;
  int sect_line[AB_N_KEYS];          /* line of the section holding each key, 0 = none */
  char last_key[NAME_LEN];           /* last key read, to place syntax errors */
  char seen[MAX_SECTIONS][NAME_LEN]; /* sections met so far, to catch repeats */
  int n_seen;
} reader;

/* Line (1-based) of byte offset off in f, read again from the start. */
static size_t line_at_offset(FILE *f, size_t off) {
  size_t line = 1;
  if (fseek(f, 0, SEEK_SET) != 0) return line;
  for (size_t i = 0; i < off; i++) {
    int c = getc(f);
    if (c == EOF) break;
    line += c == '\n';
  }
  return line;
}

/* libyaml failed: its problem text and line (1-based), and the last key. */
static int syntax_error(reader *r, FILE *f) {
  const yaml_parser_t *p = &r->parser;
  if (p->error == YAML_MEMORY_ERROR)
    return ab_fail(r->ctx, AB_ERR_NOMEM, "%s: out of memory reading the design", r->path);
  if (p->error == YAML_READER_ERROR && ferror(f))
    return ab_fail(r->ctx, AB_ERR_IO, "%s: cannot read the design: %s", r->path, strerror(errno));
  /* libyaml's reader (bad UTF-8, control bytes) sets only a byte offset;
   * its scanner and parser set the mark. */
  size_t line = p->error == YAML_READER_ERROR ? line_at_offset(f, p->problem_offset)
                                              : p->problem_mark.line + 1;
  char ctxt[160] = "", after[NAME_LEN + 32] = "";
  if (p->context)
    snprintf(ctxt, sizeof ctxt, " (%s at line %zu)", p->context, p->context_mark.line + 1);
  if (r->last_key[0]) snprintf(after, sizeof after, "; last key read: '%s'", r->last_key);
  if (p->error == YAML_READER_ERROR) snprintf(ctxt, sizeof ctxt, " (a design file is UTF-8 text)");
  return ab_fail(r->ctx, AB_ERR_PARSE, "%s:%zu: YAML syntax error: %s%s%s", r->path, line,
                 p->problem ? p->problem : "malformed YAML", ctxt, after);
}

static int next_event(reader *r, FILE *f, yaml_event_t *ev) {
  if (!yaml_parser_parse(&r->parser, ev)) return syntax_error(r, f);
  return AB_OK;
}

static int event_line(const yaml_event_t *ev) { return (int)ev->start_mark.line + 1; }

/* Is name a section, i.e. the prefix of some key before a dot? */
static int is_section(const char *name) {
  size_t len = strlen(name);
  for (int i = 0; i < AB_N_KEYS; i++)
    if (strncmp(ab_keys[i].name, name, len) == 0 && ab_keys[i].name[len] == '.') return 1;
  return 0;
}

/* Enter section name at line: refuse a repeat (libyaml does not check
 * duplicate keys), and mark its keys so a missing one is reported here. */
static int enter_section(reader *r, const char *name, int line) {
  for (int i = 0; i < r->n_seen; i++)
    if (strcmp(r->seen[i], name) == 0)
      return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key '%s': section given twice", r->path, line,
                     name);
  if (r->n_seen == MAX_SECTIONS)
    return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key '%s': too many sections", r->path, line,
                   name);
  snprintf(r->seen[r->n_seen++], NAME_LEN, "%s", name);
  size_t len = strlen(name);
  for (int i = 0; i < AB_N_KEYS; i++)
    if (strncmp(ab_keys[i].name, name, len) == 0 && ab_keys[i].name[len] == '.')
      r->sect_line[i] = line; /* inner sections come later and win */
  return AB_OK;
}

static const char *kind_of(int type) {
  switch (type) {
    case AB_T_NUM:
      return "a number";
    case AB_T_INT:
      return "an integer";
    case AB_T_BOOL:
      return "true or false";
    case AB_T_ENUM:
      return "one word of its list";
    default:
      return "text";
  }
}

/* A plain empty, ~ or null scalar: YAML's "no value". */
static int is_null(const yaml_event_t *ev) {
  const char *s = (const char *)ev->data.scalar.value;
  return ev->data.scalar.style == YAML_PLAIN_SCALAR_STYLE &&
         (!*s || !strcmp(s, "~") || !strcmp(s, "null") || !strcmp(s, "Null") || !strcmp(s, "NULL"));
}

static int read_mapping(reader *r, FILE *f, const char *prefix);
static int read_balls(reader *r, FILE *f);

/* A key's scalar value: stored through des_set_text. */
static int read_scalar(reader *r, const char *name, const yaml_event_t *ev, int key_line) {
  int id = des_key_id(name);
  if (id < 0) {
    if (is_section(name))
      return ab_fail(r->ctx, AB_ERR_SCHEMA,
                     "%s:%d: key '%s': is a section; expected a mapping of %s.* keys", r->path,
                     key_line, name, name);
    char where[NAME_LEN + 32];
    snprintf(where, sizeof where, "%s:%d", r->path, key_line);
    return des_fail_unknown(r->ctx, where, name);
  }
  if (r->d->line[id] > 0)
    return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key '%s': given twice (first at line %d)",
                   r->path, key_line, name, r->d->line[id]);
  int line = event_line(ev);
  if (is_null(ev))
    return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key '%s': has no value; expected %s", r->path,
                   line, name, kind_of(ab_keys[id].type));
  /* Quoting is only how the text is written: "2.90" is read by the key's
   * type like 2.90. An explicit string tag says it is text, which a
   * number, integer or boolean key cannot take. */
  const char *tag = (const char *)ev->data.scalar.tag;
  if (tag && strcmp(tag, YAML_STR_TAG) == 0 && ab_keys[id].type != AB_T_STR &&
      ab_keys[id].type != AB_T_ENUM)
    return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key '%s': tagged !!str, but expected %s", r->path,
                   line, name, kind_of(ab_keys[id].type));
  char where[NAME_LEN + 32];
  snprintf(where, sizeof where, "%s:%d", r->path, line);
  return des_set_text(r->ctx, r->d, id, (const char *)ev->data.scalar.value, where, line);
}

/* The value of key name, whose event ev the caller has read (and deletes). */
static int read_value(reader *r, FILE *f, const char *name, const yaml_event_t *ev, int key_line) {
  int id = des_key_id(name);
  const char *found = NULL;
  switch (ev->type) {
    case YAML_SCALAR_EVENT:
      return read_scalar(r, name, ev, key_line);
    case YAML_MAPPING_START_EVENT:
      if (is_section(name)) {
        int rc = enter_section(r, name, key_line);
        return rc ? rc : read_mapping(r, f, name);
      }
      found = "a mapping";
      break;
    case YAML_SEQUENCE_START_EVENT:
      if (strcmp(name, "balls") == 0) {
        int rc = enter_section(r, name, key_line);
        return rc ? rc : read_balls(r, f);
      }
      found = "a list";
      break;
    case YAML_ALIAS_EVENT:
      return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key '%s': aliases (*name) are not supported",
                     r->path, event_line(ev), name);
    default:
      return ab_fail(r->ctx, AB_ERR_PARSE, "%s:%d: key '%s': unexpected YAML event", r->path,
                     event_line(ev), name);
  }
  /* a mapping or list where the schema has none */
  if (id >= 0)
    return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key '%s': expected %s, found %s", r->path,
                   key_line, name, kind_of(ab_keys[id].type), found);
  if (is_section(name))
    return ab_fail(r->ctx, AB_ERR_SCHEMA,
                   "%s:%d: key '%s': is a section; expected a mapping of %s.* keys, found %s",
                   r->path, key_line, name, name, found);
  char where[NAME_LEN + 32];
  snprintf(where, sizeof where, "%s:%d", r->path, key_line);
  return des_fail_unknown(r->ctx, where, name);
}

/* Key/value pairs up to MAPPING_END; MAPPING_START has been consumed. */
static int read_mapping(reader *r, FILE *f, const char *prefix) {
  for (;;) {
    yaml_event_t ev;
    int rc = next_event(r, f, &ev);
    if (rc) return rc;
    if (ev.type == YAML_MAPPING_END_EVENT) {
      yaml_event_delete(&ev);
      return AB_OK;
    }
    int key_line = event_line(&ev);
    if (ev.type != YAML_SCALAR_EVENT) {
      yaml_event_delete(&ev);
      return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key '%s': keys inside it must be plain names",
                     r->path, key_line, *prefix ? prefix : "(top level)");
    }
    char name[NAME_LEN];
    int n = snprintf(name, sizeof name, "%s%s%s", prefix, *prefix ? "." : "",
                     (const char *)ev.data.scalar.value);
    yaml_event_delete(&ev);
    if (n < 0 || (size_t)n >= sizeof name)
      return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key '%.64s...': name too long", r->path,
                     key_line, name);
    memcpy(r->last_key, name, (size_t)n + 1);
    rc = next_event(r, f, &ev);
    if (rc) return rc;
    rc = read_value(r, f, name, &ev, key_line);
    yaml_event_delete(&ev);
    if (rc) return rc;
  }
}

/* The list under balls: one mapping of balls.K.* keys per ball, in order. */
static int read_balls(reader *r, FILE *f) {
  for (int k = 0;; k++) {
    yaml_event_t ev;
    int rc = next_event(r, f, &ev);
    if (rc) return rc;
    int line = event_line(&ev);
    yaml_event_type_t type = ev.type;
    yaml_event_delete(&ev);
    if (type == YAML_SEQUENCE_END_EVENT) return AB_OK;
    if (k >= AB_MAX_BALLS)
      return ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: key 'balls': more than %d balls", r->path, line,
                     AB_MAX_BALLS);
    if (type != YAML_MAPPING_START_EVENT)
      return ab_fail(r->ctx, AB_ERR_SCHEMA,
                     "%s:%d: key 'balls.%d': each entry of balls must be a mapping (mass_g: ...)",
                     r->path, line, k);
    char prefix[32];
    snprintf(prefix, sizeof prefix, "balls.%d", k);
    rc = enter_section(r, prefix, line);
    if (!rc) rc = read_mapping(r, f, prefix);
    if (rc) return rc;
  }
}

/* Expect an event of this type next; what names it for the message. */
static int expect(reader *r, FILE *f, yaml_event_type_t type, const char *what) {
  yaml_event_t ev;
  int rc = next_event(r, f, &ev);
  if (rc) return rc;
  int line = event_line(&ev);
  yaml_event_type_t got = ev.type;
  yaml_event_delete(&ev);
  if (got != type) return ab_fail(r->ctx, AB_ERR_PARSE, "%s:%d: %s", r->path, line, what);
  return AB_OK;
}

/* One document holding one mapping (or nothing: then validation reports the
 * first missing key). */
static int read_stream(reader *r, FILE *f) {
  int rc = expect(r, f, YAML_STREAM_START_EVENT, "not a YAML stream");
  if (rc) return rc;
  yaml_event_t ev;
  if ((rc = next_event(r, f, &ev))) return rc;
  yaml_event_type_t type = ev.type;
  yaml_event_delete(&ev);
  if (type == YAML_STREAM_END_EVENT) return AB_OK; /* empty file */
  if ((rc = next_event(r, f, &ev))) return rc;
  int line = event_line(&ev);
  type = ev.type;
  int empty = type == YAML_SCALAR_EVENT && is_null(&ev);
  yaml_event_delete(&ev);
  if (type == YAML_MAPPING_START_EVENT)
    rc = read_mapping(r, f, "");
  else if (!empty)
    rc = ab_fail(r->ctx, AB_ERR_SCHEMA, "%s:%d: a design must be a mapping of keys (rotor: ...)",
                 r->path, line);
  if (rc) return rc;
  rc = expect(r, f, YAML_DOCUMENT_END_EVENT, "a design file holds exactly one YAML document");
  if (!rc)
    rc = expect(r, f, YAML_STREAM_END_EVENT, "a design file holds exactly one YAML document");
  return rc;
}

static char *dup_text(const char *s) {
  size_t n = strlen(s) + 1;
  char *p = malloc(n);
  if (p) memcpy(p, s, n);
  return p;
}

int ab_design_load(ab_ctx *ctx, const char *path, ab_design **out) {
  if (!path || !out) return ab_fail(ctx, AB_ERR_ARG, "ab_design_load: NULL argument");
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f) return ab_fail(ctx, AB_ERR_IO, "%s: cannot open the design: %s", path, strerror(errno));
  /* the reader holds ~17 kB of names; keep it off the stack */
  reader *r = calloc(1, sizeof *r);
  ab_design *d = NULL;
  int rc = r ? ab_design_create(ctx, &d) : ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  if (!rc && !yaml_parser_initialize(&r->parser)) {
    free(r);
    r = NULL;
    rc = ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  }
  /* the path first: drag.table is read, relative to it, as it is set */
  if (!rc && !(d->path = dup_text(path))) rc = ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  if (!rc) {
    r->ctx = ctx;
    r->path = path;
    r->d = d;
    yaml_parser_set_input_file(&r->parser, f);
    rc = read_stream(r, f);
    yaml_parser_delete(&r->parser);
  }
  fclose(f);
  if (!rc) rc = des_validate(ctx, d, r->sect_line);
  if (!rc) rc = ab_design_review(ctx, d);
  free(r);
  if (rc) {
    ab_design_destroy(d);
    return rc;
  }
  *out = d;
  return AB_OK;
}
