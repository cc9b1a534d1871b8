/* test_atomic_file.c -- writes that never leave a half file (issue 12):
 * the single atomic write, temporaries of killed writers cleaned by the next
 * write, paired files that appear together or not at all, report folders
 * built aside; and the ab_buf string every writer builds its text in. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "autobal.h"
#include "core/atomic_file.h"

static char tmpdir[256];

static void remove_tree(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  char p[900];
  while ((e = readdir(d))) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
    struct stat st;
    if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode)) remove_tree(p);
    else unlink(p);
  }
  closedir(d);
  rmdir(dir);
}

static int group_setup(void **state) {
  (void)state;
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_atomic.XXXXXX");
  return mkdtemp(tmpdir) ? 0 : -1;
}

static int group_teardown(void **state) {
  (void)state;
  remove_tree(tmpdir);
  return 0;
}

static const char *tmp_path(const char *name) {
  static char buf[4][600];
  static int k;
  char *p = buf[k++ % 4];
  snprintf(p, 600, "%s/%s", tmpdir, name);
  return p;
}

static void put(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static void assert_contents(const char *path, const char *want) {
  char text[256] = {0};
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  size_t n = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[n] = '\0';
  assert_string_equal(text, want);
}

/* A PID that surely runs no more: a child that has exited and been reaped. */
static long dead_pid(void) {
  pid_t p = fork();
  if (p == 0) _exit(0);
  waitpid(p, NULL, 0);
  return (long)p;
}

static int count_entries(const char *dir) {
  DIR *d = opendir(dir);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d))) n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
  closedir(d);
  return n;
}

static void test_atomic_file(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  const char *path = tmp_path("atomic.txt");
  int before = count_entries(tmpdir);
  assert_int_equal(ab_file_write_atomic(ctx, path, "hello\n", 6), AB_OK);
  assert_int_equal(count_entries(tmpdir), before + 1); /* no temporary left */
  chmod(path, 0640);
  assert_int_equal(ab_file_write_atomic(ctx, path, "world", 5), AB_OK);
  struct stat st;
  assert_int_equal(stat(path, &st), 0);
  assert_int_equal(st.st_mode & 0777, 0640); /* the replaced file's mode */
  assert_int_equal(st.st_size, 5);
  char text[16] = {0};
  FILE *f = fopen(path, "rb");
  assert_int_equal(fread(text, 1, sizeof text, f), 5);
  fclose(f);
  assert_string_equal(text, "world");
  assert_int_equal(ab_file_write_atomic(ctx, tmp_path("missing/x.txt"), "x", 1), AB_ERR_IO);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "missing/x.txt: No such file"));
  assert_int_equal(count_entries(tmpdir), before + 1);
  assert_int_equal(ab_file_write_atomic(ctx, "", "x", 1), AB_ERR_ARG);
  ab_ctx_destroy(ctx);
}

static void test_buf(void **state) {
  (void)state;
  ab_buf b = {0};
  assert_int_equal(ab_buf_append(&b, "", 0), AB_OK);
  assert_string_equal(b.p, "");
  char big[5000];
  memset(big, 'x', sizeof big - 1);
  big[sizeof big - 1] = '\0';
  size_t want = 0;
  for (int i = 0; i < 100; i++) {
    assert_int_equal(ab_buf_printf(&b, "%d,", i), AB_OK);
    want += i < 10 ? 2 : 3;
  }
  assert_int_equal(ab_buf_printf(&b, "%s", big), AB_OK);
  assert_int_equal(ab_buf_append(&b, "yz", 2), AB_OK);
  assert_int_equal(b.len, strlen(b.p));
  assert_int_equal(b.len, want + 4999 + 2);
  assert_memory_equal(b.p, "0,1,2,", 6);
  assert_string_equal(b.p + b.len - 3, "xyz");
  ab_buf_free(&b);
  assert_null(b.p);
  assert_int_equal(b.len, 0);
  ab_buf_free(NULL);
}


/* A killed writer leaves ".BASE.PID.XXXXXX": the next write of BASE removes
 * it when PID is gone, and leaves a live writer's alone. */
