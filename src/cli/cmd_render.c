/* cmd_render.c -- `autobal render DESIGN --out run.mkv`: a test video of a
 * simulated run-up, with the true angles beside it. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "cli.h"
#include "io/json.h"
#include "video/angles_out.h"
#include "video/render.h"

static const char *help =
    "usage: autobal render DESIGN --out run.mkv [--truth FILE] [--fps 25] [--size 640x640]\n"
    "                      [--blur] [--exposure S] [--noise SIGMA] [--seed N] [--codec ffv1|h264]\n"
    "                      [--crf N] [--occluder DEG] [--set KEY=VALUE ...] [--json]\n"
    "\n"
    "Simulate DESIGN and film it from above: the dark rotor disc with a white marker at the\n"
    "unbalance, the race channel and every ball (one race of equal balls). The video is\n"
    "encoded with FFmpeg's libraries, the container following the file name (.mkv, .mp4,\n"
    ".nut). The true angles at each frame time (the middle of the exposure) are written as a\n"
    "recording (docs/recording-format.md) to --truth, by default the video's name with .truth.csv.\n"
    "Angles are counter-clockwise on the screen from the +x axis, as `autobal track` reads them.\n"
    "  --fps F          frames per second (default 25)\n"
    "  --size WxH       frame size in pixels, even (default 640x640)\n"
    "  --blur           motion blur over an exposure of 4 ms (1/250 s)\n"
    "  --exposure S     motion blur over an exposure of S seconds (< 1/fps)\n"
    "  --noise SIGMA    Gaussian sensor noise, sigma in 8-bit grey levels (default 0)\n"
    "  --seed N         noise seed (default 1)\n"
    "  --codec C        ffv1 (lossless, default) or h264 (libx264)\n"
    "  --crf N          H.264 quality, 0 (lossless) .. 51 (default 18)\n"
    "  --occluder DEG   a dark bar over the race at DEG degrees (balls under it are hidden)\n"
    "  --json           print a JSON summary (frames, subframes, video, truth, wall_time_s, ...)\n";

#define DEFAULT_EXPOSURE_S 0.004

typedef struct render_args {
  const char *out, *truth, *codec;
  vid_render_opts o;
  int json, blur;
  double seed, crf, occluder_deg, exposure;
  cli_sets sets;
} render_args;

static int parse_size(const char *cmd, const char *text, int *w, int *h) {
  char *end;
  long a = strtol(text, &end, 10), b = 0;
  if (*end == 'x' || *end == 'X') b = strtol(end + 1, &end, 10);
  if (*end || a < 16 || b < 16 || a > 8192 || b > 8192 || (a | b) & 1)
    return cli_usage(cmd, "--size: '%s' is not WxH with even sides of 16 .. 8192", text);
  *w = (int)a;
  *h = (int)b;
  return CLI_OK;
}

static int parse(int argc, char **argv, render_args *a) {
  const char *cmd = "render";
  static const struct option options[] = {
      {"out", required_argument, 0, 'o'},   {"truth", required_argument, 0, 't'},
      {"fps", required_argument, 0, 'f'},   {"size", required_argument, 0, 'z'},
      {"blur", no_argument, 0, 'b'},        {"exposure", required_argument, 0, 'e'},
      {"noise", required_argument, 0, 'n'}, {"seed", required_argument, 0, 'r'},
      {"codec", required_argument, 0, 'c'}, {"crf", required_argument, 0, 'q'},
      {"occluder", required_argument, 0, 'x'}, {"set", required_argument, 0, 's'},
      {"json", no_argument, 0, 'j'},        {"help", no_argument, 0, 'h'},
      {0, 0, 0, 0}};
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", options, NULL)) != -1) {
    int bad = 0;
    switch (c) {
    case 'o': a->out = optarg; break;
    case 't': a->truth = optarg; break;
    case 'f': bad = cli_number(cmd, "--fps", optarg, &a->o.fps); break;
    case 'z': bad = parse_size(cmd, optarg, &a->o.width, &a->o.height); break;
    case 'b': a->blur = 1; break;
    case 'e': bad = cli_number(cmd, "--exposure", optarg, &a->exposure); break;
    case 'n': bad = cli_number(cmd, "--noise", optarg, &a->o.noise_grey); break;
    case 'r': bad = cli_number(cmd, "--seed", optarg, &a->seed); break;
    case 'c': a->codec = optarg; break;
    case 'q': bad = cli_number(cmd, "--crf", optarg, &a->crf); break;
    case 'x': bad = cli_number(cmd, "--occluder", optarg, &a->occluder_deg); break;
    case 's': bad = cli_add_set(&a->sets, optarg, cmd); break;
    case 'j': a->json = 1; break;
    case 'h': fputs(help, stdout); return -1;
    default: return cli_usage(cmd, "unknown option");
    }
    if (bad) return CLI_USAGE;
  }
  if (optind != argc - 1) return cli_usage(cmd, "expected one DESIGN file");
  if (!a->out) return cli_usage(cmd, "--out is required");
  if (!(a->o.fps > 0 && a->o.fps <= 10000)) return cli_usage(cmd, "--fps must be in (0, 10000]");
  if (!(a->o.noise_grey >= 0 && a->o.noise_grey <= 100)) return cli_usage(cmd, "--noise must be in [0, 100]");
  if (!(a->seed >= 0)) return cli_usage(cmd, "--seed must not be negative");
  if (!(a->crf >= 0 && a->crf <= 51 && a->crf == floor(a->crf))) return cli_usage(cmd, "--crf must be an integer 0 .. 51");
  if (a->blur && isnan(a->exposure)) a->exposure = DEFAULT_EXPOSURE_S;
  if (isnan(a->exposure)) a->exposure = 0;
  if (!(a->exposure >= 0 && a->exposure < 1.0 / a->o.fps))
    return cli_usage(cmd, "--exposure must be in [0, 1/fps) = [0, %g) s", 1.0 / a->o.fps);
  if (strcmp(a->codec, "ffv1") == 0) a->o.codec = VID_FFV1;
  else if (strcmp(a->codec, "h264") == 0) a->o.codec = VID_H264;
  else return cli_usage(cmd, "--codec: '%s' is not ffv1 or h264", a->codec);
  if (!vid_codec_available(a->o.codec))
    return cli_usage(cmd, "--codec %s: this FFmpeg has no encoder for it", a->codec);
  a->o.exposure_s = a->exposure;
  a->o.seed = (unsigned long)a->seed;
  a->o.crf = (int)a->crf;
  a->o.occluder_rad = a->occluder_deg * M_PI / 180.0;
  return CLI_OK;
}

static void progress(void *user, long done, long total) {
  (void)user;
  if (done % 25 == 0 || done == total) cli_progress("render: frame %ld of %ld", done, total);
}

static int write_truth(ab_ctx *ctx, const render_args *a, const char *design, const char *path,
                       const vid_truth *tr) {
  vid_meta m = {0};
  const vid_scene *s = &tr->scene;
  vid_meta_add(&m, "fps", "%g", a->o.fps);
  vid_meta_add(&m, "synthetic", "true");
  vid_meta_add(&m, "truth_of", "%s", a->out);
  vid_meta_add(&m, "made_by", "%s", a->o.command);
  vid_meta_add(&m, "design", "%s", design);
  vid_meta_add(&m, "angles", "true values at the middle of each exposure, counter-clockwise on the screen");
  vid_meta_add(&m, "image_size_px", "%dx%d", s->width, s->height);
  vid_meta_add(&m, "rest_center_px", "%.3f,%.3f", s->cx, s->cy);
  vid_meta_add(&m, "px_per_m", "%.6g", s->px_per_m);
  vid_meta_add(&m, "disc_radius_px", "%.3f", s->disc_r_px);
  vid_meta_add(&m, "race_radius_px", "%.3f", s->race_r_px);
  vid_meta_add(&m, "marker_radius_px", "%.3f", s->marker_r_px);
  vid_meta_add(&m, "ball_diameter_px", "%.3f", s->ball_d_px);
  vid_meta_add(&m, "balls", "%d", tr->n_balls);
  vid_meta_add(&m, "exposure_s", "%g", a->o.exposure_s);
  vid_meta_add(&m, "subframes", "%d", tr->subframes);
  vid_meta_add(&m, "noise_grey", "%g", a->o.noise_grey);
  vid_meta_add(&m, "seed", "%lu", a->o.seed);
  if (isfinite(s->occluder_rad)) {
    vid_meta_add(&m, "occluder_rad", "%.6f", s->occluder_rad);
    vid_meta_add(&m, "occluder_width_px", "%.3f", s->occluder_w_px);
  }
  return vid_write_angles(ctx, path, tr->n, tr->t, tr->rotor, tr->n_balls, (double *const *)tr->ball, &m);
}

static void print_json(const render_args *a, const char *design, const char *truth_path,
                       const vid_truth *tr, double wall_s) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  json_begin_object(&w, NULL);
  json_string(&w, "design", design);
  json_string(&w, "video", a->out);
  json_string(&w, "truth", truth_path);
  json_string(&w, "codec", a->codec);
  json_int(&w, "frames", (long)tr->n);
  json_number(&w, "fps", a->o.fps);
  json_int(&w, "width", tr->scene.width);
  json_int(&w, "height", tr->scene.height);
  json_int(&w, "balls", tr->n_balls);
  json_number(&w, "exposure_s", a->o.exposure_s);
  json_int(&w, "subframes", tr->subframes);
  json_number(&w, "noise_grey", a->o.noise_grey);
  json_number(&w, "race_radius_px", tr->scene.race_r_px);
  json_number(&w, "ball_diameter_px", tr->scene.ball_d_px);
  json_number(&w, "sync_delay_s", tr->metrics.sync_delay_s);
  json_number(&w, "wall_time_s", wall_s);
  json_end_object(&w);
  if (b.p) fputs(b.p, stdout);
  ab_buf_free(&b);
}

/* VIDEO.mkv -> VIDEO.truth.csv */
static char *default_truth(const char *out) {
  size_t n = strlen(out);
  const char *dot = strrchr(out, '.'), *slash = strrchr(out, '/');
  if (dot && (!slash || dot > slash)) n = (size_t)(dot - out);
  char *p = malloc(n + 16);
  if (p) snprintf(p, n + 16, "%.*s.truth.csv", (int)n, out);
  return p;
}

