/* atomic_file.h -- whole-file writes that never leave a half-written file,
 * and the growable string every writer (CSV, JSON, HTML) builds its text in.
 *
 * Invariant: after ab_file_write_atomic returns, PATH holds either its old
 * contents or all LEN new bytes, never a mixture, and no temporary is left;
 * a temporary left by a killed process is removed by the next write.
 */
#ifndef AB_CORE_ATOMIC_FILE_H
#define AB_CORE_ATOMIC_FILE_H

#include <stddef.h>

#include "ctx.h"

/* Write LEN bytes of DATA to PATH: a mkstemp temporary "DIR/.BASE.PID.XXXXXX"
 * in the same directory (so rename stays on one file system), fsync, rename
 * over PATH. Temporaries of PATH left by processes that no longer run (kill
 * -9, a crash) are removed first. The new file keeps the mode of the file it
 * replaces, else 0666 minus the umask. Returns AB_OK, or AB_ERR_IO with
 * "PATH: reason" in ctx (temporary removed), or AB_ERR_ARG when path is
 * NULL/empty or data is NULL with len > 0. */
int ab_file_write_atomic(ab_ctx *ctx, const char *path, const char *data, size_t len);

/* Two files that belong together (a recording and its truth): both are
 * written in full to temporaries first, then renamed; if the second rename
 * fails the first target is restored. Either both appear or neither. */
int ab_file_write_atomic_pair(ab_ctx *ctx, const char *path_a, const char *data_a, size_t len_a,
                              const char *path_b, const char *data_b, size_t len_b);

/* A directory of files (a report) built aside and renamed into place, so a
 * full disk or a kill leaves no half report: ab_dir_begin makes the hidden
 * temporary folder "PARENT/.BASE.PID.XXXXXX" (and checks that an existing
 * DIR takes new files: a read-only folder is found before the work that
 * fills it), the caller writes its files into *tmp, ab_dir_commit renames it
 * to DIR (or, when DIR exists, moves each file in atomically) and frees
 * tmp; ab_dir_abort removes it. Stale temporaries of dead owners are cleaned. */
int ab_dir_begin(ab_ctx *ctx, const char *dir, char **tmp);
int ab_dir_commit(ab_ctx *ctx, char *tmp, const char *dir);
void ab_dir_abort(char *tmp);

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
