/* atomic_file.c -- temporary + fsync + rename writes, and the ab_buf string.
 *
 * A reader (or a crash) must never see a half-written result file, so the
 * text goes to a hidden temporary next to the target and is renamed over it
 * only once it is safely on disk. Nothing here prints; failures go to ctx.
 */
#define _POSIX_C_SOURCE 200809L /* mkstemp, mkdtemp, fsync, fchmod, kill, XSI strerror_r */

#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <limits.h>
#include <signal.h>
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

/* ---- temporaries ------------------------------------------------------------ */

/* "DIR/" of path (with its slash, empty for a bare name) and its base. */
static size_t dir_len(const char *path) {
  const char *slash = strrchr(path, '/');
  return slash ? (size_t)(slash - path) + 1 : 0;
}

/* Temporaries are "DIR/.BASE.PID.XXXXXX": next to the target (rename stays
 * on one file system), hidden from globs, and naming their owner, so a later
 * write can tell one left by a killed process from one still being written. */
static char *temp_template(const char *path) {
  size_t dl = dir_len(path);
  size_t n = dl + strlen(path + dl) + 40;
  char *tmp = malloc(n);
  if (tmp) snprintf(tmp, n, "%.*s.%s.%ld.XXXXXX", (int)dl, path, path + dl, (long)getpid());
  return tmp;
}

/* PID of a temporary's name ".BASE.PID.XXXXXX" for base, or 0. */
static long temp_owner(const char *name, const char *base) {
  size_t bl = strlen(base);
  if (name[0] != '.' || strncmp(name + 1, base, bl) != 0 || name[1 + bl] != '.') return 0;
  char *end;
  long pid = strtol(name + bl + 2, &end, 10);
  if (pid <= 0 || end == name + bl + 2 || *end != '.' || strlen(end + 1) != 6) return 0;
  return pid;
}

static int owner_dead(long pid) { return kill((pid_t)pid, 0) != 0 && errno == ESRCH; }

/* Remove a directory of plain files (a report folder left half-built). */
static void remove_flat_dir(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  char p[PATH_MAX];
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name) < (int)sizeof p)
      unlink(p);
  closedir(d);
  rmdir(dir);
}

/* Best effort: temporaries of path whose owner no longer runs (kill -9, a
 * crash, a power cut) are removed before a new one is made. */
static void clean_stale(const char *path) {
  size_t dl = dir_len(path);
  char dir[PATH_MAX];
  if (snprintf(dir, sizeof dir, "%.*s", dl ? (int)dl : 1, dl ? path : ".") >= (int)sizeof dir) return;
  const char *base = path + dl;
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  while ((e = readdir(d))) {
    long pid = temp_owner(e->d_name, base);
    if (!pid || !owner_dead(pid)) continue;
    char p[PATH_MAX];
    if (snprintf(p, sizeof p, "%s/%s", dir, e->d_name) >= (int)sizeof p) continue;
    struct stat st;
    if (lstat(p, &st) != 0) continue;
    if (S_ISREG(st.st_mode)) unlink(p);
    else if (S_ISDIR(st.st_mode)) remove_flat_dir(p);
  }
  closedir(d);
}

/* Make the renames in path's directory durable; best effort (some file
 * systems refuse). */
static void sync_dir_of(const char *path) {
  size_t dl = dir_len(path);
  char dir[PATH_MAX];
  if (snprintf(dir, sizeof dir, "%.*s", dl ? (int)dl : 1, dl ? path : ".") >= (int)sizeof dir) return;
  int dfd = open(dir, O_RDONLY);
  if (dfd >= 0) {
    (void)fsync(dfd);
    close(dfd);
  }
}

/* Renaming over a device, a pipe or a symbolic link would replace it with
 * a plain file (as root, even /dev/stdout): only regular files, or new ones,
 * are written this way. */
static int check_target(ab_ctx *ctx, const char *path) {
  struct stat existing;
  if (lstat(path, &existing) == 0 && !S_ISREG(existing.st_mode))
    return ab_fail(ctx, AB_ERR_IO, "%s: not a regular file; refusing to replace it", path);
  return AB_OK;
}

/* A file written to a temporary, on disk, not yet renamed into place. */
typedef struct staged {
  const char *path;
  char *tmp;
} staged;

/* Write data to a fresh temporary of path: mode of the file it replaces
 * (else 0666 minus the umask), all bytes, fsync. On failure nothing is left. */
static int stage(ab_ctx *ctx, const char *path, const char *data, size_t len, staged *s) {
  s->path = path;
  s->tmp = NULL;
  int rc = check_target(ctx, path);
  if (rc) return rc;
  clean_stale(path);
  char *tmp = temp_template(path);
  if (!tmp) return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  int fd = mkstemp(tmp);
  if (fd < 0) {
    int err = errno;
    free(tmp);
    return ab_fail_io(ctx, path, err);
  }
  struct stat st; /* mkstemp makes 0600; a result file should look like any other */
  mode_t mode = stat(path, &st) == 0 ? (st.st_mode & 07777) : (0666 & ~current_umask());
  int err = 0;
  if (fchmod(fd, mode) != 0) err = errno;
  if (!err) err = write_all(fd, data, len);
  if (!err && fsync(fd) != 0) err = errno; /* on disk before it becomes visible */
  if (close(fd) != 0 && !err) err = errno;
  if (err) {
    unlink(tmp);
    free(tmp);
    return ab_fail_io(ctx, path, err);
  }
  s->tmp = tmp;
  return AB_OK;
}