static void test_stale_temporaries(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  char stale[600], live[600], other[600], dir[600];
  long dead = dead_pid();
  snprintf(stale, sizeof stale, "%s/.run.csv.%ld.AbCdEf", tmpdir, dead);
  snprintf(live, sizeof live, "%s/.run.csv.%ld.GhIjKl", tmpdir, (long)getpid());
  snprintf(other, sizeof other, "%s/.other.csv.%ld.MnOpQr", tmpdir, dead);
  snprintf(dir, sizeof dir, "%s/.rep.%ld.StUvWx", tmpdir, dead);
  put(stale, "half");
  put(live, "writing");
  put(other, "half");
  assert_int_equal(mkdir(dir, 0700), 0);
  char inside[700];
  snprintf(inside, sizeof inside, "%s/index.html", dir);
  put(inside, "<html>");
  assert_int_equal(ab_file_write_atomic(ctx, tmp_path("run.csv"), "t_s\n", 4), AB_OK);
  assert_false(exists(stale));
  assert_true(exists(live));   /* its owner runs: maybe being written now */
  assert_true(exists(other));  /* another file's: not ours to judge here */
  char *tmp = NULL;
  assert_int_equal(ab_dir_begin(ctx, tmp_path("rep"), &tmp), AB_OK);
  assert_false(exists(dir));   /* a dead owner's report folder, with its file */
  ab_dir_abort(tmp);
  unlink(live), unlink(other);
  ab_ctx_destroy(ctx);
}

/* Both files or neither: when the second cannot be written, the first
 * keeps its old contents (or does not appear). */
static void test_pair(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  char a[600], b[600], bad[600], fresh[600], adir[600]; /* tmp_path's buffers rotate */
  snprintf(a, sizeof a, "%s", tmp_path("pair.csv"));
  snprintf(b, sizeof b, "%s", tmp_path("pair.json"));
  snprintf(bad, sizeof bad, "%s", tmp_path("nodir/pair.json"));
  snprintf(fresh, sizeof fresh, "%s", tmp_path("fresh.csv"));
  snprintf(adir, sizeof adir, "%s", tmp_path("adir"));
  assert_int_equal(ab_file_write_atomic_pair(ctx, a, "A1", 2, b, "B1", 2), AB_OK);
  assert_contents(a, "A1");
  assert_contents(b, "B1");
  assert_int_equal(ab_file_write_atomic_pair(ctx, a, "A2", 2, bad, "B2", 2), AB_ERR_IO);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "nodir/pair.json"));
  assert_contents(a, "A1");
  assert_int_equal(ab_file_write_atomic_pair(ctx, fresh, "A", 1, bad, "B", 1), AB_ERR_IO);
  assert_false(exists(fresh));
  /* The second target a directory: staged fine, the rename fails, A is restored. */
  assert_int_equal(mkdir(adir, 0700), 0);
  assert_int_equal(ab_file_write_atomic_pair(ctx, a, "A3", 2, adir, "B3", 2), AB_ERR_IO);
  assert_contents(a, "A1");
  rmdir(adir);
  DIR *d = opendir(tmpdir);
  struct dirent *e;
  while ((e = readdir(d))) /* no temporary and no backup left */
    assert_true(strncmp(e->d_name, ".pair", 5) != 0 && strncmp(e->d_name, ".fresh", 6) != 0);
  closedir(d);
  ab_ctx_destroy(ctx);
}

/* A report folder appears only when complete; into an existing folder the
 * files are moved one by one; a path under a plain file fails at begin. */
static void test_dir(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  const char *rep = tmp_path("report");
  char *tmp = NULL, file[800];
  assert_int_equal(ab_dir_begin(ctx, rep, &tmp), AB_OK);
  assert_false(exists(rep));
  snprintf(file, sizeof file, "%s/index.html", tmp);
  assert_int_equal(ab_file_write_atomic(ctx, file, "one", 3), AB_OK);
  assert_false(exists(rep)); /* still aside */
  assert_int_equal(ab_dir_commit(ctx, tmp, rep), AB_OK);
  snprintf(file, sizeof file, "%s/index.html", rep);
  assert_contents(file, "one");
  put(tmp_path("report/keep.txt"), "mine");
  assert_int_equal(ab_dir_begin(ctx, rep, &tmp), AB_OK);
  char f2[800];
  snprintf(f2, sizeof f2, "%s/index.html", tmp);
  assert_int_equal(ab_file_write_atomic(ctx, f2, "two", 3), AB_OK);
  assert_int_equal(ab_dir_commit(ctx, tmp, rep), AB_OK);
  assert_contents(file, "two");
  assert_contents(tmp_path("report/keep.txt"), "mine");
  put(tmp_path("plain"), "x");
  assert_int_equal(ab_dir_begin(ctx, tmp_path("plain/rep"), &tmp), AB_ERR_IO);
  assert_null(tmp);
  assert_int_equal(ab_dir_begin(ctx, tmp_path("plain"), &tmp), AB_ERR_IO);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "not a directory"));
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_atomic_file),
      cmocka_unit_test(test_buf),
      cmocka_unit_test(test_stale_temporaries),
      cmocka_unit_test(test_pair),
      cmocka_unit_test(test_dir),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
