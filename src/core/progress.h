/* progress.h -- a printf-style line to a caller's progress callback.
 *
 * The library never prints; long jobs (fits, diagnoses, fluid searches)
 * tell the caller where they are through an ab_progress_fn, which the CLI
 * prints. One formatter for all of them, so a message is cut the same way
 * everywhere (at 255 bytes).
 */
#ifndef AB_CORE_PROGRESS_H
#define AB_CORE_PROGRESS_H

#include "core/ctx.h"

/* Format the message and pass it to fn(user, text); nothing when fn is
 * NULL. The text lives only for the call. */
void ab_progressf(ab_progress_fn fn, void *user, const char *fmt, ...) AB_PRINTF(3, 4);

#endif
