/* floor_tail.c -- how far a correct model's chi^2 over a stretch may stray
 * above its floor.
 *
 * A correct model's chi^2 over a stretch is the noise's chi-square (one
 * degree of freedom a residual) plus the drive's share, plus the geometry
 * tolerance's, plus the error of the noise level it is counted in. The
 * drive's share is a quadratic form in the rotor angle's noise: with C the
 * covariance of the residual change it causes over the stretch, it is
 * sum_j lambda_j chi2_1 over the eigenvalues of C, which the bootstrap's
 * signed replicates give (the nonzero eigenvalues of C are those of their
 * Gram matrix over the stretch, divided by their number); the geometry's
 * likewise from its deviations' Gram matrix. Where one direction carries
 * the drive's share (the start, where the spline's error at t = 0 offsets
 * the ball's start for a second), the sum has a long tail that neither a
 * normal nor a scaled chi-square with the same two moments has: a null
 * recording at 0.02 rad whose spline started 3 of its sigmas off had its
 * first second at p 1e-5 by the scaled chi-square, a window at the 25
 * windows' Bonferroni level; the weighted sum puts it at ~1e-3.
 *
 * The tail is Imhof's (1961) inversion of the characteristic function,
 * integrated by fixed Gauss-Legendre panels, so no GSL error handler is
 * called from threads. GSL has no distribution of a weighted sum of
 * chi-squares; its fixed quadrature and symmetric eigensolver do the
 * numerics.
 */
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_integration.h>
#include <stdlib.h>
#include <math.h>

#include "diagnose.h"

/* Where the integration ends: |integrand| <= 1 / (u rho(u)), and rho grows
 * at least as u^(dof / 2), so past log rho = 27 the rest is below 1e-11
 * for the five or more degrees of freedom a stretch that is judged has. */
#define IMHOF_LOG_RHO_END 27.0
#define IMHOF_MAX_PANELS 20000 /* beyond (few dof, a chi^2 far out), the scaled chi-square */
#define IMHOF_P_MIN 1e-9       /* below this Imhof's 1/2 + I/pi has lost its digits */

int dx_mix_init(dx_chi2_mix *q, int cap) {
  q->n = 0, q->cap = cap, q->normal_var = 0;
  q->weight = malloc((size_t)cap * sizeof *q->weight);
  q->dof = malloc((size_t)cap * sizeof *q->dof);
  return q->weight && q->dof ? 0 : -1;
}

void dx_mix_free(dx_chi2_mix *q) {
  free(q->weight), free(q->dof);
  q->weight = q->dof = NULL, q->n = q->cap = 0;
}

void dx_mix_add(dx_chi2_mix *q, double weight, double dof) {
  if (!(weight > 0) || !(dof > 0) || q->n >= q->cap) return;
  q->weight[q->n] = weight, q->dof[q->n] = dof, q->n++;
}

/* The eigenvalues of scale * gram (m x m, symmetric, positive
 * semi-definite), one degree of freedom each; those below 1e-12 of the
 * largest are rounding. */
int dx_mix_add_gram(dx_chi2_mix *q, int m, double *gram, double scale) {
  if (m <= 0) return 0;
  gsl_matrix_view a = gsl_matrix_view_array(gram, (size_t)m, (size_t)m);
  gsl_vector *eval = gsl_vector_alloc((size_t)m);
  gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc((size_t)m);
  int status = eval && w ? gsl_eigen_symm(&a.matrix, eval, w) : -1;
  if (status == 0) {
    double top = gsl_vector_max(eval);
    for (int j = 0; j < m; j++) {
      double ev = gsl_vector_get(eval, (size_t)j);
      if (ev > 1e-12 * top) dx_mix_add(q, scale * ev, 1);
    }
  }
  gsl_eigen_symm_free(w), gsl_vector_free(eval);
  return status == 0 ? 0 : -1;
}

double dx_mix_mean(const dx_chi2_mix *q) {
  double mean = 0;
  for (int j = 0; j < q->n; j++) mean += q->weight[j] * q->dof[j];
  return mean;
}

double dx_mix_var(const dx_chi2_mix *q) {
  double var = q->normal_var;
  for (int j = 0; j < q->n; j++) var += 2 * q->weight[j] * q->weight[j] * q->dof[j];
  return var;
}

/* Imhof's theta(u) and log rho(u). */
static void imhof_terms(const dx_chi2_mix *q, double x, double u, double *theta, double *log_rho) {
  double th = -0.5 * x * u, lr = q->normal_var * u * u / 8;
  for (int j = 0; j < q->n; j++) {
    double lu = q->weight[j] * u;
    th += 0.5 * q->dof[j] * atan(lu);
    lr += 0.25 * q->dof[j] * log1p(lu * lu);
  }
  *theta = th, *log_rho = lr;
}

static double imhof_integrand(const dx_chi2_mix *q, double x, double u) {
  double th, lr;
  imhof_terms(q, x, u, &th, &lr); /* u > 0: Gauss-Legendre points are inner */
  return sin(th) / (u * exp(lr));
}

/* P(Q > x) by Imhof, or NAN where it cannot be had to IMHOF_P_MIN. */
static double imhof_tail(const dx_chi2_mix *q, double x) {
  double top = 0, th, lr;
  for (int j = 0; j < q->n; j++) top = fmax(top, q->weight[j]);
  if (!(top > 0)) return NAN;
  double u_end = 1.0 / top;
  for (int i = 0; i < 200; i++) {
    imhof_terms(q, x, u_end, &th, &lr);
    if (lr >= IMHOF_LOG_RHO_END) break;
    u_end *= 2;
  }
  /* panels of a quarter turn of theta (|theta'| is below this slope) and
   * of half the largest weight's scale 1 / top, or finer */
  double slope = 0.5 * fabs(dx_mix_mean(q) - x) + 0.5 * dx_mix_mean(q);
  double panels_needed = slope * u_end / (0.5 * M_PI) + 2 * top * u_end;
  if (!(panels_needed < IMHOF_MAX_PANELS)) return NAN;
  int panels = (int)panels_needed + 16;
  gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc(10);
  if (!gl) return NAN;
  double sum = 0, h = u_end / panels;
  for (int k = 0; k < panels; k++)
    for (size_t i = 0; i < gl->n; i++) {
      double xi, wi;
      gsl_integration_glfixed_point(k * h, (k + 1) * h, i, &xi, &wi, gl);
      sum += wi * imhof_integrand(q, x, xi);
    }
  gsl_integration_glfixed_table_free(gl);
  double p = 0.5 + sum / M_PI;
  return p >= IMHOF_P_MIN ? fmin(p, 1.0) : NAN;
}

double dx_mix_tail(const dx_chi2_mix *q, double x) {
  double mean = dx_mix_mean(q), var = dx_mix_var(q);
  if (!(mean > 0) || !(var > 0)) return NAN;
  /* the scaled chi-square with the same two moments (Satterthwaite):
   * where that is already astronomically small, Imhof cannot do better */
  double g = var / (2 * mean), h = 2 * mean * mean / var;
  double p_scaled = gsl_cdf_chisq_Q(x / g, h);
  if (p_scaled < 1e-14) return p_scaled;
  double p = imhof_tail(q, x);
  return isnan(p) ? p_scaled : p;
}
