/* design_attach.c -- what a design carries besides its key values: the
 * warnings of its review and the drive profile its loader read. Both are
 * copied with the design and freed with it (design.c). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctx.h"
#include "design.h"

static char *dup_text(const char *s) {
  size_t n = strlen(s) + 1;
  char *p = malloc(n);
  if (p) memcpy(p, s, n);
  return p;
}

void des_warn(ab_design *d, const char *fmt, ...) {
  char msg[AB_ERRMSG_LEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  for (int i = 0; i < d->n_warning; i++)
    if (strcmp(d->warning[i], msg) == 0) return; /* said once is enough */
  char **w = realloc(d->warning, (size_t)(d->n_warning + 1) * sizeof *w);
  if (!w) return;
  d->warning = w;
  if ((w[d->n_warning] = dup_text(msg))) d->n_warning++;
}

void des_clear_warnings(ab_design *d) {
  for (int i = 0; i < d->n_warning; i++) free(d->warning[i]);
  free(d->warning);
  d->warning = NULL;
  d->n_warning = 0;
}

int ab_design_n_warnings(const ab_design *d) { return d ? d->n_warning : 0; }

const char *ab_design_warning(const ab_design *d, int i) {
  return d && i >= 0 && i < d->n_warning ? d->warning[i] : NULL;
}

void des_profile_free(des_profile *p) {
  free(p->t), free(p->v), free(p->source);
  memset(p, 0, sizeof *p);
}

int des_profile_copy(des_profile *dst, const des_profile *src) {
  des_profile_free(dst);
  if (!src->n && !src->source) return 0;
  size_t bytes = src->n * sizeof(double);
  dst->t = malloc(bytes ? bytes : 1), dst->v = malloc(bytes ? bytes : 1);
  dst->source = src->source ? dup_text(src->source) : NULL;
  if (!dst->t || !dst->v || (src->source && !dst->source)) {
    des_profile_free(dst);
    return -1;
  }
  memcpy(dst->t, src->t, bytes), memcpy(dst->v, src->v, bytes);
  dst->n = src->n, dst->kind = src->kind;
  return 0;
}
