/* test_recording.c -- recordings (docs/model.md §7): round trip, unwrapping of a
 * fast run-up with drops and nans, and one test per malformed file, each
 * checking the code and that the message names file and line.
 *
 * Bad files are written into a mkdtemp directory from strings here; the
 * committed examples in tests/data/bad-recordings/ are checked as well so
 * they stay bad (they serve the command-line tests). Several balls: the
 * unwrapping of each, occlusions and swaps as NAN frames, the file round
 * trip. The formats camera tools write are in test_recording_formats.c.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "autobal.h"
#include "core/atomic_file.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static char tmpdir[256];

static int group_setup(void **state) {
  (void)state;
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_recording.XXXXXX");
  return mkdtemp(tmpdir) ? 0 : -1;
}

static int group_teardown(void **state) {
  (void)state;
  DIR *d = opendir(tmpdir);
  if (!d) return 0;
  struct dirent *e;
  char p[600];
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
      snprintf(p, sizeof p, "%s/%s", tmpdir, e->d_name);
      unlink(p);
    }
  closedir(d);
  rmdir(tmpdir);
  return 0;
}

/* Path of NAME in the temporary directory (one of 4 rotating buffers). */
static const char *tmp_path(const char *name) {
  static char buf[4][600];
  static int k;
  char *p = buf[k++ % 4];
  snprintf(p, 600, "%s/%s", tmpdir, name);
  return p;
}

static const char *write_tmp(const char *name, const char *text) {
  const char *p = tmp_path(name);
  FILE *f = fopen(p, "wb");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  return p;
}

/* Load TEXT as NAME: must fail with CODE, naming "NAME:LINE:" and,
 * if WANT is not NULL, containing WANT. */
static void expect_bad(const char *name, const char *text, int code, int line, const char *want) {
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = (ab_recording *)1;
  int rc = ab_recording_load(ctx, write_tmp(name, text), &r);
  const char *msg = ab_ctx_errmsg(ctx);
  char where[300];
  snprintf(where, sizeof where, "%s:%d: ", name, line);
  if (rc != code || !strstr(msg, where) || (want && !strstr(msg, want)))
    print_error("%s: rc %d (want %d), message '%s' (want '%s' and '%s')\n", name, rc, code, msg,
                where, want ? want : "");
  assert_int_equal(rc, code);
  assert_null(r);
  assert_non_null(strstr(msg, where));
  if (want) assert_non_null(strstr(msg, want));
  ab_ctx_destroy(ctx);
}

/* ---- synthetic run-up --------------------------------------------------- */

#define SIGMA 0.004 /* rad, angle noise of docs/model.md §7 */

static uint64_t rng_state;
static double uniform(void) { /* splitmix64: same numbers on every platform */
  uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) {
  return sqrt(-2.0 * log(uniform())) * cos(2.0 * M_PI * uniform());
}
static double wrap(double a) {
  double r = fmod(a, 2 * M_PI);
  if (r > M_PI) r -= 2 * M_PI;
  if (r <= -M_PI) r += 2 * M_PI;
  return r;
}

/* Rotor: 6 rad/s^2 up to w_nom, then constant. */
static double true_phi(double t, double w_nom) {
  double t1 = w_nom / 6.0;
  return t < t1 ? 3.0 * t * t : 3.0 * t1 * t1 + w_nom * (t - t1);
}

/* psi: pi - 0.3, then slips back 132 rad (21 turns) between 1 and 13 s at
 * up to -12 rad/s (raised-cosine ramps of 1 s each side). */
static double true_psi(double t) {
  double p0 = M_PI - 0.3, s;
  if (t < 1) s = 0;
  else if (t < 2) s = 6.0 * ((t - 1) - sin(M_PI * (t - 1)) / M_PI);
  else if (t < 12) s = 6.0 + 12.0 * (t - 2);
  else if (t < 13) s = 126.0 + 6.0 * ((t - 12) + sin(M_PI * (t - 12)) / M_PI);
  else s = 132.0;
  return p0 - s;
}

typedef struct synth {
  size_t n;
  double t[700], rot[700], ball[700]; /* measured: wrapped, noisy, nan */
  double phi[700], psi[700];          /* truth */
  int missing[700];
} synth;

/* 25 fps for 25 s; 5 % of frames dropped and 0.3 s dropped at 18 s; 2 % of
 * frames with one angle nan and the ball lost for 0.4 s at 6 s. */
