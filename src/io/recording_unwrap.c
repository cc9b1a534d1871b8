/* recording_unwrap.c -- the checks every recording passes (times, angles)
 * and the unwrapping of its angles.
 *
 * Unwrapping is the delicate part: at 70 rad/s and 25 fps the rotor turns
 * 2.8 rad between frames, so the nearest 2*pi branch is often the wrong one.
 * The rotor is unwrapped against a prediction from its own speed and the
 * known direction of rotation; each ball's psi = ball - rotor is slow and is
 * unwrapped by continuity; the ball is then rotor + psi. Balls are handled
 * one by one, so a ball that is occluded or swapped (NAN frames) costs only
 * its own frames.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "recording_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define TWO_PI (2.0 * M_PI)

/* The rotor never turns backwards; this much is allowed as angle noise. */
#define MAX_BACK_RAD 0.5
/* An increment further than this from its prediction could as well be the
 * neighbouring branch: refuse rather than guess. */
#define MAX_ROTOR_MISS_RAD (M_PI / 2)
/* psi moves < 0.6 rad per frame at 25 fps; a larger miss is a lost ball. */
#define MAX_PSI_MISS_RAD 2.0
/* A gap in t_s longer than this many median frame intervals (and than
 * MIN_GAP_LIMIT_S) is no pause of a camera but a broken time column: a
 * typo such as 3e8 would make every later stage size its grids by it. */
#define MAX_GAP_INTERVALS 1000.0
#define MIN_GAP_LIMIT_S 10.0
/* Longer than any run-up with its synchronous running (27.8 h). */
#define MAX_DURATION_S 1e5

