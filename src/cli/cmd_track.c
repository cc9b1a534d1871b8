/* cmd_track.c -- `autobal track VIDEO --out rec.csv`: rotor and ball angles
 * from a video of the rig filmed from above. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "cli.h"
#include "io/json.h"
#include "video/angles_out.h"
#include "video/debug_png.h"
#include "video/track.h"

static const char *help =
    "usage: autobal track VIDEO --out rec.csv [--balls N] [--center X,Y] [--race-radius PX]\n"
    "                     [--marker-radius PX] [--roi X,Y,W,H] [--debug-frames DIR]\n"
    "                     [--debug-count N] [--threads N] [--json]\n"
    "\n"
    "Follow the rotor's marker and every ball through VIDEO (anything FFmpeg decodes) and write\n"
    "the angles as a recording (docs/recording-format.md) that `autobal fit` and `diagnose` read. The rotor\n"
    "disc's rim is found in the first frame and refitted in every frame (the rotor whirls); the\n"
    "balls' circle and the marker's circle are found as the circles on which something bright\n"
    "stands out. On each circle the image is sampled and each object located as the centre of\n"
    "its bright run, to a fraction of a pixel, guided by its angle and speed in the frames\n"
    "before. Angles are counter-clockwise on the screen from the +x axis; balls are numbered\n"
    "counter-clockwise from the marker in the first frame. A frame where an object is not seen\n"
    "(hidden, partly hidden, next to something dark over the race) gives nan, never a guess.\n"
    "Times are the video's own timestamps (a variable frame rate is kept).\n"
    "  --balls N            balls on the race (default 1); the first frame must show N\n"
    "  --center X,Y         rotor centre in the first frame, pixels (default: found)\n"
    "  --race-radius PX     radius of the balls' circle (default: found)\n"
    "  --marker-radius PX   radius of the marker's circle (default: found)\n"
    "  --roi X,Y,W,H        track only this rectangle of each frame (pixels)\n"
    "  --debug-frames DIR   write annotated PNGs of frames spread over the video, and of the\n"
    "                       first frames where something was lost, to DIR\n"
    "  --debug-count N      how many spread frames (default 8)\n"
    "  --threads N          decoder threads (default 0: FFmpeg's choice)\n"
    "  --json               print a JSON summary (circles found, frames, missing per object,\n"
    "                       wall_time_s, realtime_factor)\n"
    "Progress goes to stderr when it is a terminal.\n";

typedef struct track_args {
  const char *out, *video;
  vid_track_opts o;
  int json;
} track_args;

/* "A,B[,C,D]" into n numbers. */
static int parse_list(const char *cmd, const char *option, const char *text, int n, double *v) {
  const char *p = text;
  for (int i = 0; i < n; i++) {
    char *end;
    v[i] = strtod(p, &end);
    if (end == p || (i + 1 < n ? *end != ',' : *end != '\0') || !isfinite(v[i]))
      return cli_usage(cmd, "%s: '%s' is not %d comma-separated numbers", option, text, n);
    p = end + 1;
  }
  return CLI_OK;
}

