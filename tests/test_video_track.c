/* test_video_track.c -- video -> angles against a known truth.
 *
 * Videos of the reference rig and of the two-ball rig are rendered (cairo,
 * FFV1) from a fast run-up (20 rad/s^2 to 70 rad/s, so the 2.8 rad per
 * frame of nominal speed at 25 fps and the passage through the critical
 * speed are both in 6 s) and tracked; every ball and the marker are compared
 * with the simulation's angles at the frame times:
 *   - sharp frames: RMS error below 0.005 rad, nothing lost;
 *   - 4 ms motion blur and sensor noise sigma 4 grey levels: below 0.01 rad;
 *   - a dark bar over the race: frames with a ball under it are NAN, and
 *     the frames around are still found and right;
 *   - a video with irregular frame times: the recording keeps them.
 */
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
#include <unistd.h>

#include "autobal.h"
#include "video/render.h"
#include "video/track.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static char tmpdir[256];

static int group_setup(void **state) {
  (void)state;
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_video_track.XXXXXX");
  vid_quiet_ffmpeg();
  return mkdtemp(tmpdir) ? 0 : -1;
}

static int group_teardown(void **state) {
  (void)state;
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  return system(cmd) == 0 ? 0 : -1;
}

static const char *tmp_path(const char *name) {
  static char buf[600];
  snprintf(buf, sizeof buf, "%s/%s", tmpdir, name);
  return buf;
}

/* The reference design on a fast 6 s run-up, with extra settings. */
static ab_design *fast_design(ab_ctx *ctx, const char *const *sets) {
  const char *src = getenv("AUTOBAL_SOURCE_DIR");
  char path[600];
  snprintf(path, sizeof path, "%s/designs/lab-centrifuge.yaml", src ? src : ".");
  ab_design *d = NULL;
  assert_int_equal(ab_design_load(ctx, path, &d), AB_OK);
  assert_int_equal(ab_design_set_assignment(ctx, d, "drive.accel_rad_s2=20"), AB_OK);
  assert_int_equal(ab_design_set_assignment(ctx, d, "drive.end_s=6"), AB_OK);
  for (int i = 0; sets && sets[i]; i++) assert_int_equal(ab_design_set_assignment(ctx, d, sets[i]), AB_OK);
  assert_int_equal(ab_design_validate(ctx, d), AB_OK);
  return d;
}

typedef struct errors {
  double rms[1 + AB_MAX_BALLS]; /* rotor, balls */
  long lost[1 + AB_MAX_BALLS];
} errors;

static void compare(const vid_truth *tr, const vid_track_result *r, errors *e) {
  assert_int_equal(r->n, tr->n);
  for (int o = 0; o <= tr->n_balls; o++) {
    const double *truth = o ? tr->ball[o - 1] : tr->rotor, *got = o ? r->ball[o - 1] : r->rotor;
    double ss = 0;
    long n = 0;
    e->lost[o] = 0;
    for (size_t i = 0; i < tr->n; i++) {
      if (isnan(got[i])) {
        e->lost[o]++;
        continue;
      }
      double d = remainder(got[i] - truth[i], 2 * M_PI);
      ss += d * d, n++;
    }
    e->rms[o] = n ? sqrt(ss / n) : INFINITY;
  }
}