int cmd_render(int argc, char **argv) {
  const char *cmd = "render";
  render_args a = {.codec = "ffv1", .o = {.width = 640, .height = 640, .fps = 25}, .seed = 1,
                   .crf = 18, .occluder_deg = NAN, .exposure = NAN};
  int rc = parse(argc, argv, &a);
  if (rc) return rc < 0 ? CLI_OK : rc;
  const char *design = argv[optind];
  char *truth_alloc = a.truth ? NULL : default_truth(a.out);
  const char *truth = a.truth ? a.truth : truth_alloc;
  char *line = cli_command_line(argc, argv);
  char made_by[4096];
  snprintf(made_by, sizeof made_by, "autobal %s", line ? line : cmd);
  a.o.command = made_by;
  a.o.progress = progress;
  vid_quiet_ffmpeg();

  double t0_s = ab_clock_s();
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, design, &a.sets);
  vid_truth tr = {0};
  rc = d && truth ? CLI_OK : CLI_FAILED;
  if (rc == CLI_OK && vid_render(ctx, d, &a.o, a.out, &tr) != AB_OK) rc = cli_report(ctx, cmd);
  cli_progress("%s", "");
  if (rc == CLI_OK && write_truth(ctx, &a, design, truth, &tr) != AB_OK) rc = cli_report(ctx, cmd);
  double t1_s = ab_clock_s();
  double wall = t1_s - t0_s;
  if (rc == CLI_OK && a.json) print_json(&a, design, truth, &tr, wall);
  else if (rc == CLI_OK)
    printf("%s: %zu frames of %dx%d at %g fps (%d instant%s per frame), truth in %s, %.2f s\n", a.out,
           tr.n, tr.scene.width, tr.scene.height, a.o.fps, tr.subframes, tr.subframes == 1 ? "" : "s",
           truth, wall);
  vid_truth_free(&tr);
  free(line);
  free(truth_alloc);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
