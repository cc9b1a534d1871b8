/* ctx.c -- error context and the status-code messages (one X-macro list). */
#include "ctx.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

const char *ab_strerror(int status) {
  switch (status) {
#define AB_X_MSG(name, value, msg) \
  case value:                      \
    return msg;
    AB_STATUS_LIST(AB_X_MSG)
#undef AB_X_MSG
  }
  return "unknown status code";
}

ab_ctx *ab_ctx_create(void) { return calloc(1, sizeof(ab_ctx)); }

void ab_ctx_destroy(ab_ctx *ctx) { free(ctx); }

int ab_ctx_errcode(const ab_ctx *ctx) { return ctx ? ctx->errcode : AB_ERR_ARG; }

const char *ab_ctx_errmsg(const ab_ctx *ctx) { return ctx ? ctx->errmsg : "no context"; }

void ab_ctx_clear(ab_ctx *ctx) {
  if (!ctx) return;
  ctx->errcode = AB_OK;
  ctx->errmsg[0] = '\0';
}

int ab_fail(ab_ctx *ctx, int code, const char *fmt, ...) {
  if (!ctx) return code;
  ctx->errcode = code;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(ctx->errmsg, sizeof ctx->errmsg, fmt, ap);
  va_end(ap);
  return code;
}
