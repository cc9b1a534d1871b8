/* test_recording_formats.c -- what camera tools write and what breaks a
 * recording (issues 10 and 12): BOM, CRLF and CR-only line ends, ';' and
 * tab delimiters, a column map of the tool's own names, and the refusals
 * that name file and line (time gaps, all-NaN angles, hex numbers, decimal
 * commas, metadata out of range), metadata that grows without quadratic
 * cost, and a drive spline whose knot count cannot overflow. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "autobal.h"
#include "solve/smooth.h"

static char tmpdir[256];

static int group_setup(void **state) {
  (void)state;
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_formats.XXXXXX");
  return mkdtemp(tmpdir) ? 0 : -1;
}

static int group_teardown(void **state) {
  (void)state;
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  return system(cmd) == 0 ? 0 : -1;
}

/* Write text (len bytes) to tmpdir/name; returns the path (static). */
static const char *put(const char *name, const char *text, size_t len) {
  static char path[600];
  snprintf(path, sizeof path, "%s/%s", tmpdir, name);
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(text, 1, len, f), len);
  fclose(f);
  return path;
}

/* 11 frames at 25 fps: rotor 0.1 rad per frame, ball 3 rad ahead (psi 3). */
static void frames(char *buf, size_t n, const char *delim, const char *end) {
  size_t k = 0;
  k += (size_t)snprintf(buf + k, n - k, "# abb-recording v1%s# fps: 25%st_s%srotor_angle_rad%sball_angle_rad%s",
                        end, end, delim, delim, end);
  for (int i = 0; i < 11; i++)
    k += (size_t)snprintf(buf + k, n - k, "%.2f%s%.2f%s%.2f%s", 0.04 * i, delim, 0.1 * i, delim,
                          0.1 * i + 3.0, end);
}

static void expect_frames_n(const char *path, const char *columns, size_t n) {
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = NULL;
  int rc = ab_recording_load_columns(ctx, path, columns, &r);
  if (rc) print_error("%s\n", ab_ctx_errmsg(ctx));
  assert_int_equal(rc, AB_OK);
  assert_int_equal(ab_recording_n_frames(r), n);
  assert_string_equal(ab_recording_meta(r, "fps"), "25");
  for (int i = 0; i < 11; i++) {
    assert_true(fabs(ab_recording_time(r)[i] - 0.04 * i) < 1e-12);
    assert_true(fabs(ab_recording_psi(r)[i] - 3.0) < 1e-9);
  }
  ab_recording_destroy(r);
  ab_ctx_destroy(ctx);
}

static void expect_frames(const char *path, const char *columns) { expect_frames_n(path, columns, 11); }

/* Load must fail with code, the message containing every text. */
static void expect_fail(const char *path, const char *columns, int code, const char *a, const char *b) {
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = (ab_recording *)1;
  int rc = ab_recording_load_columns(ctx, path, columns, &r);
  const char *msg = ab_ctx_errmsg(ctx);
  if (rc != code || !strstr(msg, a) || (b && !strstr(msg, b)))
    print_error("rc %d (want %d): '%s' (want '%s', '%s')\n", rc, code, msg, a, b ? b : "");
  assert_int_equal(rc, code);
  assert_null(r);
  assert_non_null(strstr(msg, a));
  if (b) assert_non_null(strstr(msg, b));
  ab_ctx_destroy(ctx);
}

static void test_line_ends_and_delimiters(void **state) {
  (void)state;
  static const struct { const char *delim, *end; } cases[] = {
      {",", "\n"}, {",", "\r\n"}, {",", "\r"}, {";", "\n"}, {";", "\r\n"}, {"\t", "\n"}, {"\t", "\r"}};
  char buf[2048], bom[2100];
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    frames(buf, sizeof buf, cases[c].delim, cases[c].end);
    expect_frames(put("plain.csv", buf, strlen(buf)), NULL);
    snprintf(bom, sizeof bom, "\xEF\xBB\xBF%s", buf);
    expect_frames(put("bom.csv", bom, strlen(bom)), NULL);
  }
}

