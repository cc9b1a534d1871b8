/* fit_helpers.h -- shared by the identification tests: synthetic
 * recordings of the reference rig made in a temporary folder, and fits. */
#ifndef AB_TESTS_FIT_HELPERS_H
#define AB_TESTS_FIT_HELPERS_H

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "autobal.h"
#include "output/synthetic.h"

/* A design of the repository, by its path under the source folder. */
static inline ab_design *load_design(ab_ctx *ctx, const char *file) {
  char path[1024];
  const char *src = getenv("AUTOBAL_SOURCE_DIR");
  snprintf(path, sizeof path, "%s/%s", src ? src : ".", file);
  ab_design *d = NULL;
  if (ab_design_load(ctx, path, &d) != AB_OK) {
    fprintf(stderr, "%s\n", ab_ctx_errmsg(ctx));
    exit(1);
  }
  return d;
}

static inline ab_design *load_reference(ab_ctx *ctx) { return load_design(ctx, "designs/lab-centrifuge.yaml"); }

static inline void set_number(ab_ctx *ctx, ab_design *d, const char *key, double v) {
  if (ab_design_set_number(ctx, d, key, v) != AB_OK) {
    fprintf(stderr, "%s\n", ab_ctx_errmsg(ctx));
    exit(1);
  }
}

/* Record the design with (beta, mu), noise and dropout; load it back. */
static inline ab_recording *synthetic(ab_ctx *ctx, ab_design *d, double beta, double mu, double noise,
                               double dropout, unsigned long seed) {
  set_number(ctx, d, "fluid.beta_fl", beta);
  set_number(ctx, d, "friction.mu", mu);
  char dir[] = "/tmp/autobal-test-XXXXXX", path[512];
  if (!mkdtemp(dir)) exit(1);
  snprintf(path, sizeof path, "%s/rec.csv", dir);
  io_record_opts o = {.fps = 25, .noise_rad = noise, .dropout = dropout, .seed = seed};
  ab_recording *rec = NULL;
  if (io_make_recording(ctx, d, &o, path, NULL) != AB_OK || ab_recording_load(ctx, path, &rec) != AB_OK) {
    fprintf(stderr, "%s\n", ab_ctx_errmsg(ctx));
    exit(1);
  }
  unlink(path);
  rmdir(dir);
  return rec;
}

/* A prepared recording of the reference rig at (beta, mu) with the
 * assignments record_sets (NULL-terminated, or NULL: physics the design
 * the recording is fitted with leaves out), and that design: the reference
 * at (beta, mu). */
typedef struct recorded_rig {
  ab_ctx *ctx;
  ab_design *d;
  ab_recording *rec;
  ab_measurement *m;
} recorded_rig;

static inline void record_rig(recorded_rig *f, const char *const *record_sets, double beta, double mu, double noise,
                              unsigned long seed) {
  f->ctx = ab_ctx_create();
  f->d = load_reference(f->ctx);
  for (int i = 0; record_sets && record_sets[i]; i++)
    if (ab_design_set_assignment(f->ctx, f->d, record_sets[i]) != AB_OK) {
      fprintf(stderr, "%s\n", ab_ctx_errmsg(f->ctx));
      exit(1);
    }
  f->rec = synthetic(f->ctx, f->d, beta, mu, noise, 0, seed);
  if (ab_measurement_prepare(f->ctx, f->rec, 1.0, 0, &f->m) != AB_OK) {
    fprintf(stderr, "%s\n", ab_ctx_errmsg(f->ctx));
    exit(1);
  }
  ab_design_destroy(f->d);
  f->d = load_reference(f->ctx);
  set_number(f->ctx, f->d, "fluid.beta_fl", beta);
  set_number(f->ctx, f->d, "friction.mu", mu);
}

static inline void release_rig(recorded_rig *f) {
  ab_measurement_destroy(f->m);
  ab_recording_destroy(f->rec);
  ab_design_destroy(f->d);
  ab_ctx_destroy(f->ctx);
}

/* Fit beta and mu from values 30 % off (beta low, mu high). */
static inline ab_fit *fit_from_off(ab_ctx *ctx, ab_design *d, const ab_recording *rec, double beta,
                            double mu) {
  set_number(ctx, d, "fluid.beta_fl", 0.7 * beta);
  set_number(ctx, d, "friction.mu", 1.3 * mu);
  ab_fit_options o;
  ab_fit_options_default(&o);
  ab_fit *f = NULL;
  if (ab_fit_run(ctx, d, rec, &o, &f) != AB_OK) {
    fprintf(stderr, "fit: %s\n", ab_ctx_errmsg(ctx));
    exit(1);
  }
  return f;
}

#endif