static double wrap_pi(double a) { /* to (-pi, pi] */
  double r = fmod(a, TWO_PI);
  if (r > M_PI) r -= TWO_PI;
  else if (r <= -M_PI) r += TWO_PI;
  return r;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Median of the n - 1 frame intervals (t increasing); 0 when n < 2 or out
 * of memory (the gap check is then skipped, the duration check still holds). */
static double median_interval(const double *t, size_t n) {
  if (n < 2) return 0;
  double *dt = rec_alloc(n - 1);
  if (!dt) return 0;
  for (size_t i = 1; i < n; i++) dt[i - 1] = t[i] - t[i - 1];
  qsort(dt, n - 1, sizeof *dt, cmp_double);
  double m = dt[(n - 1) / 2];
  free(dt);
  return m;
}

static int check_times(ab_ctx *ctx, const ab_recording *r, const rec_where *w) {
  for (size_t i = 0; i < r->n; i++) {
    if (!isfinite(r->t[i])) return rec_fail_at(ctx, w, i, "t_s is not finite");
    if (i > 0 && !(r->t[i] > r->t[i - 1]))
      return rec_fail_at(ctx, w, i, "t_s not increasing (%g after %g)", r->t[i], r->t[i - 1]);
  }
  double span = r->t[r->n - 1] - r->t[0];
  if (!(span <= MAX_DURATION_S))
    return rec_fail_at(ctx, w, r->n - 1,
                       "t_s = %g s: the recording would span %.3g s from t = %g s, more than "
                       "any run-up (%.0f s); is t_s in seconds?",
                       r->t[r->n - 1], span, r->t[0], MAX_DURATION_S);
  double dt = median_interval(r->t, r->n);
  double limit = fmax(MAX_GAP_INTERVALS * dt, MIN_GAP_LIMIT_S);
  for (size_t i = 1; i < r->n && dt > 0; i++)
    if (r->t[i] - r->t[i - 1] > limit)
      return rec_fail_at(ctx, w, i,
                         "t_s jumps from %g to %g s, a gap of %.3g s where frames are %.3g s "
                         "apart (at most %.3g s is accepted): a broken time column, or two "
                         "recordings in one file",
                         r->t[i - 1], r->t[i], r->t[i] - r->t[i - 1], dt, limit);
  return AB_OK;
}

static int check_angles(ab_ctx *ctx, const ab_recording *r, const rec_where *w) {
  for (size_t i = 0; i < r->n; i++) {
    int inf = isinf(r->rotor[i]);
    for (int b = 0; b < r->n_balls; b++) inf |= isinf(r->ball[b][i]);
    if (inf) return rec_fail_at(ctx, w, i, "angle is infinite (use nan for a missing detection)");
  }
  return AB_OK;
}

/* Rotor: each increment is predicted as omega * dt, omega being the last
 * unwrapped increment over its dt (0 at the start, or the first
 * rotor_speed_rad_s value; clamped at >= 0 since the rotor cannot turn
 * backwards). The branch nearest the prediction is taken, lifted by 2*pi if
 * it would go backwards beyond noise; a miss beyond pi/2 is ambiguous and an
 * error. Without a speed column the first increment has no prediction and is
 * the smallest branch >= -0.5 rad (right below (2*pi - 0.5)/dt rad/s).
 * Missing frames only lengthen dt. */
static int unwrap_rotor(ab_ctx *ctx, ab_recording *r, const rec_where *w) {
  const double *rs = r->opt[REC_ROTOR_SPEED];
  int started = 0, predicted = 0;
  double t0 = 0, raw0 = 0, u0 = 0, omega = 0; /* last rotor frame; rad/s */
  size_t found = 0;
  for (size_t i = 0; i < r->n; i++) {
    double ra = r->rotor[i];
    if (isnan(ra)) continue;
    found++;
    double u = ra;
    if (!started) {
      started = 1;
      if (rs && isfinite(rs[i])) omega = rs[i], predicted = 1;
    } else {
      double dt = r->t[i] - t0;
      double pred = (omega > 0 ? omega : 0) * dt;
      double base = ra - raw0;
      double d = base + TWO_PI * round((pred - base) / TWO_PI);
      if (d < -MAX_BACK_RAD) d += TWO_PI; /* the rotor only turns forward */
      if (predicted && fabs(d - pred) > MAX_ROTOR_MISS_RAD)
        return rec_fail_at(ctx, w, i,
                           "rotor angle jump cannot be unwrapped (%.4f rad after %.4f rad: "
                           "increment %.3f rad in %.4g s, expected %.3f rad at %.4g rad/s)",
                           ra, raw0, d, dt, pred, omega);
      omega = d / dt;
      predicted = 1;
      u = u0 + d;
    }
    t0 = r->t[i], raw0 = ra, u0 = u;
    r->rotor[i] = u;
  }
  if (!found)
    return ab_fail(ctx, AB_ERR_RECORDING,
                   "%s: no frame has a rotor angle (every rotor_angle_rad is nan or empty)",
                   w->name);
  return AB_OK;
}

/* Ball b: psi, the raw difference to the unwrapped rotor wrapped to
 * (-pi, pi], is put on the branch nearest psi + psi_rate * dt (psi_rate
 * from the speed columns at the first frame when both are given). */
static int unwrap_ball(ab_ctx *ctx, ab_recording *r, int b, const rec_where *w) {
  const double *rs = r->opt[REC_ROTOR_SPEED], *bs = r->ball_speed[b];
  double *ball = r->ball[b], *psi_out = r->psi[b];
  int started = 0;
  double t0 = 0, psi0 = 0, psi_rate = 0; /* s, rad, rad/s */
  char label[32] = "ball";
  if (r->n_balls > 1) snprintf(label, sizeof label, "ball %d", b);
  for (size_t i = 0; i < r->n; i++) {
    double u = r->rotor[i], ba = ball[i];
    if (isnan(u) || isnan(ba)) { /* this ball or the rotor not detected */
      ball[i] = psi_out[i] = NAN;
      continue;
    }
    double praw = wrap_pi(ba - u), psi = praw;
    if (!started) {
      started = 1;
      if (rs && bs && isfinite(rs[i]) && isfinite(bs[i])) psi_rate = bs[i] - rs[i];
    } else {
      double dt = r->t[i] - t0, pp = psi0 + psi_rate * dt;
      psi = praw + TWO_PI * round((pp - praw) / TWO_PI);
      if (fabs(psi - pp) > MAX_PSI_MISS_RAD)
        return rec_fail_at(ctx, w, i,
                           "%s angle jump cannot be unwrapped (psi = ball - rotor moves "
                           "%.3f rad in %.4g s, expected %.3f rad)",
                           label, psi - psi0, dt, pp - psi0);
      psi_rate = (psi - psi0) / dt;
    }
    t0 = r->t[i], psi0 = psi;
    psi_out[i] = psi;
    ball[i] = u + psi;
  }
  if (!started) {
    char col[32];
    return ab_fail(ctx, AB_ERR_RECORDING,
                   "%s: no frame has both rotor_angle_rad and %s (one of them is nan or "
                   "empty in every frame)",
                   w->name, rec_ball_column(b, 0, col, sizeof col));
  }
  return AB_OK;
}

int rec_unwrap(ab_ctx *ctx, ab_recording *r, const rec_where *w) {
  int rc = check_times(ctx, r, w);
  if (!rc) rc = check_angles(ctx, r, w);
  if (!rc) rc = unwrap_rotor(ctx, r, w);
  for (int b = 0; b < r->n_balls && !rc; b++) rc = unwrap_ball(ctx, r, b, w);
  return rc;
}
