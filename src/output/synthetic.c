/* synthetic.c -- the camera of docs/model.md §7, simulated.
 *
 * The run is sampled at the frame times, Gaussian noise of sigma noise_rad
 * is added to both absolute angles, they are wrapped to (-pi, pi] as a video
 * tool reports them, and frames are dropped at random. Speed columns, when
 * asked for, are central differences of the noisy angles, as a video tool
 * derives them. Noise and drops come from one seeded GSL generator, so a
 * seed gives the same file on every machine.
 */
#include "synthetic.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/atomic_file.h"
#include "core/ctx.h"
#include "core/design.h"
#include "io/json.h"
#include "io/recording_impl.h"
#include "output/run_output.h"

/* The ground truth as JSON into b. */
static int truth_text(ab_ctx *ctx, const ab_design *d, const io_record_opts *o,
                      const ab_metrics *m, ab_buf *b_out) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  json_begin_object(&w, NULL);
  json_string(&w, "design", d->path ? d->path : "");
  json_string(&w, "made_by", o->command ? o->command : "autobal record");
  json_number(&w, "fps", o->fps);
  json_number(&w, "noise_rad", o->noise_rad);
  json_number(&w, "dropout", o->dropout);
  json_int(&w, "seed", (long)o->seed);
  json_begin_object(&w, "params");
  for (int k = 0; k < AB_N_KEYS; k++) {
    if (ab_keys[k].type == AB_T_STR || isnan(d->value[k])) continue;
    if (ab_keys[k].type == AB_T_ENUM) json_string(&w, ab_keys[k].name, des_enum_text(k, (int)d->value[k]));
    else json_number(&w, ab_keys[k].name, d->value[k]);
  }
  json_end_object(&w);
  json_begin_object(&w, "metrics");
  io_json_metrics(&w, m);
  json_end_object(&w);
  json_end_object(&w);
  *b_out = b;
  return b.p ? AB_OK : ab_fail(ctx, AB_ERR_NOMEM, "record: out of memory for the truth");
}

/* The recording and, when asked for, its truth: both files or neither. */
static int write_outputs(ab_ctx *ctx, const ab_design *d, const io_record_opts *o,
                         const ab_metrics *m, const ab_frames *f, const char *out_path,
                         const char *truth_path) {
  ab_buf rec = {0}, truth = {0};
  int status = rec_text(ctx, out_path, f, &rec);
  if (status == AB_OK && truth_path) status = truth_text(ctx, d, o, m, &truth);
  if (status == AB_OK && truth_path)
    status = ab_file_write_atomic_pair(ctx, out_path, rec.p, rec.len, truth_path, truth.p, truth.len);
  else if (status == AB_OK)
    status = ab_file_write_atomic(ctx, out_path, rec.p, rec.len);
  ab_buf_free(&rec), ab_buf_free(&truth);
  return status;
}

/* Central difference of an unwrapped series (one-sided at the ends). */
static void derive_speed(size_t n, const double *t, const double *angle, double *speed) {
  for (size_t i = 0; i < n; i++) {
    size_t lo = i > 0 ? i - 1 : 0, hi = i + 1 < n ? i + 1 : n - 1;
    speed[i] = (angle[hi] - angle[lo]) / (t[hi] - t[lo]);
  }
}

/* Balls 1 and up, each with noise from a generator of its own (so ball 0's
 * file is the same whatever the count), on the frames ball 0 kept: t[] holds
 * the kept times, compared with the full grid i / fps. */
static int other_balls(ab_ctx *ctx, const ab_sim *sim, const io_record_opts *o, size_t n, const double *t_kept,
                       ab_frames *f, double **buf_out) {
  int nb = ab_sim_n_balls(sim);
  *buf_out = NULL;
  if (nb < 2) return AB_OK;
  double *buf = malloc((size_t)(nb - 1) * 2 * n * sizeof *buf);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!buf || !rng) {
    free(buf), gsl_rng_free(rng);
    return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: record: %d balls of %zu frames", nb, n);
  }
  for (int k = 1; k < nb && k < AB_MAX_BALLS; k++) {
    double *angle = buf + (size_t)(k - 1) * 2 * n, *speed = angle + n;
    const double *truth = ab_sim_ball_column(sim, k, AB_COL_BALL_ANGLE);
    gsl_rng_set(rng, o->seed * 1000003UL + (unsigned long)k);
    double *noisy = malloc(n * sizeof *noisy);
    if (!noisy) {
      free(buf), gsl_rng_free(rng);
      return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: record: ball %d", k);
    }
    for (size_t i = 0; i < n; i++) noisy[i] = truth[i] + gsl_ran_gaussian(rng, o->noise_rad);
    double *t_all = malloc(n * sizeof *t_all);
    for (size_t i = 0; t_all && i < n; i++) t_all[i] = (double)i / o->fps;
    if (t_all) derive_speed(n, t_all, noisy, speed);
    free(t_all);
    for (size_t i = 0, j = 0; j < f->n && i < n; i++) /* the kept frames, in order */
      if (fabs((double)i / o->fps - t_kept[j]) < 1e-9) angle[j] = remainder(noisy[i], 2.0 * M_PI), speed[j] = speed[i], j++;
    free(noisy);
    f->more_ball_angle[k] = angle;
    f->more_ball_speed[k] = o->speeds ? speed : NULL;
  }
  f->n_balls = nb;
  gsl_rng_free(rng);
  *buf_out = buf;
  return AB_OK;
}