/* A camera tool's own names, mapped; the map's own errors. */
static void test_column_map(void **state) {
  (void)state;
  char out[2400];
  size_t k = (size_t)snprintf(out, sizeof out, "# abb-recording v1\n# fps: 25\nframe_time,disc,marble,quality\n");
  for (int i = 0; i < 11; i++)
    k += (size_t)snprintf(out + k, sizeof out - k, "%.2f,%.2f,%.2f,0.9\n", 0.04 * i, 0.1 * i, 0.1 * i + 3.0);
  const char *path = put("camera.csv", out, k);
  expect_frames(path, "frame_time=t_s, disc=rotor_angle_rad,marble=ball_angle_rad,quality=note_quality");
  expect_fail(path, NULL, AB_ERR_RECORDING, "camera.csv:3: unknown column 'frame_time'", "column map");
  expect_fail(path, "frame_time=t_s,disc=rotor_angle_rad,marble=ball_angle_rad", AB_ERR_RECORDING,
              "unknown column 'quality'", NULL);
  expect_fail(path, "frame_time=time", AB_ERR_ARG, "column map 'frame_time=time': 'time' is not a recording column", NULL);
  expect_fail(path, "frame_time", AB_ERR_ARG, "column map 'frame_time': expected OLD=NEW", NULL);
  expect_fail(path, "frame_time=t_s,disc=rotor_angle_rad,marble=ball_angle_rad,quality=note_q,fps=note_f",
              AB_ERR_RECORDING, "camera.csv:3: column map 'fps=note_f': the header has no column 'fps'", NULL);
  expect_fail(path, "frame_time=t_s,disc=t_s,marble=ball_angle_rad,quality=note_q", AB_ERR_RECORDING,
              "column 't_s' appears twice", NULL);
}

/* The refusals of issue 12, each at its line. */
static void test_refused(void **state) {
  (void)state;
  char buf[4096];
  size_t k = (size_t)snprintf(buf, sizeof buf, "# abb-recording v1\n# fps: 25\nt_s,rotor_angle_rad,ball_angle_rad\n");
  for (int i = 0; i < 11; i++)
    k += (size_t)snprintf(buf + k, sizeof buf - k, "%.2f,%.1f,%.1f\n", 0.04 * i, 0.1 * i, 0.1 * i + 3);
  char gap[4200];
  snprintf(gap, sizeof gap, "%s5000,1.2,3\n", buf);
  expect_fail(put("gap.csv", gap, strlen(gap)), NULL, AB_ERR_RECORDING, "gap.csv:15: t_s jumps from 0.4 to 5000 s", "0.04 s apart");
  snprintf(gap, sizeof gap, "%s20,1.1,4.1\n", buf); /* 19.6 s: a camera pause, under max(1000 frames, 10 s) */
  expect_frames_n(put("pause.csv", gap, strlen(gap)), NULL, 12);
  snprintf(gap, sizeof gap, "%s3e9,1.2,3\n", buf);
  expect_fail(put("span.csv", gap, strlen(gap)), NULL, AB_ERR_RECORDING, "span.csv:15: t_s = 3e+09 s", "more than any run-up");
  snprintf(gap, sizeof gap, "%s1e308,1.2,3\n", buf);
  expect_fail(put("huge.csv", gap, strlen(gap)), NULL, AB_ERR_RECORDING, "huge.csv:15:", "more than any run-up");
  snprintf(gap, sizeof gap, "%s0x1p4,1.2,3\n", buf);
  expect_fail(put("hex.csv", gap, strlen(gap)), NULL, AB_ERR_RECORDING, "hex.csv:15: column 't_s': '0x1p4' is not a number", NULL);
  snprintf(gap, sizeof gap, "%s0.48,inf,3\n", buf);
  expect_fail(put("inf.csv", gap, strlen(gap)), NULL, AB_ERR_RECORDING, "inf.csv:15: column 'rotor_angle_rad': 'inf' is not a number", NULL);
  const char *nan = "# abb-recording v1\nt_s,rotor_angle_rad,ball_angle_rad\n0,nan,1\n0.04,,2\n0.08,NaN,nan\n";
  expect_fail(put("nan.csv", nan, strlen(nan)), NULL, AB_ERR_RECORDING, "nan.csv: no frame has a rotor angle", NULL);
  const char *meta = "# abb-recording v1\n# fps: 25\n# fluid_viscosity_mm2_s: -3\nt_s,rotor_angle_rad,ball_angle_rad\n0,0,1\n";
  expect_fail(put("meta.csv", meta, strlen(meta)), NULL, AB_ERR_RECORDING,
              "meta.csv:3: metadata 'fluid_viscosity_mm2_s': '-3' is not a positive number", NULL);
  const char *nul = "# abb-recording v1\nt_s,rotor_angle_rad,ball_angle_rad\n0,0\0,1\n";
  expect_fail(put("nul.csv", nul, 62), NULL, AB_ERR_RECORDING, "nul.csv:3: NUL byte", NULL);
}