static void make_synth(synth *s, double w_nom, uint64_t seed) {
  rng_state = seed;
  s->n = 0;
  for (int k = 0; k <= 625; k++) {
    double t = k / 25.0;
    int drop = uniform() < 0.05 || (t >= 18.0 && t < 18.3);
    double u = uniform();
    if (drop) continue;
    size_t i = s->n++;
    s->t[i] = t;
    s->phi[i] = true_phi(t, w_nom);
    s->psi[i] = true_psi(t);
    s->rot[i] = wrap(s->phi[i] + SIGMA * gauss());
    s->ball[i] = wrap(s->phi[i] + s->psi[i] + SIGMA * gauss());
    s->missing[i] = 0;
    if (u < 0.01 || (t >= 6.0 && t < 6.4)) s->ball[i] = NAN, s->missing[i] = 1;
    else if (u < 0.02) s->rot[i] = NAN, s->missing[i] = 2;
  }
}

static void check_against_truth(const synth *s, const ab_recording *r) {
  assert_int_equal(ab_recording_n_frames(r), s->n);
  const double *rot = ab_recording_rotor_angle(r), *ball = ab_recording_ball_angle(r),
               *psi = ab_recording_psi(r);
  double er = 0, eb = 0, ep = 0;
  for (size_t i = 0; i < s->n; i++) {
    if (s->missing[i]) { /* psi needs both; the rotor stands alone */
      assert_true(isnan(ball[i]) && isnan(psi[i]));
      assert_true(isnan(rot[i]) == (s->missing[i] == 2));
      if (s->missing[i] == 1) er = fmax(er, fabs(rot[i] - s->phi[i]));
      continue;
    }
    er = fmax(er, fabs(rot[i] - s->phi[i]));
    eb = fmax(eb, fabs(ball[i] - s->phi[i] - s->psi[i]));
    ep = fmax(ep, fabs(psi[i] - s->psi[i]));
  }
  /* Each measured angle carries one sigma of noise; psi the difference of two. */
  if (er > 5 * SIGMA || eb > 5 * SIGMA || ep > 5 * sqrt(2.0) * SIGMA)
    print_error("max errors: rotor %g, ball %g, psi %g rad\n", er, eb, ep);
  assert_true(er <= 5 * SIGMA);
  assert_true(eb <= 5 * SIGMA);
  assert_true(ep <= 5 * sqrt(2.0) * SIGMA);
}

static void unwrap_case(double w_nom, uint64_t seed) {
  synth *s = calloc(1, sizeof *s);
  assert_non_null(s);
  make_synth(s, w_nom, seed);
  /* The data must defeat naive unwrapping: some step turns more than pi. */
  double maxstep = 0;
  for (size_t i = 1; i < s->n; i++) maxstep = fmax(maxstep, s->phi[i] - s->phi[i - 1]);
  assert_true(maxstep > M_PI);

  ab_ctx *ctx = ab_ctx_create();
  const char *keys[] = {"fps"}, *vals[] = {"25"};
  ab_frames f = {.n = s->n, .t = s->t, .rotor_angle = s->rot, .ball_angle = s->ball,
                 .n_meta = 1, .meta_keys = keys, .meta_values = vals};
  ab_recording *r = NULL;
  int rc = ab_recording_from_frames(ctx, &f, "synthetic", &r);
  if (rc) print_error("%s\n", ab_ctx_errmsg(ctx));
  assert_int_equal(rc, AB_OK);
  check_against_truth(s, r);
  ab_recording_destroy(r);

  /* The same through a file (6 decimals: 5e-7 rad rounding). */
  const char *path = tmp_path("synthetic.csv");
  assert_int_equal(ab_recording_write(ctx, path, &f), AB_OK);
  rc = ab_recording_load(ctx, path, &r);
  if (rc) print_error("%s\n", ab_ctx_errmsg(ctx));
  assert_int_equal(rc, AB_OK);
  check_against_truth(s, r);
  ab_recording_destroy(r);
  ab_ctx_destroy(ctx);
  free(s);
}

static void test_unwrap_70(void **state) {
  (void)state;
  for (uint64_t seed = 1; seed <= 5; seed++) unwrap_case(70.0, seed);
}

static void test_unwrap_100(void **state) {
  (void)state;
  for (uint64_t seed = 11; seed <= 15; seed++) unwrap_case(100.0, seed);
}