static int parse(int argc, char **argv, track_args *a) {
  const char *cmd = "track";
  static const struct option options[] = {
      {"out", required_argument, 0, 'o'},           {"balls", required_argument, 0, 'b'},
      {"center", required_argument, 0, 'c'},        {"race-radius", required_argument, 0, 'r'},
      {"marker-radius", required_argument, 0, 'm'}, {"roi", required_argument, 0, 'i'},
      {"debug-frames", required_argument, 0, 'd'},  {"debug-count", required_argument, 0, 'n'},
      {"threads", required_argument, 0, 't'},       {"json", no_argument, 0, 'j'},
      {"help", no_argument, 0, 'h'},                {0, 0, 0, 0}};
  optind = 1;
  int c;
  double balls = 1, count = 8, threads = 0, centre[2] = {0, 0}, roi[4] = {0, 0, 0, 0};
  while ((c = getopt_long(argc, argv, "", options, NULL)) != -1) {
    int bad = 0;
    switch (c) {
    case 'o': a->out = optarg; break;
    case 'b': bad = cli_number(cmd, "--balls", optarg, &balls); break;
    case 'c':
      if (!(bad = parse_list(cmd, "--center", optarg, 2, centre)))
        a->o.center_x = centre[0], a->o.center_y = centre[1];
      break;
    case 'r': bad = cli_number(cmd, "--race-radius", optarg, &a->o.race_r_px); break;
    case 'm': bad = cli_number(cmd, "--marker-radius", optarg, &a->o.marker_r_px); break;
    case 'i':
      if (!(bad = parse_list(cmd, "--roi", optarg, 4, roi)))
        a->o.roi_x = (int)roi[0], a->o.roi_y = (int)roi[1], a->o.roi_w = (int)roi[2], a->o.roi_h = (int)roi[3];
      break;
    case 'd': a->o.debug_dir = optarg; break;
    case 'n': bad = cli_number(cmd, "--debug-count", optarg, &count); break;
    case 't': bad = cli_number(cmd, "--threads", optarg, &threads); break;
    case 'j': a->json = 1; break;
    case 'h': fputs(help, stdout); return -1;
    default: return cli_usage(cmd, "unknown option");
    }
    if (bad) return CLI_USAGE;
  }
  if (optind != argc - 1) return cli_usage(cmd, "expected one VIDEO file");
  a->video = argv[optind];
  if (!a->out) return cli_usage(cmd, "--out is required");
  if (!(balls >= 1 && balls <= AB_MAX_BALLS && balls == floor(balls)))
    return cli_usage(cmd, "--balls must be an integer 1 .. %d", AB_MAX_BALLS);
  if (!(count >= 0 && count <= 1000)) return cli_usage(cmd, "--debug-count must be 0 .. 1000");
  if (!(threads >= 0 && threads <= 64)) return cli_usage(cmd, "--threads must be 0 .. 64");
  if (!(isnan(a->o.race_r_px) || a->o.race_r_px > 2)) return cli_usage(cmd, "--race-radius must be > 2 px");
  if (!(isnan(a->o.marker_r_px) || a->o.marker_r_px > 2)) return cli_usage(cmd, "--marker-radius must be > 2 px");
  if (a->o.roi_w < 0 || a->o.roi_h < 0 || a->o.roi_x < 0 || a->o.roi_y < 0)
    return cli_usage(cmd, "--roi needs X, Y >= 0 and W, H > 0");
  a->o.n_balls = (int)balls;
  a->o.debug_frames = (int)count;
  a->o.threads = (int)threads;
  return CLI_OK;
}

static void progress(void *user, long done, long total) {
  (void)user;
  if (done % 25 == 0) cli_progress("track: frame %ld of ~%ld", done, total);
}

static int write_recording(ab_ctx *ctx, const track_args *a, const vid_track_result *r,
                           const char *made_by) {
  vid_meta m = {0};
  if (r->fps > 0) vid_meta_add(&m, "fps", "%g", r->fps);
  vid_meta_add(&m, "source", "%s", a->video);
  vid_meta_add(&m, "made_by", "%s", made_by);
  vid_meta_add(&m, "video_codec", "%s", r->codec);
  vid_meta_add(&m, "video_size_px", "%dx%d", r->width, r->height);
  vid_meta_add(&m, "timestamps", "the video's presentation times from its first frame");
  vid_meta_add(&m, "angles", "counter-clockwise on the screen from +x, about the rim's centre in each frame");
  vid_meta_add(&m, "center_px", "%.3f,%.3f", r->rim.cx, r->rim.cy);
  vid_meta_add(&m, "rim_radius_px", "%.3f", r->rim.r);
  vid_meta_add(&m, "race_radius_px", "%.3f", r->race_r_px);
  vid_meta_add(&m, "marker_radius_px", "%.3f", r->marker_r_px);
  vid_meta_add(&m, "ball_diameter_px", "%.3f", r->ball_d_px);
  vid_meta_add(&m, "balls", "%d", r->n_balls);
  vid_meta_add(&m, "rotor_not_found_frames", "%ld", r->rotor_missing);
  char missing[256] = "";
  for (int k = 0; k < r->n_balls; k++)
    snprintf(missing + strlen(missing), sizeof missing - strlen(missing), "%s%ld", k ? "," : "",
             r->ball_missing[k]);
  vid_meta_add(&m, "ball_not_found_frames", "%s", missing);
  return vid_write_angles(ctx, a->out, r->n, r->t, r->rotor, r->n_balls, (double *const *)r->ball, &m);
}