int io_make_recording(ab_ctx *ctx, const ab_design *d, const io_record_opts *o,
                      const char *out_path, const char *truth_path) {
  if (!(o->fps > 0) || !(o->noise_rad >= 0) || !(o->dropout >= 0 && o->dropout < 1))
    return ab_fail(ctx, AB_ERR_ARG, "record: need fps > 0, noise >= 0, 0 <= dropout < 1");
  double end = d->value[AB_KEY_DRIVE_END];
  size_t n = (size_t)floor(end * o->fps + 1e-9) + 1;
  double *buf = malloc(8 * n * sizeof *buf);
  if (!buf) return ab_fail(ctx, AB_ERR_NOMEM, "record: %zu frames", n);
  double *t = buf, *rotor = buf + n, *ball = buf + 2 * n, *rotor_w = buf + 3 * n,
         *ball_w = buf + 4 * n, *rotor_speed = buf + 5 * n, *ball_speed = buf + 6 * n;
  for (size_t i = 0; i < n; i++) t[i] = (double)i / o->fps;

  ab_sim *sim = NULL;
  ab_metrics m;
  int status = ab_sim_create(ctx, d, &sim);
  if (status == AB_OK) status = ab_sim_set_output_times(sim, n, t);
  if (status == AB_OK && o->prepare) status = o->prepare(sim, o->prepare_user);
  if (status == AB_OK) status = ab_sim_run(sim);
  if (status == AB_OK) status = ab_sim_metrics(sim, &m);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (status == AB_OK && !rng) status = ab_fail(ctx, AB_ERR_NOMEM, "random generator");
  if (status == AB_OK) {
    gsl_rng_set(rng, o->seed);
    const double *phi = ab_sim_column(sim, AB_COL_ROTOR_ANGLE), *phib = ab_sim_column(sim, AB_COL_BALL_ANGLE);
    const double *omega = ab_sim_column(sim, AB_COL_ROTOR_SPEED);
    /* a rotor angle taken late (rotor.mark_delay_ms): the rotor's angle
     * delay_s before (to first order: the ramp's alpha delay_s^2 / 2 is
     * 3e-5 rad at 2 ms) */
    double delay_s = 1e-3 * d->value[AB_KEY_ROTOR_MARK_DELAY];
    for (size_t i = 0; i < n; i++) {
      rotor[i] = phi[i] - delay_s * omega[i] + gsl_ran_gaussian(rng, o->noise_rad);
      ball[i] = phib[i] + gsl_ran_gaussian(rng, o->noise_rad);
    }
    derive_speed(n, t, rotor, rotor_speed);
    derive_speed(n, t, ball, ball_speed);
    size_t kept = 0;
    for (size_t i = 0; i < n; i++) {
      /* Always keep the first frame: it anchors the time axis. */
      if (i > 0 && o->dropout > 0 && gsl_rng_uniform(rng) < o->dropout) continue;
      t[kept] = t[i];
      rotor_w[kept] = remainder(rotor[i], 2.0 * M_PI);
      ball_w[kept] = remainder(ball[i], 2.0 * M_PI);
      rotor_speed[kept] = rotor_speed[i];
      ball_speed[kept] = ball_speed[i];
      kept++;
    }
    char fps[32], rho[32], nu[32], noise[32], seed[32], drop[32];
    snprintf(fps, sizeof fps, "%g", o->fps);
    snprintf(rho, sizeof rho, "%g", d->value[AB_KEY_FLUID_DENSITY]);
    snprintf(nu, sizeof nu, "%g", d->value[AB_KEY_FLUID_VISCOSITY]);
    snprintf(noise, sizeof noise, "%g", o->noise_rad);
    snprintf(seed, sizeof seed, "%lu", o->seed);
    snprintf(drop, sizeof drop, "%g", o->dropout);
    const char *keys[] = {"fps", "fluid_density_kg_m3", "fluid_viscosity_mm2_s", "synthetic",
                          "made_by", "design", "noise_rad", "dropout", "seed"};
    const char *values[] = {fps, rho, nu, "true", o->command ? o->command : "autobal record",
                            d->path ? d->path : "", noise, drop, seed};
    ab_frames f = {.n = kept, .t = t, .rotor_angle = rotor_w, .ball_angle = ball_w,
                   .rotor_speed = o->speeds ? rotor_speed : NULL,
                   .ball_speed = o->speeds ? ball_speed : NULL,
                   .n_meta = sizeof keys / sizeof keys[0], .meta_keys = keys, .meta_values = values};
    double *more = NULL;
    status = other_balls(ctx, sim, o, n, t, &f, &more);
    if (status == AB_OK) status = write_outputs(ctx, d, o, &m, &f, out_path, truth_path);
    free(more);
  }
  gsl_rng_free(rng);
  ab_sim_destroy(sim);
  free(buf);
  return status;
}