/* A recording that starts at speed: the first step has no prediction. */
static void test_unwrap_starts_spinning(void **state) {
  (void)state;
  double t[40], rot[40], ball[40];
  for (int i = 0; i < 40; i++) {
    t[i] = i / 25.0;
    rot[i] = wrap(1.0 + 100.0 * t[i]);
    ball[i] = wrap(1.0 + 100.0 * t[i] + 2.0 - 0.5 * t[i]);
  }
  ab_ctx *ctx = ab_ctx_create();
  ab_frames f = {.n = 40, .t = t, .rotor_angle = rot, .ball_angle = ball};
  ab_recording *r = NULL;
  assert_int_equal(ab_recording_from_frames(ctx, &f, "spin", &r), AB_OK);
  const double *u = ab_recording_rotor_angle(r), *p = ab_recording_psi(r);
  for (int i = 0; i < 40; i++) {
    assert_true(fabs(u[i] - (1.0 + 100.0 * t[i])) < 1e-9);
    assert_true(fabs(p[i] - (2.0 - 0.5 * t[i])) < 1e-9);
  }
  ab_recording_destroy(r);
  ab_ctx_destroy(ctx);
}

/* ---- round trip and format details -------------------------------------- */

static void test_round_trip(void **state) {
  (void)state;
  enum { N = 6 };
  double t[N], rot[N], ball[N], rs[N], bs[N], x[N], y[N];
  for (int i = 0; i < N; i++) {
    t[i] = 0.04 * i;
    rot[i] = 0.5 * t[i];
    ball[i] = rot[i] + 1.0;
    rs[i] = 0.5;
    bs[i] = 0.5 + 1e-3 * i;
    x[i] = 1.234567e-5 * i;
    y[i] = -2e-6;
  }
  ball[3] = NAN;
  bs[4] = NAN;
  const char *keys[] = {"fps", "fluid_density_kg_m3", "made by", "fps"};
  const char *vals[] = {"25", "760", "test: round trip", "30"};
  ab_frames f = {.n = N, .t = t, .rotor_angle = rot, .ball_angle = ball, .rotor_speed = rs,
                 .ball_speed = bs, .x = x, .y = y, .n_meta = 4, .meta_keys = keys, .meta_values = vals};
  ab_ctx *ctx = ab_ctx_create();
  const char *path = tmp_path("round.csv");
  assert_int_equal(ab_recording_write(ctx, path, &f), AB_OK);

  char text[2048] = {0};
  FILE *fp = fopen(path, "rb");
  assert_non_null(fp);
  assert_true(fread(text, 1, sizeof text - 1, fp) > 0);
  fclose(fp);
  assert_non_null(strstr(text, "# abb-recording v1\n# fps: 25\n# fluid_density_kg_m3: 760\n"));
  assert_non_null(strstr(text, "\nt_s,rotor_angle_rad,ball_angle_rad,rotor_speed_rad_s,"
                               "ball_speed_rad_s,x_m,y_m\n"
                               "0.000000,0.000000,1.000000,0.5,0.5,0,-2e-06\n"));
  assert_non_null(strstr(text, "\n0.120000,0.060000,nan,"));

  ab_recording *r = NULL;
  assert_int_equal(ab_recording_load(ctx, path, &r), AB_OK);
  assert_int_equal(ab_recording_n_frames(r), N);
  assert_int_equal(ab_recording_n_meta(r), 4);
  for (size_t i = 0; i < 4; i++) {
    assert_string_equal(ab_recording_meta_key(r, i), keys[i]);
    assert_string_equal(ab_recording_meta_value(r, i), vals[i]);
  }
  assert_string_equal(ab_recording_meta(r, "fps"), "25"); /* the first one */
  assert_null(ab_recording_meta(r, "nope"));
  assert_null(ab_recording_meta_key(r, 4));
  const double *rt = ab_recording_time(r), *rr = ab_recording_rotor_angle(r),
               *rb = ab_recording_ball_angle(r), *rp = ab_recording_psi(r);
  const double *in[4] = {rs, bs, x, y};
  const char *names[4] = {"rotor_speed_rad_s", "ball_speed_rad_s", "x_m", "y_m"};
  for (int i = 0; i < N; i++) {
    assert_true(fabs(rt[i] - t[i]) < 1e-9);
    if (i == 3) { /* the ball was missing: no psi, the rotor is still there */
      assert_true(isnan(rb[i]) && isnan(rp[i]) && fabs(rr[i] - rot[i]) < 1e-6);
      continue;
    }
    assert_true(fabs(rr[i] - rot[i]) < 1e-6);
    assert_true(fabs(rb[i] - ball[i]) < 1e-6);
    assert_true(fabs(rp[i] - 1.0) < 1e-6);
  }
  for (int c = 0; c < 4; c++) {
    const double *col = ab_recording_column(r, names[c]);
    assert_non_null(col);
    for (int i = 0; i < N; i++) {
      if (isnan(in[c][i])) assert_true(isnan(col[i]));
      else assert_true(fabs(col[i] - in[c][i]) <= 1e-5 * fabs(in[c][i]) + 1e-300);
    }
  }
  assert_ptr_equal(ab_recording_column(r, "psi_rad"), rp);
  assert_null(ab_recording_column(r, "note_x"));
  ab_recording_destroy(r);

  /* Without optional columns they come back absent. */
  ab_frames g = {.n = N, .t = t, .rotor_angle = rot, .ball_angle = ball};
  assert_int_equal(ab_recording_write(ctx, path, &g), AB_OK);
  assert_int_equal(ab_recording_load(ctx, path, &r), AB_OK);
  assert_null(ab_recording_column(r, "x_m"));
  assert_int_equal(ab_recording_n_meta(r), 0);
  ab_recording_destroy(r);
  ab_ctx_destroy(ctx);
}