/* 200 000 metadata lines read in well under a second: growth is geometric
 * (one element per line was minutes under ASan). Lines are kept. */
static void test_many_metadata(void **state) {
  (void)state;
  enum { M = 200000 };
  size_t cap = (size_t)M * 24 + 256, k = 0;
  char *text = malloc(cap);
  assert_non_null(text);
  k += (size_t)snprintf(text + k, cap - k, "# abb-recording v1\n");
  for (int i = 0; i < M; i++) k += (size_t)snprintf(text + k, cap - k, "# k%d: v%d\n", i, i);
  k += (size_t)snprintf(text + k, cap - k, "t_s,rotor_angle_rad,ball_angle_rad\n0,0,1\n0.04,0.1,1.1\n");
  const char *path = put("meta.csv", text, k);
  free(text);
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = NULL;
  clock_t c0 = clock();
  assert_int_equal(ab_recording_load(ctx, path, &r), AB_OK);
  double s = (double)(clock() - c0) / CLOCKS_PER_SEC;
  assert_int_equal(ab_recording_n_meta(r), M);
  assert_string_equal(ab_recording_meta_value(r, M - 1), "v199999");
  assert_int_equal(ab_recording_meta_line(r, M - 1), M + 1);
  assert_string_equal(ab_recording_source(r), path);
  if (s > 5) print_error("200 000 metadata lines took %.2f s\n", s);
  assert_true(s < 5); /* quadratic growth: ~20 G byte copies; geometric: ~50 ms, ~1 s under ASan */
  ab_recording_destroy(r);
  ab_ctx_destroy(ctx);
}

/* A time column with a gap of 3e9 s given to the drive spline directly:
 * an error, not an int overflow (UBSan in the sanitizer build). */
static void test_knot_count(void **state) {
  (void)state;
  double t[12], phi[12];
  for (int i = 0; i < 12; i++) t[i] = 0.04 * i, phi[i] = 0.1 * i;
  double smooth[12];
  ab_ctx *ctx = ab_ctx_create();
  t[11] = 3e9;
  assert_int_equal(sim_smooth_angle(ctx, 12, t, phi, 1.0, smooth, NULL, NULL), AB_ERR_RECORDING);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "intervals, more than"));
  t[11] = 1e308;
  assert_int_equal(sim_smooth_angle(ctx, 12, t, phi, 1.0, smooth, NULL, NULL), AB_ERR_RECORDING);
  t[11] = 0.44;
  assert_int_equal(sim_smooth_angle(ctx, 12, t, phi, 1.0, smooth, NULL, NULL), AB_OK);
  assert_true(fabs(smooth[5] - 0.5) < 1e-6); /* a straight line is reproduced */
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_line_ends_and_delimiters),
      cmocka_unit_test(test_column_map),
      cmocka_unit_test(test_refused),
      cmocka_unit_test(test_many_metadata),
      cmocka_unit_test(test_knot_count),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