static void unstage(staged *s) {
  if (s->tmp) unlink(s->tmp);
  free(s->tmp);
  s->tmp = NULL;
}

int ab_file_write_atomic(ab_ctx *ctx, const char *path, const char *data, size_t len) {
  if (!path || !*path || (!data && len > 0))
    return ab_fail(ctx, AB_ERR_ARG, "ab_file_write_atomic: no path or no data");
  staged s;
  int rc = stage(ctx, path, data, len, &s);
  if (rc) return rc;
  if (rename(s.tmp, path) != 0) {
    rc = ab_fail_io(ctx, path, errno);
    unstage(&s);
    return rc;
  }
  free(s.tmp);
  sync_dir_of(path);
  return AB_OK;
}

/* The second rename failed: put the first target back as it was (its old
 * contents, kept as a hard link, or nothing). */
static void undo_first(const char *path, const char *backup) {
  if (backup) rename(backup, path);
  else unlink(path);
}

int ab_file_write_atomic_pair(ab_ctx *ctx, const char *path_a, const char *data_a, size_t len_a,
                              const char *path_b, const char *data_b, size_t len_b) {
  if (!path_a || !*path_a || !path_b || !*path_b || (!data_a && len_a) || (!data_b && len_b))
    return ab_fail(ctx, AB_ERR_ARG, "ab_file_write_atomic_pair: no path or no data");
  staged a, b = {0};
  int rc = stage(ctx, path_a, data_a, len_a, &a);
  if (!rc) rc = stage(ctx, path_b, data_b, len_b, &b);
  if (rc) { /* both written in full, or neither is renamed */
    unstage(&a);
    return rc;
  }
  char *backup = temp_template(path_a);
  int kept = backup && mkstemp(backup) >= 0; /* a name of our own for the old A */
  if (kept) {
    unlink(backup);
    kept = link(path_a, backup) == 0;
  }
  if (rename(a.tmp, path_a) != 0) {
    rc = ab_fail_io(ctx, path_a, errno);
  } else if (rename(b.tmp, path_b) != 0) {
    rc = ab_fail_io(ctx, path_b, errno);
    free(a.tmp), a.tmp = NULL; /* renamed already */
    undo_first(path_a, kept ? backup : NULL);
    kept = 0;
  } else {
    free(a.tmp), free(b.tmp);
    a.tmp = b.tmp = NULL;
  }
  if (kept) unlink(backup);
  free(backup);
  unstage(&a), unstage(&b);
  if (!rc) sync_dir_of(path_a), sync_dir_of(path_b);
  return rc;
}

/* ---- directories built aside ---------------------------------------------------- */

int ab_dir_begin(ab_ctx *ctx, const char *dir, char **tmp_out) {
  *tmp_out = NULL;
  if (!dir || !*dir) return ab_fail(ctx, AB_ERR_ARG, "ab_dir_begin: no directory");
  char clean[PATH_MAX];
  size_t n = strlen(dir);
  while (n > 1 && dir[n - 1] == '/') n--; /* "out/" is "out" */
  if (n >= sizeof clean) return ab_fail(ctx, AB_ERR_ARG, "%s: path too long", dir);
  memcpy(clean, dir, n);
  clean[n] = '\0';
  struct stat st;
  if (stat(clean, &st) == 0 && !S_ISDIR(st.st_mode))
    return ab_fail(ctx, AB_ERR_IO, "%s: exists and is not a directory", clean);
  clean_stale(clean);
  char *tmp = temp_template(clean);
  if (!tmp) return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", clean);
  if (!mkdtemp(tmp)) {
    int err = errno;
    free(tmp);
    return ab_fail_io(ctx, clean, err);
  }
  if (stat(clean, &st) == 0) { /* an existing folder gets the files later: can it? */
    char probe[PATH_MAX + 64];
    snprintf(probe, sizeof probe, "%s/.autobal-probe.%ld.XXXXXX", clean, (long)getpid());
    int fd = mkstemp(probe);
    if (fd < 0) {
      int err = errno;
      rmdir(tmp);
      free(tmp);
      return ab_fail_io(ctx, clean, err);
    }
    close(fd);
    unlink(probe);
  }
  chmod(tmp, 0777 & ~current_umask()); /* mkdtemp makes 0700 */
  *tmp_out = tmp;
  return AB_OK;
}

int ab_dir_commit(ab_ctx *ctx, char *tmp, const char *dir) {
  int rc = AB_OK;
  if (rename(tmp, dir) != 0) { /* the folder exists: move the files in one by one */
    DIR *d = opendir(tmp);
    if (!d) rc = ab_fail_io(ctx, dir, errno);
    struct dirent *e;
    while (!rc && (e = readdir(d))) {
      if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
      char from[PATH_MAX], to[PATH_MAX];
      snprintf(from, sizeof from, "%s/%s", tmp, e->d_name);
      snprintf(to, sizeof to, "%s/%s", dir, e->d_name);
      rc = check_target(ctx, to);
      if (!rc && rename(from, to) != 0) rc = ab_fail_io(ctx, to, errno);
    }
    if (d) closedir(d);
  }
  ab_dir_abort(tmp);
  sync_dir_of(dir);
  return rc;
}

void ab_dir_abort(char *tmp) {
  if (!tmp) return;
  remove_flat_dir(tmp);
  free(tmp);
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