/* What a camera tool may produce: BOM, CRLF, blank lines, free comments,
 * note_ columns with quoted text, NaN, empty optional fields, spaces. */
static void test_lenient_format(void **state) {
  (void)state;
  const char *text =
      "\xEF\xBB\xBF# abb-recording v1\r\n"
      "# fps: 25\r\n"
      "# a free comment without a key\r\n"
      "\r\n"
      "note_who, t_s ,rotor_angle_rad,ball_angle_rad,x_m\r\n"
      "\"cam, left\",0.00,0.0,3.0,1e-4\r\n"
      "\r\n"
      "b,0.04,0.1,NaN,\r\n"
      "c,0.08,0.2,3.2,2e-4";
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = NULL;
  int rc = ab_recording_load(ctx, write_tmp("lenient.csv", text), &r);
  if (rc) print_error("%s\n", ab_ctx_errmsg(ctx));
  assert_int_equal(rc, AB_OK);
  assert_int_equal(ab_recording_n_frames(r), 3);
  assert_int_equal(ab_recording_n_meta(r), 1);
  assert_string_equal(ab_recording_meta(r, "fps"), "25");
  assert_true(isnan(ab_recording_psi(r)[1]) && fabs(ab_recording_rotor_angle(r)[1] - 0.1) < 1e-12);
  assert_true(fabs(ab_recording_psi(r)[2] - 3.0) < 1e-12);
  assert_true(isnan(ab_recording_column(r, "x_m")[1]));
  assert_null(ab_recording_column(r, "rotor_speed_rad_s"));
  ab_recording_destroy(r);
  ab_ctx_destroy(ctx);
}

/* ---- malformed files ------------------------------------------------------ */

#define HEAD "# abb-recording v1\n# fps: 25\nt_s,rotor_angle_rad,ball_angle_rad\n"

static void test_bad_first_line(void **state) {
  (void)state;
  expect_bad("first1.csv", "t_s,rotor_angle_rad,ball_angle_rad\n0,0,0\n", AB_ERR_RECORDING, 1,
             "abb-recording v1");
  expect_bad("first2.csv", "# abb-recording v2\n" HEAD, AB_ERR_RECORDING, 1, NULL);
  expect_bad("empty.csv", "", AB_ERR_RECORDING, 1, "empty");
}

static void test_bad_header(void **state) {
  (void)state;
  expect_bad("nohead.csv", "# abb-recording v1\n# fps: 25\n0.00,0.1,0.2\n0.04,0.2,0.3\n",
             AB_ERR_RECORDING, 3, "no header");
  expect_bad("nohead2.csv", "# abb-recording v1\n# fps: 25\n", AB_ERR_RECORDING, 2, "no header");
  expect_bad("unknown.csv", "# abb-recording v1\nt_s,rotor_angle_rad,ball_angle_rad,foo\n0,0,0,1\n",
             AB_ERR_RECORDING, 2, "unknown column 'foo'");
  expect_bad("lacks.csv", "# abb-recording v1\n\nt_s,rotor_angle_rad\n0,0\n", AB_ERR_RECORDING, 3,
             "'ball_angle_rad'");
  expect_bad("twice.csv", "# abb-recording v1\nt_s,rotor_angle_rad,ball_angle_rad,t_s\n",
             AB_ERR_RECORDING, 2, "twice");
  expect_bad("noframes.csv", HEAD "\n", AB_ERR_RECORDING, 3, "no frames");
}

