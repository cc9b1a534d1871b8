/* json.c -- streaming JSON writer (see json.h). */
#include "json.h"

#include <math.h>
#include <stdio.h>

void json_init(json_writer *w, ab_buf *out, int pretty) {
  w->out = out;
  w->depth = 0;
  w->count[0] = 0;
  w->pretty = pretty;
}

static void indent(json_writer *w) {
  if (!w->pretty) return;
  ab_buf_append(w->out, "\n", 1);
  for (int i = 0; i < w->depth; i++) ab_buf_append(w->out, "  ", 2);
}

static void quoted(json_writer *w, const char *s) {
  ab_buf_append(w->out, "\"", 1);
  for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
    if (*c == '"' || *c == '\\') ab_buf_printf(w->out, "\\%c", *c);
    else if (*c < 0x20) ab_buf_printf(w->out, "\\u%04x", *c);
    else ab_buf_append(w->out, (const char *)c, 1);
  }
  ab_buf_append(w->out, "\"", 1);
}

/* Comma, newline and "key": before every value. */
static void item(json_writer *w, const char *key) {
  if (w->depth > 0) {
    if (w->count[w->depth]++ > 0) ab_buf_append(w->out, ",", 1);
    indent(w);
  }
  if (key) {
    quoted(w, key);
    ab_buf_append(w->out, w->pretty ? ": " : ":", w->pretty ? 2 : 1);
  }
}

static void open(json_writer *w, const char *key, const char *bracket) {
  item(w, key);
  ab_buf_append(w->out, bracket, 1);
  if (w->depth + 1 < JSON_MAX_DEPTH) w->count[++w->depth] = 0;
}

static void close_level(json_writer *w, const char *bracket) {
  int had_items = w->count[w->depth] > 0;
  if (w->depth > 0) w->depth--;
  if (had_items) indent(w);
  ab_buf_append(w->out, bracket, 1);
  if (w->depth == 0 && w->pretty) ab_buf_append(w->out, "\n", 1);
}

void json_begin_object(json_writer *w, const char *key) { open(w, key, "{"); }
void json_end_object(json_writer *w) { close_level(w, "}"); }
void json_begin_array(json_writer *w, const char *key) { open(w, key, "["); }
void json_end_array(json_writer *w) { close_level(w, "]"); }

void json_number(json_writer *w, const char *key, double v) {
  item(w, key);
  if (isfinite(v)) ab_buf_printf(w->out, "%.10g", v);
  else ab_buf_append(w->out, "null", 4);
}

void json_null(json_writer *w, const char *key) {
  item(w, key);
  ab_buf_append(w->out, "null", 4);
}

void json_int(json_writer *w, const char *key, long v) {
  item(w, key);
  ab_buf_printf(w->out, "%ld", v);
}

void json_bool(json_writer *w, const char *key, int v) {
  item(w, key);
  ab_buf_printf(w->out, "%s", v ? "true" : "false");
}

void json_string(json_writer *w, const char *key, const char *s) {
  item(w, key);
  quoted(w, s ? s : "");
}
