/* atomic_file.c -- temporary + fsync + rename writes, and the ab_buf string.
 *
 * A reader (or a crash) must never see a half-written result file, so the
 * text goes to a hidden temporary next to the target and is renamed over it
 * only once it is safely on disk. Nothing here prints; failures go to ctx.
 */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fsync, fchmod, XSI strerror_r */

#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Thread-safe strerror (one ab_ctx per thread must stay true here too). */
int ab_fail_io(ab_ctx *ctx, const char *path, int err) {
  char msg[256];
  if (strerror_r(err, msg, sizeof msg) != 0) snprintf(msg, sizeof msg, "error %d", err);
  return ab_fail(ctx, AB_ERR_IO, "%s: %s", path, msg);
}

/* The process umask without changing it (umask() is set-and-get, racy with
 * other threads): Linux reports it in /proc/self/status; else assume 022. */
static mode_t current_umask(void) {
  mode_t mask = 022;
  FILE *f = fopen("/proc/self/status", "r");
  if (!f) return mask;
  char line[256];
  while (fgets(line, sizeof line, f)) {
    if (strncmp(line, "Umask:", 6) == 0) {
      mask = (mode_t)strtol(line + 6, NULL, 8) & 0777;
      break;
    }
  }
  fclose(f);
  return mask;
}

/* Write all of data, retrying short writes and EINTR. 0 or an errno. */
static int write_all(int fd, const char *data, size_t len) {
  while (len > 0) {
    ssize_t w = write(fd, data, len);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += w;
    len -= (size_t)w;
  }
  return 0;
}

int ab_file_write_atomic(ab_ctx *ctx, const char *path, const char *data, size_t len) {
  if (!path || !*path || (!data && len > 0))
    return ab_fail(ctx, AB_ERR_ARG, "ab_file_write_atomic: no path or no data");
  /* Renaming over a device, a pipe or a symbolic link would replace it with
   * a plain file (as root, even /dev/stdout): only regular files, or new
   * ones, are written this way. */
  struct stat existing;
  if (lstat(path, &existing) == 0 && !S_ISREG(existing.st_mode))
    return ab_fail(ctx, AB_ERR_IO, "%s: not a regular file; refusing to replace it", path);

  /* Temporary "DIR/.BASE.XXXXXX": same directory, hidden from globs. */
  const char *slash = strrchr(path, '/');
  size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
  const char *base = slash ? slash + 1 : path;
  size_t tlen = dirlen + 1 + strlen(base) + 8;
  char *tmp = malloc(tlen);
  if (!tmp) return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  snprintf(tmp, tlen, "%.*s.%s.XXXXXX", (int)dirlen, path, base);

  int fd = mkstemp(tmp);
  if (fd < 0) {
    int err = errno;
    free(tmp);
    return ab_fail_io(ctx, path, err);
  }

  /* mkstemp makes 0600; a result file should look like any other file. */
  struct stat st;
  mode_t mode = stat(path, &st) == 0 ? (st.st_mode & 07777) : (0666 & ~current_umask());

  int err = 0;
  if (fchmod(fd, mode) != 0) err = errno;
  if (!err) err = write_all(fd, data, len);
  if (!err && fsync(fd) != 0) err = errno; /* on disk before it becomes visible */
  if (close(fd) != 0 && !err) err = errno;
  if (!err && rename(tmp, path) != 0) err = errno;
  if (err) {
    unlink(tmp);
    free(tmp);
    return ab_fail_io(ctx, path, err);
  }
  free(tmp);

  /* Make the rename itself durable; best effort (some file systems refuse). */
  char *dir = malloc(dirlen + 2);
  if (dir) {
    if (dirlen) snprintf(dir, dirlen + 1, "%.*s", (int)dirlen, path);
    else strcpy(dir, ".");
    int dfd = open(dir, O_RDONLY);
    if (dfd >= 0) {
      (void)fsync(dfd);
      close(dfd);
    }
    free(dir);
  }
  return AB_OK;
}

/* Make room for `extra` more bytes plus the NUL; b unchanged on failure. */
static int reserve(ab_buf *b, size_t extra) {
  if (extra >= (size_t)-1 - b->len) return AB_ERR_NOMEM;
  size_t need = b->len + extra + 1;
  if (need <= b->cap) return AB_OK;
  size_t cap = b->cap ? b->cap : 256;
  while (cap < need) cap = cap > (size_t)-1 / 2 ? need : cap * 2;
  char *p = realloc(b->p, cap);
  if (!p) return AB_ERR_NOMEM;
  if (!b->p) p[0] = '\0';
  b->p = p;
  b->cap = cap;
  return AB_OK;
}

int ab_buf_append(ab_buf *b, const char *s, size_t len) {
  if (!b || (!s && len > 0)) return AB_ERR_ARG;
  int rc = reserve(b, len);
  if (rc) return rc;
  if (len) memcpy(b->p + b->len, s, len);
  b->len += len;
  b->p[b->len] = '\0';
  return AB_OK;
}

int ab_buf_printf(ab_buf *b, const char *fmt, ...) {
  if (!b || !fmt) return AB_ERR_ARG;
  va_list ap;
  /* First try the room already there; most appends fit. */
  char dummy[1];
  char *dst = b->p ? b->p + b->len : dummy;
  size_t room = b->p ? b->cap - b->len : sizeof dummy;
  va_start(ap, fmt);
  int n = vsnprintf(dst, room, fmt, ap);
  va_end(ap);
  if (n < 0) {
    if (b->p) b->p[b->len] = '\0';
    return AB_ERR_ARG;
  }
  if ((size_t)n >= room) {
    if (b->p) b->p[b->len] = '\0'; /* undo the truncated partial text */
    int rc = reserve(b, (size_t)n);
    if (rc) return rc;
    va_start(ap, fmt);
    vsnprintf(b->p + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
  }
  b->len += (size_t)n;
  return AB_OK;
}

void ab_buf_free(ab_buf *b) {
  if (!b) return;
  free(b->p);
  b->p = NULL;
  b->len = b->cap = 0;
}