static void test_bad_values(void **state) {
  (void)state;
  expect_bad("time.csv", HEAD "3.00,0.1,3.0\n3.04,0.2,3.1\n3.08,0.3,3.2\n3.04,0.4,3.3\n",
             AB_ERR_RECORDING, 7, "t_s not increasing (3.04 after 3.08)");
  expect_bad("same-time.csv", HEAD "0,0,0\n0,0,0\n", AB_ERR_RECORDING, 5, "not increasing");
  expect_bad("text.csv", HEAD "0.00,0.0,3.0\n0.04,0.1,abc\n", AB_ERR_RECORDING, 5,
             "column 'ball_angle_rad': 'abc' is not a number");
  expect_bad("inf.csv", HEAD "0.00,inf,3.0\n", AB_ERR_RECORDING, 4, "'inf' is not a number");
  expect_bad("notime.csv", HEAD "0.00,0.0,3.0\n,0.1,3.0\n", AB_ERR_RECORDING, 5, "column 't_s'");
  expect_bad("fields.csv", HEAD "0.00,0.0,3.0\n0.04,0.1\n", AB_ERR_RECORDING, 5, "2 fields");
  expect_bad("fields2.csv", HEAD "0.00,0.0,3.0,7\n", AB_ERR_RECORDING, 4, "4 fields");
  expect_bad("quote.csv", HEAD "0.00,0.0,3\"0\n", AB_ERR_RECORDING, 4, "malformed CSV");
  expect_bad("comment.csv", HEAD "0.00,0.0,3.0\n# fps: 30\n", AB_ERR_RECORDING, 5, "comment");
  expect_bad("fps.csv", "# abb-recording v1\n# fps: -25\nt_s,rotor_angle_rad,ball_angle_rad\n",
             AB_ERR_RECORDING, 2, "'fps'");
  expect_bad("fps2.csv", "# abb-recording v1\n# note: x\n# fps: fast\n", AB_ERR_RECORDING, 3,
             "'fast' is not a positive number");
}

/* 30 frames at 70 rad/s from line 4 on, psi = 2 rad; frame K altered. */
static char *fast_file(int still, int ball_jump, int k) {
  ab_buf b = {0};
  assert_int_equal(ab_buf_printf(&b, HEAD), AB_OK);
  double prev = 0;
  for (int i = 0; i < 30; i++) {
    double t = i / 25.0, phi = wrap(70.0 * t), ball = wrap(70.0 * t + 2.0);
    if (i == k && still) phi = prev, ball = wrap(phi + 2.0);
    if (i == k && ball_jump) ball = wrap(ball + 3.0);
    assert_int_equal(ab_buf_printf(&b, "%.4f,%.6f,%.6f\n", t, phi, ball), AB_OK);
    prev = phi;
  }
  return b.p;
}

static void test_bad_unwrap(void **state) {
  (void)state;
  char *ok = fast_file(0, 0, -1);
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = NULL;
  assert_int_equal(ab_recording_load(ctx, write_tmp("fast.csv", ok), &r), AB_OK);
  assert_true(fabs(ab_recording_rotor_angle(r)[29] - 70.0 * 29 / 25.0) < 1e-5);
  ab_recording_destroy(r);
  ab_ctx_destroy(ctx);
  free(ok);

  char *still = fast_file(1, 0, 12); /* frame 12 is line 16 */
  expect_bad("still.csv", still, AB_ERR_RECORDING, 16, "rotor angle jump cannot be unwrapped");
  free(still);
  char *jump = fast_file(0, 1, 20); /* frame 20 is line 24 */
  expect_bad("jump.csv", jump, AB_ERR_RECORDING, 24, "ball angle jump cannot be unwrapped");
  free(jump);
}

static void test_missing_file(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = NULL;
  assert_int_equal(ab_recording_load(ctx, tmp_path("no-such-file.csv"), &r), AB_ERR_IO);
  assert_null(r);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "no-such-file.csv: "));
  assert_int_equal(ab_recording_load(ctx, NULL, &r), AB_ERR_ARG);
  ab_ctx_destroy(ctx);
}

