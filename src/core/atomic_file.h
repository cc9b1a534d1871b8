/* atomic_file.h -- whole-file writes that never leave a half-written file,
 * and the growable string every writer (CSV, JSON, HTML) builds its text in.
 *
 * Invariant: after ab_file_write_atomic returns, PATH holds either its old
 * contents or all LEN new bytes, never a mixture, and no temporary is left.
 */
#ifndef AB_CORE_ATOMIC_FILE_H
#define AB_CORE_ATOMIC_FILE_H

#include <stddef.h>

#include "ctx.h"

/* Write LEN bytes of DATA to PATH: a mkstemp temporary in the same directory
 * (so rename stays on one file system), fsync, rename over PATH. The new file
 * keeps the mode of the file it replaces, else 0666 minus the umask.
 * Returns AB_OK, or AB_ERR_IO with "PATH: reason" in ctx (temporary removed),
 * or AB_ERR_ARG when path is NULL/empty or data is NULL with len > 0. */
int ab_file_write_atomic(ab_ctx *ctx, const char *path, const char *data, size_t len);

/* ab_fail with AB_ERR_IO and "PATH: strerror(err)" (thread-safe strerror_r);
 * returns AB_ERR_IO. For every reader and writer that opens files. */
int ab_fail_io(ab_ctx *ctx, const char *path, int err);

/* A growable NUL-terminated string. Start from `ab_buf b = {0};`; p stays
 * NULL until the first append; the caller frees with ab_buf_free. */
typedef struct ab_buf {
  char *p;    /* text, NUL-terminated when not NULL */
  size_t len; /* bytes used, excluding the NUL */
  size_t cap; /* bytes allocated */
} ab_buf;

/* Append printf-formatted text. Returns AB_OK, or AB_ERR_NOMEM (b unchanged)
 * or AB_ERR_ARG (bad format); there is no ctx, callers ab_fail themselves. */
int ab_buf_printf(ab_buf *b, const char *fmt, ...) AB_PRINTF(2, 3);
/* Append LEN raw bytes. Returns AB_OK or AB_ERR_NOMEM (b unchanged). */
int ab_buf_append(ab_buf *b, const char *s, size_t len);
/* Free the text and reset b to empty; NULL-safe. */
void ab_buf_free(ab_buf *b);

#endif
