/* json.h -- a small streaming JSON writer into an ab_buf.
 *
 * Keeps a nesting stack so commas and quoting are always right; numbers
 * that are not finite are written as null (JSON has no NaN), and the
 * reader of a summary can tell "not available" from a number.
 */
#ifndef AB_IO_JSON_H
#define AB_IO_JSON_H

#include "core/atomic_file.h"

#define JSON_MAX_DEPTH 16

typedef struct json_writer {
  ab_buf *out;
  int depth;
  int count[JSON_MAX_DEPTH]; /* items written at each level */
  int pretty;
} json_writer;

void json_init(json_writer *w, ab_buf *out, int pretty);
void json_begin_object(json_writer *w, const char *key); /* key NULL inside arrays / top */
void json_end_object(json_writer *w);
void json_begin_array(json_writer *w, const char *key);
void json_end_array(json_writer *w);
void json_number(json_writer *w, const char *key, double v);
void json_int(json_writer *w, const char *key, long v);
void json_null(json_writer *w, const char *key);
void json_bool(json_writer *w, const char *key, int v);
void json_string(json_writer *w, const char *key, const char *s);

#endif