/* The committed examples for the command-line tests must stay bad. */
static void test_committed_bad_files(void **state) {
  (void)state;
  const char *src = getenv("AUTOBAL_SOURCE_DIR");
  char dir[512];
  snprintf(dir, sizeof dir, "%s/tests/data/bad-recordings", src ? src : ".");
  struct stat st;
  if (stat(dir, &st) != 0) skip();
  static const struct { const char *name; int line; const char *want; } files[] = {
      {"no-header.csv", 3, "no header"},
      {"time-not-increasing.csv", 7, "t_s not increasing (3.04 after 3.08)"},
      {"unknown-column.csv", 3, "unknown column 'ball_speed'"},
      {"text-in-number.csv", 5, "column 'ball_angle_rad': 'abc' is not a number"},
      {"unresolvable-jump.csv", 7, "rotor angle jump cannot be unwrapped"},
      {"wrong-field-count.csv", 5, "2 fields"},
      {"not-a-recording.csv", 1, "abb-recording v1"},
  };
  ab_ctx *ctx = ab_ctx_create();
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    char path[700], where[300];
    snprintf(path, sizeof path, "%s/%s", dir, files[i].name);
    snprintf(where, sizeof where, "%s:%d: ", files[i].name, files[i].line);
    ab_recording *r = NULL;
    int rc = ab_recording_load(ctx, path, &r);
    if (rc != AB_ERR_RECORDING || !strstr(ab_ctx_errmsg(ctx), where) ||
        !strstr(ab_ctx_errmsg(ctx), files[i].want))
      print_error("%s: rc %d, '%s'\n", files[i].name, rc, ab_ctx_errmsg(ctx));
    assert_int_equal(rc, AB_ERR_RECORDING);
    assert_non_null(strstr(ab_ctx_errmsg(ctx), where));
    assert_non_null(strstr(ab_ctx_errmsg(ctx), files[i].want));
  }
  ab_ctx_destroy(ctx);
}

/* ---- frames in memory and writing ----------------------------------------- */

static void test_from_frames_errors(void **state) {
  (void)state;
  double t[4] = {0, 0.04, 0.04, 0.12}, a[4] = {0, 0, 0, 0}, b[4] = {1, 1, 1, 1};
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = NULL;
  ab_frames f = {.n = 4, .t = t, .rotor_angle = a, .ball_angle = b};
  assert_int_equal(ab_recording_from_frames(ctx, &f, "cam", &r), AB_ERR_RECORDING);
  assert_null(r);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "cam:frame 2: t_s not increasing"));
  t[2] = 0.08;
  b[3] = 4.5; /* psi jumps by 3.5 rad: off by 2.78 on the other branch */
  assert_int_equal(ab_recording_from_frames(ctx, &f, "cam", &r), AB_ERR_RECORDING);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "cam:frame 3: ball angle jump"));
  b[3] = 1;
  const char *k[] = {"fps"}, *v[] = {"0"};
  f.n_meta = 1, f.meta_keys = k, f.meta_values = v;
  assert_int_equal(ab_recording_from_frames(ctx, &f, NULL, &r), AB_ERR_RECORDING);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "frames: metadata 0"));
  f.n_meta = 0;
  assert_int_equal(ab_recording_from_frames(ctx, &f, "cam", &r), AB_OK);
  ab_recording_destroy(r);
  f.n = 0;
  assert_int_equal(ab_recording_from_frames(ctx, &f, "cam", &r), AB_ERR_RECORDING);
  f.ball_angle = NULL;
  assert_int_equal(ab_recording_from_frames(ctx, &f, "cam", &r), AB_ERR_ARG);
  ab_recording_destroy(NULL);
  assert_int_equal(ab_recording_n_frames(NULL), 0);
  ab_ctx_destroy(ctx);
}

static void test_write_errors(void **state) {
  (void)state;
  double t[3] = {0, 1e-7, 1}, a[3] = {0, 0, 0};
  ab_ctx *ctx = ab_ctx_create();
  ab_frames f = {.n = 3, .t = t, .rotor_angle = a, .ball_angle = a};
  const char *path = tmp_path("w.csv");
  assert_int_equal(ab_recording_write(ctx, path, &f), AB_ERR_ARG); /* equal after rounding */
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "frame 1"));
  t[1] = 0.5;
  const char *k[] = {"bad\nkey"}, *v[] = {"x"};
  f.n_meta = 1, f.meta_keys = k, f.meta_values = v;
  assert_int_equal(ab_recording_write(ctx, path, &f), AB_ERR_ARG);
  f.n_meta = 0;
  a[2] = INFINITY;
  assert_int_equal(ab_recording_write(ctx, path, &f), AB_ERR_ARG);
  a[2] = 0;
  assert_int_equal(ab_recording_write(ctx, tmp_path("no-dir/w.csv"), &f), AB_ERR_IO);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "no-dir/w.csv: "));
  assert_int_equal(ab_recording_write(ctx, path, &f), AB_OK);
  ab_ctx_destroy(ctx);
}

