/* ctx.h -- the error context every library call reports into.
 *
 * ab_fail() is the only way library code reports a failure: it formats the
 * message into the caller's ab_ctx and returns the code, so a failing path
 * reads `return ab_fail(ctx, AB_ERR_PARSE, "%s:%d: ...", file, line);`.
 */
#ifndef AB_CORE_CTX_H
#define AB_CORE_CTX_H

#include "autobal.h"

#define AB_ERRMSG_LEN 1024

struct ab_ctx {
  int errcode;
  char errmsg[AB_ERRMSG_LEN];
};

#if defined(__GNUC__)
#define AB_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define AB_PRINTF(a, b)
#endif

/* Record code and message in ctx (ctx may be NULL); returns code. */
int ab_fail(ab_ctx *ctx, int code, const char *fmt, ...) AB_PRINTF(3, 4);

#endif
