/* bench_track.c -- tracking speed as a multiple of real time.
 * usage: bench_track [DESIGN] [seconds] [size] [noise] [crf]
 * Renders SECONDS (default 25) of the design's run-up at SIZE x SIZE
 * (default 640) and 25 fps, with 4 ms blur and NOISE (default 3 grey levels), as
 * FFV1 and as H.264 (quality CRF, default 18), then
 * tracks each with one decoder thread on one core and prints the wall and
 * CPU time, the share spent decoding, and video seconds per wall second. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, clock_gettime */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "autobal.h"
#include "video/render.h"
#include "video/track.h"
#include "video/video_io.h"

static double now(clockid_t c) {
  struct timespec t;
  clock_gettime(c, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Decoding alone, for the share of the time it takes. */
static double decode_only(ab_ctx *ctx, const char *path) {
  vid_reader *r;
  if (vid_reader_open(ctx, path, 1, &r)) return NAN;
  double t0 = now(CLOCK_PROCESS_CPUTIME_ID);
  vid_frame f;
  while (vid_reader_next(r, &f) == 1) {
  }
  double t = now(CLOCK_PROCESS_CPUTIME_ID) - t0;
  vid_reader_destroy(r);
  return t;
}

static int bench(ab_ctx *ctx, const char *path, const char *label, double video_s, int n_balls) {
  vid_track_opts o;
  vid_track_opts_default(&o);
  o.threads = 1;
  o.n_balls = n_balls;
  vid_track_result r;
  double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
  if (vid_track_file(ctx, path, &o, &r)) return -1;
  double wall = now(CLOCK_MONOTONIC) - w0, cpu = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
  double dec = decode_only(ctx, path);
  printf("%-6s %zu frames %dx%d: wall %.2f s, CPU %.2f s (decoding %.2f s = %.0f %%); "
         "%.1fx real time (wall), %.1fx (CPU); marker lost in %ld frames, ball in %ld\n",
         label, r.n, r.width, r.height, wall, cpu, dec, 100 * dec / cpu, video_s / wall,
         video_s / cpu, r.rotor_missing, r.ball_missing[0]);
  vid_track_result_free(&r);
  return 0;
}

int main(int argc, char **argv) {
  const char *design = argc > 1 ? argv[1] : "designs/lab-centrifuge.yaml";
  double seconds = argc > 2 ? atof(argv[2]) : 25;
  int size = argc > 3 ? atoi(argv[3]) : 640;
  double noise = argc > 4 ? atof(argv[4]) : 3;
  int crf = argc > 5 ? atoi(argv[5]) : 18;
  vid_quiet_ffmpeg();
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  char dir[] = "/tmp/bench_track.XXXXXX", path[2][600];
  if (!mkdtemp(dir)) return 1;
  int status = ab_design_load(ctx, design, &d);
  if (!status) status = ab_design_set_number(ctx, d, "drive.end_s", seconds);
  vid_render_opts ro = {.width = size, .height = size, .fps = 25, .exposure_s = 0.004,
                        .noise_grey = noise, .seed = 1, .crf = crf, .occluder_rad = NAN};
  const char *label[2] = {"ffv1", "h264"};
  for (int c = 0; c < 2 && !status; c++) {
    snprintf(path[c], sizeof path[c], "%s/run.%s", dir, c ? "mp4" : "mkv");
    ro.codec = c ? VID_H264 : VID_FFV1;
    vid_truth tr;
    double w0 = now(CLOCK_MONOTONIC);
    if ((status = vid_render(ctx, d, &ro, path[c], &tr))) break;
    printf("rendered %s: %zu frames in %.1f s (%d instants per frame)\n", path[c], tr.n,
           now(CLOCK_MONOTONIC) - w0, tr.subframes);
    status = bench(ctx, path[c], label[c], (double)tr.n / ro.fps, tr.n_balls);
    vid_truth_free(&tr);
    unlink(path[c]);
  }
  if (status) fprintf(stderr, "bench_track: %s\n", ab_ctx_errmsg(ctx));
  char tr_path[700];
  snprintf(tr_path, sizeof tr_path, "%s", dir);
  rmdir(tr_path);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return status ? 1 : 0;
}