/* ---- atomic files and ab_buf ----------------------------------------------- */

/* ---- several balls -------------------------------------------------------- */

/* Two balls in one race, both slipping back 21 turns as in make_synth, 1.42
 * rad apart (pi -+ 0.71 once balanced). Ball 1 is occluded for 0.5 s at 8 s;
 * at 15 s the tracker swaps the balls for 0.2 s, which it reports as NAN for
 * both; 2 % of frames lose the rotor. Each ball is unwrapped on its own, so
 * ball 0 keeps the frames where only ball 1 is missing. */
static void test_two_balls_unwrap(void **state) {
  (void)state;
  enum { N = 625 };
  static double t[N], rot[N], b0[N], b1[N], phi[N], psi0[N], psi1[N];
  rng_state = 7;
  for (int i = 0; i < N; i++) {
    t[i] = i / 25.0;
    phi[i] = true_phi(t[i], 70.0);
    psi0[i] = true_psi(t[i]);
    psi1[i] = psi0[i] - 1.42; /* both start inside (-pi, pi]: the branch of the first frame */
    rot[i] = wrap(phi[i] + SIGMA * gauss());
    b0[i] = wrap(phi[i] + psi0[i] + SIGMA * gauss());
    b1[i] = wrap(phi[i] + psi1[i] + SIGMA * gauss());
    if (t[i] >= 8.0 && t[i] < 8.5) b1[i] = NAN;
    if (t[i] >= 15.0 && t[i] < 15.2) b0[i] = b1[i] = NAN;
    if (uniform() < 0.02) rot[i] = NAN;
  }
  ab_frames f = {.n = N, .t = t, .rotor_angle = rot, .ball_angle = b0, .n_balls = 2};
  f.more_ball_angle[1] = b1;
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = NULL;
  int rc = ab_recording_from_frames(ctx, &f, "two", &r);
  if (rc) print_error("%s\n", ab_ctx_errmsg(ctx));
  assert_int_equal(rc, AB_OK);
  assert_int_equal(ab_recording_n_balls(r), 2);
  assert_ptr_equal(ab_recording_psi_of(r, 0), ab_recording_psi(r));
  assert_ptr_equal(ab_recording_ball_angle_of(r, 0), ab_recording_ball_angle(r));
  assert_ptr_equal(ab_recording_column(r, "ball1_angle_rad"), ab_recording_ball_angle_of(r, 1));
  assert_null(ab_recording_psi_of(r, 2));
  assert_null(ab_recording_psi_of(r, -1));
  assert_null(ab_recording_ball_speed_of(r, 1));
  const double *ro = ab_recording_rotor_angle(r), *p[2] = {ab_recording_psi_of(r, 0), ab_recording_psi_of(r, 1)};
  const double *ba[2] = {ab_recording_ball_angle_of(r, 0), ab_recording_ball_angle_of(r, 1)};
  const double *truth[2] = {psi0, psi1}, *raw[2] = {b0, b1};
  double worst = 0;
  for (int i = 0; i < N; i++) {
    assert_true(isnan(ro[i]) == isnan(rot[i]));
    for (int b = 0; b < 2; b++) {
      int missing = isnan(rot[i]) || isnan(raw[b][i]);
      assert_true(isnan(p[b][i]) == missing);
      assert_true(isnan(ba[b][i]) == missing);
      if (missing) continue;
      worst = fmax(worst, fabs(p[b][i] - truth[b][i]));
      assert_true(fabs(ba[b][i] - ro[i] - p[b][i]) < 1e-9);
    }
  }
  if (worst > 5 * sqrt(2.0) * SIGMA) print_error("worst psi error %g rad\n", worst);
  assert_true(worst <= 5 * sqrt(2.0) * SIGMA);
  /* The balls stay 1.42 rad apart through 21 turns of slip: not a turn off. */
  for (int i = 0; i < N; i++)
    if (!isnan(p[0][i]) && !isnan(p[1][i])) assert_true(fabs(p[0][i] - p[1][i] - 1.42) < 0.05);
  ab_recording_destroy(r);

  /* A jump of ball 1 alone is reported as ball 1's. */
  double keep = b1[300];
  b1[300] = wrap(b1[300] + 3.0);
  assert_int_equal(ab_recording_from_frames(ctx, &f, "two", &r), AB_ERR_RECORDING);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "two:frame 300: ball 1 angle jump"));
  b1[300] = keep;
  ab_ctx_destroy(ctx);
}