static void print_json(const track_args *a, const vid_track_result *r, double wall_s) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  json_begin_object(&w, NULL);
  json_string(&w, "video", a->video);
  json_string(&w, "out", a->out);
  json_string(&w, "codec", r->codec);
  json_int(&w, "width", r->width);
  json_int(&w, "height", r->height);
  json_number(&w, "fps", r->fps);
  json_int(&w, "frames", (long)r->n);
  json_number(&w, "duration_s", r->n ? r->t[r->n - 1] - r->t[0] : 0);
  json_begin_array(&w, "center_px");
  json_number(&w, NULL, r->rim.cx);
  json_number(&w, NULL, r->rim.cy);
  json_end_array(&w);
  json_number(&w, "rim_radius_px", r->rim.r);
  json_number(&w, "race_radius_px", r->race_r_px);
  json_number(&w, "marker_radius_px", r->marker_r_px);
  json_number(&w, "ball_diameter_px", r->ball_d_px);
  json_int(&w, "balls", r->n_balls);
  json_int(&w, "rotor_not_found", r->rotor_missing);
  json_begin_array(&w, "ball_not_found");
  for (int k = 0; k < r->n_balls; k++) json_int(&w, NULL, r->ball_missing[k]);
  json_end_array(&w);
  json_int(&w, "rim_not_refitted", r->rim_lost);
  json_int(&w, "debug_frames_written", r->debug_written);
  json_number(&w, "wall_time_s", wall_s);
  double dur = r->n > 1 ? r->t[r->n - 1] - r->t[0] + (r->fps > 0 ? 1 / r->fps : 0) : 0;
  json_number(&w, "realtime_factor", wall_s > 0 ? dur / wall_s : NAN);
  json_end_object(&w);
  if (b.p) fputs(b.p, stdout);
  ab_buf_free(&b);
}

int cmd_track(int argc, char **argv) {
  const char *cmd = "track";
  track_args a = {0};
  vid_track_opts_default(&a.o);
  int rc = parse(argc, argv, &a);
  if (rc) return rc < 0 ? CLI_OK : rc;
  if (a.o.debug_dir && (rc = cli_make_dir(cmd, a.o.debug_dir))) return rc;
  a.o.progress = progress;
  vid_quiet_ffmpeg();
  char *line = cli_command_line(argc, argv);
  char made_by[4096];
  snprintf(made_by, sizeof made_by, "autobal %s", line ? line : cmd);

  double t0_s = ab_clock_s();
  ab_ctx *ctx = ab_ctx_create();
  vid_track_result r;
  rc = vid_track_file(ctx, a.video, &a.o, &r) == AB_OK ? CLI_OK : cli_report(ctx, cmd);
  cli_progress("%s", "");
  double t1_s = ab_clock_s();
  double wall = t1_s - t0_s;
  if (rc == CLI_OK && write_recording(ctx, &a, &r, made_by) != AB_OK) rc = cli_report(ctx, cmd);
  if (rc == CLI_OK && a.json) print_json(&a, &r, wall);
  else if (rc == CLI_OK) {
    printf("%s: %zu frames, rim centre (%.2f, %.2f) r %.2f px, race r %.2f px, marker r %.2f px\n",
           a.video, r.n, r.rim.cx, r.rim.cy, r.rim.r, r.race_r_px, r.marker_r_px);
    printf("  marker not found in %ld frames; balls not found:", r.rotor_missing);
    for (int k = 0; k < r.n_balls; k++) printf(" %ld", r.ball_missing[k]);
    printf("; %.2f s (%.1fx real time) -> %s\n", wall,
           r.n > 1 && wall > 0 ? (r.t[r.n - 1] - r.t[0]) / wall : 0.0, a.out);
  }
  vid_track_result_free(&r);
  free(line);
  ab_ctx_destroy(ctx);
  if (a.o.debug_dir) vid_debug_release_fonts();
  return rc;
}