/* Render, track, compare. */
static void run(const char *const *sets, int n_balls, double exposure_s, double noise, errors *e) {
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = fast_design(ctx, sets);
  vid_render_opts ro = {.width = 320, .height = 320, .fps = 25, .codec = VID_FFV1,
                        .exposure_s = exposure_s, .noise_grey = noise, .seed = 3,
                        .occluder_rad = NAN};
  vid_truth tr;
  const char *video = tmp_path("v.mkv");
  assert_int_equal(vid_render(ctx, d, &ro, video, &tr), AB_OK);
  vid_track_opts to;
  vid_track_opts_default(&to);
  to.n_balls = n_balls;
  to.threads = 1;
  vid_track_result r;
  int rc = vid_track_file(ctx, video, &to, &r);
  if (rc) fprintf(stderr, "%s\n", ab_ctx_errmsg(ctx));
  assert_int_equal(rc, AB_OK);
  /* the circles found are the drawn ones */
  assert_true(fabs(r.race_r_px - tr.scene.race_r_px) < 1.0);
  assert_true(fabs(r.rim.r - tr.scene.disc_r_px) < 0.5);
  compare(&tr, &r, e);
  for (int o = 0; o <= n_balls; o++)
    printf("  %s %d: RMS %.5f rad, lost %ld of %zu\n", o ? "ball" : "rotor", o ? o - 1 : 0, e->rms[o],
           e->lost[o], r.n);
  vid_track_result_free(&r);
  vid_truth_free(&tr);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

static void check(const errors *e, int n_balls, double limit) {
  for (int o = 0; o <= n_balls; o++) {
    assert_int_equal(e->lost[o], 0);
    assert_true(e->rms[o] < limit);
  }
}

static void reference_sharp(void **state) {
  (void)state;
  errors e;
  run(NULL, 1, 0, 0, &e);
  check(&e, 1, 0.005);
}

static void reference_blur_noise(void **state) {
  (void)state;
  errors e;
  run(NULL, 1, 0.004, 4, &e);
  check(&e, 1, 0.01);
}

static const char *const two_balls[] = {"ball.count=2", NULL};

static void two_balls_sharp(void **state) {
  (void)state;
  errors e;
  run(two_balls, 2, 0, 0, &e);
  check(&e, 2, 0.005);
}

static void two_balls_blur_noise(void **state) {
  (void)state;
  errors e;
  run(two_balls, 2, 0.004, 4, &e);
  check(&e, 2, 0.01);
}

/* A dark bar at 100 degrees over the race. A ball whose disc touches the
 * bar's strip is hidden or partly hidden: NAN. A ball clear of it by a ball
 * diameter plus the blur is found, and right. */
static void occluded_frames_are_nan(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = fast_design(ctx, NULL);
  vid_render_opts ro = {.width = 320, .height = 320, .fps = 25, .codec = VID_FFV1,
                        .occluder_rad = 100 * M_PI / 180};
  vid_truth tr;
  const char *video = tmp_path("occluded.mkv");
  assert_int_equal(vid_render(ctx, d, &ro, video, &tr), AB_OK);
  vid_track_opts to;
  vid_track_opts_default(&to);
  vid_track_result r;
  assert_int_equal(vid_track_file(ctx, video, &to, &r), AB_OK);
  assert_int_equal(r.n, tr.n);
  const vid_scene *s = &tr.scene;
  /* angular half-width of the bar plus a ball radius, on the race */
  double hidden = (0.5 * s->occluder_w_px + 0.5 * s->ball_d_px) / s->race_r_px;
  long under = 0, nan_under = 0, clear = 0, found_clear = 0, wrong = 0;
  for (size_t i = 0; i < tr.n; i++) {
    double off = fabs(remainder(tr.ball[0][i] - s->occluder_rad, 2 * M_PI));
    if (off < hidden) {
      under++;
      nan_under += isnan(r.ball[0][i]);
    } else if (off > hidden + s->ball_d_px / s->race_r_px) {
      clear++;
      if (!isnan(r.ball[0][i])) {
        found_clear++;
        wrong += fabs(remainder(r.ball[0][i] - tr.ball[0][i], 2 * M_PI)) > 0.01;
      }
    }
  }
  printf("  ball under the bar in %ld frames, NAN in %ld; clear in %ld, found in %ld, %ld off by > 0.01 rad\n",
         under, nan_under, clear, found_clear, wrong);
  assert_true(under >= 5); /* the run-up really takes the ball past the bar */
  assert_int_equal(nan_under, under);
  assert_int_equal(wrong, 0);
  assert_true(found_clear >= clear - 2); /* found again at once after the bar */
  vid_track_result_free(&r);
  vid_truth_free(&tr);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

/* Frames at irregular times (a variable frame rate): the tracked recording
 * keeps the video's timestamps, and the rotor is still followed at up to
 * 2.6 rad between frames. */
static void variable_frame_rate_kept(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = fast_design(ctx, NULL);
  vid_scene s;
  assert_int_equal(vid_scene_from_design(ctx, d, 240, 240, &s), AB_OK);
  const char *video = tmp_path("vfr.mkv");
  vid_writer_opts wo = {.width = 240, .height = 240, .fps = 25, .codec = VID_FFV1};
  vid_writer *w;
  assert_int_equal(vid_writer_open(ctx, video, &wo, &w), AB_OK);
  enum { N = 60 };
  double t[N], rotor[N];
  uint8_t *img = malloc(4 * 240 * 240);
  for (int i = 0; i < N; i++) {
    t[i] = i == 0 ? 0 : t[i - 1] + (i % 3 == 0 ? 0.060 : i % 3 == 1 ? 0.020 : 0.037);
    rotor[i] = 0.5 * 20 * t[i] * t[i]; /* 20 rad/s^2 from rest */
    vid_pose p = {.rotor_rad = rotor[i], .ball_rad = {M_PI + 0.3 * t[i]}};
    assert_int_equal(vid_draw_pose(ctx, &s, &p, img, 4 * 240), AB_OK);
    assert_int_equal(vid_writer_put(w, img, 4 * 240, t[i]), AB_OK);
  }
  assert_int_equal(vid_writer_finish(w), AB_OK);
  vid_writer_destroy(w);
  free(img);
  vid_track_opts to;
  vid_track_opts_default(&to);
  vid_track_result r;
  assert_int_equal(vid_track_file(ctx, video, &to, &r), AB_OK);
  assert_int_equal(r.n, N);
  for (int i = 0; i < N; i++) {
    assert_true(fabs(r.t[i] - t[i]) < 1e-6);
    assert_false(isnan(r.rotor[i]));
    assert_true(fabs(remainder(r.rotor[i] - rotor[i], 2 * M_PI)) < 0.005);
  }
  /* unwrapped: the rotor's total turn, not modulo 2 pi */
  assert_true(fabs((r.rotor[N - 1] - r.rotor[0]) - (rotor[N - 1] - rotor[0])) < 0.01);
  vid_track_result_free(&r);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(reference_sharp),         cmocka_unit_test(reference_blur_noise),
      cmocka_unit_test(two_balls_sharp),         cmocka_unit_test(two_balls_blur_noise),
      cmocka_unit_test(occluded_frames_are_nan), cmocka_unit_test(variable_frame_rate_kept),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