/* Three balls with speed columns through a file: the header names every
 * column, and every value comes back. */
static void test_three_balls_round_trip(void **state) {
  (void)state;
  enum { N = 30 };
  double t[N], rot[N], b[3][N], s[3][N];
  for (int i = 0; i < N; i++) {
    t[i] = i / 25.0;
    rot[i] = wrap(2.0 * t[i]);
    for (int k = 0; k < 3; k++) b[k][i] = wrap(2.0 * t[i] + 1.0 + k - 0.1 * t[i]), s[k][i] = 1.9 + 0.01 * k;
  }
  b[2][5] = NAN;
  ab_frames f = {.n = N, .t = t, .rotor_angle = rot, .ball_angle = b[0], .ball_speed = s[0], .n_balls = 3};
  f.more_ball_angle[1] = b[1], f.more_ball_angle[2] = b[2];
  f.more_ball_speed[2] = s[2]; /* ball 1 without a speed column */
  ab_ctx *ctx = ab_ctx_create();
  const char *path = tmp_path("three.csv");
  assert_int_equal(ab_recording_write(ctx, path, &f), AB_OK);
  char line[256] = "";
  FILE *in = fopen(path, "r");
  assert_non_null(fgets(line, sizeof line, in) && fgets(line, sizeof line, in));
  fclose(in);
  assert_string_equal(line, "t_s,rotor_angle_rad,ball_angle_rad,ball1_angle_rad,ball2_angle_rad,"
                            "ball_speed_rad_s,ball2_speed_rad_s\n");
  ab_recording *r = NULL;
  int rc = ab_recording_load(ctx, path, &r);
  if (rc) print_error("%s\n", ab_ctx_errmsg(ctx));
  assert_int_equal(rc, AB_OK);
  assert_int_equal(ab_recording_n_balls(r), 3);
  assert_null(ab_recording_ball_speed_of(r, 1));
  for (int k = 0; k < 3; k++) {
    const double *psi = ab_recording_psi_of(r, k), *sp = ab_recording_ball_speed_of(r, k);
    for (int i = 0; i < N; i++) {
      if (k == 2 && i == 5) {
        assert_true(isnan(psi[i]));
        continue;
      }
      assert_true(fabs(psi[i] - (1.0 + k - 0.1 * t[i])) < 1e-5);
      if (sp) assert_true(fabs(sp[i] - s[k][i]) < 1e-5);
    }
  }
  ab_recording_destroy(r);
  ab_ctx_destroy(ctx);
}

/* n_balls 0 means one ball; a declared ball without its angles, or more
 * balls than AB_MAX_BALLS, is the caller's error. */
static void test_ball_arguments(void **state) {
  (void)state;
  double t[12], a[12];
  for (int i = 0; i < 12; i++) t[i] = i * 0.04, a[i] = 0.1 * i;
  ab_frames f = {.n = 12, .t = t, .rotor_angle = a, .ball_angle = a};
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = NULL;
  assert_int_equal(ab_recording_from_frames(ctx, &f, "one", &r), AB_OK);
  assert_int_equal(ab_recording_n_balls(r), 1);
  ab_recording_destroy(r);
  f.n_balls = 2;
  assert_int_equal(ab_recording_from_frames(ctx, &f, "two", &r), AB_ERR_ARG);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "ball 1 has no angles"));
  assert_int_equal(ab_recording_write(ctx, tmp_path("x.csv"), &f), AB_ERR_ARG);
  f.n_balls = AB_MAX_BALLS + 1;
  assert_int_equal(ab_recording_from_frames(ctx, &f, "many", &r), AB_ERR_ARG);
  assert_null(r);
  assert_int_equal(ab_recording_n_balls(NULL), 0);
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_lenient_format),
      cmocka_unit_test(test_unwrap_70),
      cmocka_unit_test(test_unwrap_100),
      cmocka_unit_test(test_unwrap_starts_spinning),
      cmocka_unit_test(test_bad_first_line),
      cmocka_unit_test(test_bad_header),
      cmocka_unit_test(test_bad_values),
      cmocka_unit_test(test_bad_unwrap),
      cmocka_unit_test(test_missing_file),
      cmocka_unit_test(test_committed_bad_files),
      cmocka_unit_test(test_from_frames_errors),
      cmocka_unit_test(test_write_errors),
      cmocka_unit_test(test_two_balls_unwrap),
      cmocka_unit_test(test_three_balls_round_trip),
      cmocka_unit_test(test_ball_arguments),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
