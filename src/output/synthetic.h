/* synthetic.h -- a synthetic camera recording made by simulation (docs/model.md §7). */
#ifndef AB_OUTPUT_SYNTHETIC_H
#define AB_OUTPUT_SYNTHETIC_H

#include "autobal.h"

typedef struct io_record_opts {
  double fps;          /* frames per second */
  double noise_rad;    /* Gaussian angle noise, sigma, rad */
  double dropout;      /* probability that a frame is missing */
  unsigned long seed;  /* noise and dropout seed */
  int speeds;          /* also write rotor/ball speed columns */
  const char *command; /* what made it, for the metadata */
  /* tests only: called on the sim before it runs (e.g. to add a force the
   * model does not know); NULL for none */
  int (*prepare)(ab_sim *sim, void *user);
  void *prepare_user;
} io_record_opts;

/* Simulate d at the frame times, add noise, wrap to (-pi, pi], drop frames,
 * and write the recording (and, if truth_path, the ground truth as JSON). */
int io_make_recording(ab_ctx *ctx, const ab_design *d, const io_record_opts *o,
                      const char *out_path, const char *truth_path);

#endif
