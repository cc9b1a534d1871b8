/* test_video_io.c -- encoding, decoding, and every kind of bad video.
 *
 * Round trip: grey levels and timestamps survive FFV1 (lossless up to the
 * RGB -> limited-range luma conversion, 16 + 219 g / 255). A failed write
 * leaves neither the file nor a temporary. Bad input gives a clear error
 * naming the file (and the frame): not a video, empty, truncated, no
 * circle to track (a flat grey picture, a square), a wrong ball count.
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
#include "video/draw.h"
#include "video/track.h"
#include "video/video_io.h"

static char tmpdir[256];

static int group_setup(void **state) {
  (void)state;
  vid_quiet_ffmpeg();
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_video_io.XXXXXX");
  return mkdtemp(tmpdir) ? 0 : -1;
}

static int group_teardown(void **state) {
  (void)state;
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  return system(cmd) == 0 ? 0 : -1;
}

static const char *tmp_path(const char *name) {
  static char buf[4][600];
  static int k;
  char *p = buf[k++ % 4];
  snprintf(p, 600, "%s/%s", tmpdir, name);
  return p;
}

typedef void (*paint_fn)(uint8_t *argb, int w, int h, int frame);

static void paint_gradient(uint8_t *argb, int w, int h, int frame) {
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint32_t g = (uint32_t)((x * 255) / (w - 1) + frame) & 0xff;
      ((uint32_t *)argb)[y * w + x] = 0xff000000u | g << 16 | g << 8 | g;
    }
}

static void paint_flat(uint8_t *argb, int w, int h, int frame) {
  (void)frame;
  for (int i = 0; i < w * h; i++) ((uint32_t *)argb)[i] = 0xff808080u;
}

/* A dark square on a light table: a region, but no circle. */
static void paint_square(uint8_t *argb, int w, int h, int frame) {
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      int in = abs(x - w / 2) < w / 3 && abs(y - h / 2) < h / 3;
      uint32_t g = in ? 0x30 : 0xc0;
      if (in && abs(x - w / 2 - frame) < 4 && abs(y - h / 2) < 4) g = 0xff;
      ((uint32_t *)argb)[y * w + x] = 0xff000000u | g << 16 | g << 8 | g;
    }
}

static void write_video(const char *path, int w, int h, int frames, paint_fn paint) {
  ab_ctx *ctx = ab_ctx_create();
  vid_writer_opts o = {.width = w, .height = h, .fps = 25, .codec = VID_FFV1};
  vid_writer *wr;
  assert_int_equal(vid_writer_open(ctx, path, &o, &wr), AB_OK);
  uint8_t *img = malloc((size_t)4 * w * h);
  for (int i = 0; i < frames; i++) {
    paint(img, w, h, i);
    assert_int_equal(vid_writer_put(wr, img, 4 * w, i / 25.0), AB_OK);
  }
  assert_int_equal(vid_writer_finish(wr), AB_OK);
  vid_writer_destroy(wr);
  free(img);
  ab_ctx_destroy(ctx);
}

static void round_trip(void **state) {
  (void)state;
  const char *path = tmp_path("gradient.mkv");
  write_video(path, 64, 48, 10, paint_gradient);
  ab_ctx *ctx = ab_ctx_create();
  vid_reader *r;
  assert_int_equal(vid_reader_open(ctx, path, 1, &r), AB_OK);
  assert_int_equal(vid_reader_width(r), 64);
  assert_int_equal(vid_reader_height(r), 48);
  assert_true(fabs(vid_reader_fps(r) - 25) < 1e-9);
  assert_string_equal(vid_reader_codec(r), "ffv1");
  vid_frame f;
  int n = 0, got;
  while ((got = vid_reader_next(r, &f)) == 1) {
    assert_int_equal(f.index, n);
    assert_true(fabs(f.t_s - n / 25.0) < 1e-9);
    for (int x = 0; x < 64; x += 9) {
      double g = (double)(((x * 255) / 63 + n) & 0xff), luma = 16 + 219 * g / 255;
      assert_true(fabs(f.luma[20 * f.stride + x] - luma) <= 1.0);
    }
    n++;
  }
  assert_int_equal(got, 0);
  assert_int_equal(n, 10);
  vid_reader_destroy(r);
  ab_ctx_destroy(ctx);
}

/* Nothing but the finished file appears in the directory. */
static int count_entries(void) {
  DIR *d = opendir(tmpdir);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)))
    if (e->d_name[0] != '.' || (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))) n++;
  closedir(d);
  return n;
}

static void failed_write_leaves_nothing(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  int before = count_entries();
  vid_writer_opts o = {.width = 64, .height = 64, .fps = 25, .codec = VID_FFV1};
  vid_writer *w;
  assert_int_equal(vid_writer_open(ctx, tmp_path("abandoned.mkv"), &o, &w), AB_OK);
  uint8_t img[4 * 64 * 64] = {0};
  assert_int_equal(vid_writer_put(w, img, 4 * 64, 0), AB_OK);
  /* times must increase */
  assert_int_equal(vid_writer_put(w, img, 4 * 64, 0), AB_ERR_ARG);
  vid_writer_destroy(w); /* never finished */
  assert_int_equal(count_entries(), before);
  o.width = 63;
  assert_int_equal(vid_writer_open(ctx, tmp_path("odd.mkv"), &o, &w), AB_ERR_ARG);
  o.width = 64;
  assert_int_equal(vid_writer_open(ctx, tmp_path("no-container.xyz"), &o, &w), AB_ERR_ARG);
  assert_int_equal(count_entries(), before);
  ab_ctx_destroy(ctx);
}

/* Track path and expect failure with code and every text in the message. */
static void expect_track_error(const char *path, int balls, int code, const char *t1, const char *t2) {
  ab_ctx *ctx = ab_ctx_create();
  vid_track_opts o;
  vid_track_opts_default(&o);
  o.n_balls = balls;
  vid_track_result r;
  int rc = vid_track_file(ctx, path, &o, &r);
  const char *msg = ab_ctx_errmsg(ctx);
  printf("  %s\n", msg);
  assert_int_equal(rc, code);
  const char *base = strrchr(path, '/') + 1;
  assert_non_null(strstr(msg, base));
  assert_non_null(strstr(msg, t1));
  if (t2) assert_non_null(strstr(msg, t2));
  ab_ctx_destroy(ctx);
}

static void write_rig_video(const char *path, int frames);

static void bad_files(void **state) {
  (void)state;
  const char *empty = tmp_path("empty.mkv");
  fclose(fopen(empty, "w"));
  expect_track_error(empty, 1, AB_ERR_PARSE, "empty", NULL);

  const char *text = tmp_path("text.mkv");
  FILE *f = fopen(text, "w");
  fputs("t_s,rotor_angle_rad,ball_angle_rad\n0,0,0\n", f);
  fclose(f);
  expect_track_error(text, 1, AB_ERR_PARSE, "not a video", NULL);

  expect_track_error(tmp_path("missing.mkv"), 1, AB_ERR_IO, "No such file", NULL);

  /* cut a good video short: the container's duration gives it away */
  const char *whole = tmp_path("whole.mkv"), *cut = tmp_path("cut.mkv");
  write_rig_video(whole, 50);
  struct stat st;
  stat(whole, &st);
  FILE *in = fopen(whole, "rb"), *out = fopen(cut, "wb");
  char *buf = malloc((size_t)st.st_size);
  size_t n = fread(buf, 1, (size_t)st.st_size, in);
  fwrite(buf, 1, n / 2, out);
  fclose(in);
  fclose(out);
  free(buf);
  expect_track_error(cut, 1, AB_ERR_PARSE, "truncated", "frame");
}

static void nothing_to_track(void **state) {
  (void)state;
  const char *flat = tmp_path("flat.mkv"), *square = tmp_path("square.mkv");
  write_video(flat, 96, 96, 5, paint_flat);
  write_video(square, 96, 96, 5, paint_square);
  expect_track_error(flat, 1, AB_ERR_PARSE, "frame 0", "no rotor disc");
  expect_track_error(square, 1, AB_ERR_PARSE, "frame 0", "no rotor disc");
}

/* A small rig (one ball) drawn directly, the marker turning. */
static void write_rig_video(const char *path, int frames) {
  ab_ctx *ctx = ab_ctx_create();
  vid_scene s = {.width = 160, .height = 160, .cx = 80, .cy = 80, .px_per_m = 1000,
                 .disc_r_px = 72, .race_r_px = 57, .race_half_px = 6, .marker_r_px = 31,
                 .marker_d_px = 6, .ball_d_px = 10, .n_balls = 1, .occluder_rad = NAN};
  vid_writer_opts o = {.width = 160, .height = 160, .fps = 25, .codec = VID_FFV1};
  vid_writer *w;
  assert_int_equal(vid_writer_open(ctx, path, &o, &w), AB_OK);
  uint8_t *img = malloc(4 * 160 * 160);
  for (int i = 0; i < frames; i++) {
    vid_pose p = {.rotor_rad = 0.3 + 0.1 * i, .ball_rad = {2.0 + 0.05 * i}};
    assert_int_equal(vid_draw_pose(ctx, &s, &p, img, 4 * 160), AB_OK);
    assert_int_equal(vid_writer_put(w, img, 4 * 160, i / 25.0), AB_OK);
  }
  assert_int_equal(vid_writer_finish(w), AB_OK);
  vid_writer_destroy(w);
  free(img);
  ab_ctx_destroy(ctx);
}

/* One ball drawn, two asked for: the count is checked. */
static void wrong_ball_count(void **state) {
  (void)state;
  const char *one = tmp_path("one-ball.mkv");
  write_rig_video(one, 3);
  expect_track_error(one, 2, AB_ERR_ARG, "frame 0: 1 ball", "--balls 2");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(round_trip),       cmocka_unit_test(failed_write_leaves_nothing),
      cmocka_unit_test(bad_files),        cmocka_unit_test(nothing_to_track),
      cmocka_unit_test(wrong_ball_count),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
