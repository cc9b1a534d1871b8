/* small_vector.c -- the serial N_Vector's arithmetic, compiled with the
 * project, for the short state vectors of a run-up (7 to 20 entries).
 *
 * Why: Debian's libsundials (6.4.1+dfsg1-3) is built without optimisation
 * (every local lives on the stack; N_VLinearSum costs ~240 instructions
 * on 7 numbers), and its fused and vector-array operations are off, so
 * CVODES falls back to one N_VLinearSum per term. Under callgrind the
 * vector arithmetic was 45 % of a run-up's instructions. Here the same
 * operations are plain loops the compiler optimises, and the fused and
 * array operations are on, which CVODES then calls directly.
 *
 * The vectors stay serial vectors (same content, same ID), so the dense
 * matrix, the linear solver and N_VGetArrayPointer work unchanged; only
 * the table of operations differs, and N_VClone copies it to every vector
 * CVODES makes from the one it is given. Each operation computes element
 * by element and reads every input of an element before writing it, so
 * outputs may alias inputs as SUNDIALS allows.
 */
#include <math.h>
#include <nvector/nvector_serial.h>

#include "sim_impl.h"

#define LEN(v) NV_LENGTH_S(v)
#define DATA(v) NV_DATA_S(v)

static void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const double *xd = DATA(x), *yd = DATA(y);
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

static void constant(realtype c, N_Vector z) {
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = DATA(x), *yd = DATA(y);
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) zd[i] = xd[i] * yd[i];
}

static void divide(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = DATA(x), *yd = DATA(y);
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) zd[i] = xd[i] / yd[i];
}

static void scale(realtype c, N_Vector x, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) zd[i] = c * xd[i];
}

static void absolute(N_Vector x, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) zd[i] = fabs(xd[i]);
}

static void inverse(N_Vector x, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) zd[i] = 1.0 / xd[i];
}

static void add_const(N_Vector x, realtype b, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) zd[i] = xd[i] + b;
}

static realtype dot(N_Vector x, N_Vector y) {
  const double *xd = DATA(x), *yd = DATA(y);
  double s = 0;
  for (sunindextype i = 0, n = LEN(x); i < n; i++) s += xd[i] * yd[i];
  return s;
}

static realtype max_norm(N_Vector x) {
  const double *xd = DATA(x);
  double m = 0;
  for (sunindextype i = 0, n = LEN(x); i < n; i++) m = fmax(m, fabs(xd[i]));
  return m;
}

static realtype wsqr_sum(N_Vector x, N_Vector w) {
  const double *xd = DATA(x), *wd = DATA(w);
  double s = 0;
  for (sunindextype i = 0, n = LEN(x); i < n; i++) s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  return s;
}

static realtype wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const double *xd = DATA(x), *wd = DATA(w), *idd = DATA(id);
  double s = 0;
  for (sunindextype i = 0, n = LEN(x); i < n; i++)
    if (idd[i] > 0) s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  return s;
}

static realtype wrms_norm(N_Vector x, N_Vector w) { return sqrt(wsqr_sum(x, w) / (double)LEN(x)); }

static realtype wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return sqrt(wsqr_sum_mask(x, w, id) / (double)LEN(x));
}

static realtype wl2_norm(N_Vector x, N_Vector w) { return sqrt(wsqr_sum(x, w)); }

static realtype minimum(N_Vector x) {
  const double *xd = DATA(x);
  double m = xd[0];
  for (sunindextype i = 1, n = LEN(x); i < n; i++) m = fmin(m, xd[i]);
  return m;
}

static realtype l1_norm(N_Vector x) {
  const double *xd = DATA(x);
  double s = 0;
  for (sunindextype i = 0, n = LEN(x); i < n; i++) s += fabs(xd[i]);
  return s;
}

static void compare(realtype c, N_Vector x, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype inv_test(N_Vector x, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0, n = LEN(z); i < n; i++)
    if (xd[i] == 0) ok = SUNFALSE;
    else zd[i] = 1.0 / xd[i];
  return ok;
}

/* SUNDIALS's meaning of the constraint codes c: +-2 strictly, +-1 loosely. */
static booleantype constr_mask(N_Vector c, N_Vector x, N_Vector m) {
  const double *cd = DATA(c), *xd = DATA(x);
  double *md = DATA(m);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0, n = LEN(x); i < n; i++) {
    md[i] = 0;
    if (cd[i] == 0) continue;
    if ((fabs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0) || (fabs(cd[i]) > 0.5 && xd[i] * cd[i] < 0))
      md[i] = 1, ok = SUNFALSE;
  }
  return ok;
}

static realtype min_quotient(N_Vector num, N_Vector denom) {
  const double *nd = DATA(num), *dd = DATA(denom);
  double m = BIG_REAL;
  for (sunindextype i = 0, n = LEN(num); i < n; i++)
    if (dd[i] != 0) m = fmin(m, nd[i] / dd[i]);
  return m;
}

/* ---- fused operations ---- */

/* The fused and array operations below read each vector's data pointer
 * once into a local table: read through the N_Vector at every element,
 * the compiler must reload it after each store (a store could move it).
 * SV_MAX_TERMS bounds the table; CVODES passes at most q + 2 <= 7 terms,
 * and a vector array of one per sensitivity. */
#define SV_MAX_TERMS 64

static int linear_combination(int nv, realtype *c, N_Vector *x, N_Vector z) {
  const double *xs[SV_MAX_TERMS];
  if (nv > SV_MAX_TERMS) return -1;
  for (int k = 0; k < nv; k++) xs[k] = DATA(x[k]);
  double *zd = DATA(z);
  for (sunindextype i = 0, n = LEN(z); i < n; i++) {
    double s = c[0] * xs[0][i];
    for (int k = 1; k < nv; k++) s += c[k] * xs[k][i];
    zd[i] = s;
  }
  return 0;
}

static int scale_add_multi(int nv, realtype *a, N_Vector x, N_Vector *y, N_Vector *z) {
  const double *ys[SV_MAX_TERMS];
  double *zs[SV_MAX_TERMS];
  if (nv > SV_MAX_TERMS) return -1;
  for (int k = 0; k < nv; k++) ys[k] = DATA(y[k]), zs[k] = DATA(z[k]);
  const double *xd = DATA(x);
  for (sunindextype i = 0, n = LEN(x); i < n; i++) {
    double xi = xd[i];
    for (int k = 0; k < nv; k++) zs[k][i] = a[k] * xi + ys[k][i];
  }
  return 0;
}

static int dot_multi(int nv, N_Vector x, N_Vector *y, realtype *d) {
  for (int k = 0; k < nv; k++) d[k] = dot(x, y[k]);
  return 0;
}

/* ---- vector-array operations ---- */

/* z = a x + b y on n numbers, inlined where n is a constant: CVODES calls
 * this once per sensitivity some 16 times a step, and on 7 numbers a loop
 * of unknown length spent most of its instructions on its set-up (checks
 * that the vectors overlap, the remainder of the pairs). */
static inline __attribute__((always_inline)) void linear_sum_n(const sunindextype n, double a, const double *xd,
                                                                double b, const double *yd, double *zd) {
  for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

static int linear_sum_array(int nv, realtype a, N_Vector *x, realtype b, N_Vector *y, N_Vector *z) {
  for (int k = 0; k < nv; k++) {
    const double *xd = DATA(x[k]), *yd = DATA(y[k]);
    double *zd = DATA(z[k]);
    switch (LEN(z[k])) { /* the state sizes 4 + 2 balls + races (+ 2 for a bushing) */
    case 7: linear_sum_n(7, a, xd, b, yd, zd); break;
    case 9: linear_sum_n(9, a, xd, b, yd, zd); break;
    case 10: linear_sum_n(10, a, xd, b, yd, zd); break;
    case 11: linear_sum_n(11, a, xd, b, yd, zd); break;
    default: linear_sum_n(LEN(z[k]), a, xd, b, yd, zd); break;
    }
  }
  return 0;
}

static int scale_array(int nv, realtype *c, N_Vector *x, N_Vector *z) {
  for (int k = 0; k < nv; k++) scale(c[k], x[k], z[k]);
  return 0;
}

static int const_array(int nv, realtype c, N_Vector *z) {
  for (int k = 0; k < nv; k++) constant(c, z[k]);
  return 0;
}

static int wrms_norm_array(int nv, N_Vector *x, N_Vector *w, realtype *nrm) {
  for (int k = 0; k < nv; k++) nrm[k] = wrms_norm(x[k], w[k]);
  return 0;
}

static int wrms_norm_mask_array(int nv, N_Vector *x, N_Vector *w, N_Vector id, realtype *nrm) {
  for (int k = 0; k < nv; k++) nrm[k] = wrms_norm_mask(x[k], w[k], id);
  return 0;
}

/* Z[j][k] = a[j] X[k] + Y[j][k] */
static int scale_add_multi_array(int nv, int ns, realtype *a, N_Vector *x, N_Vector **y, N_Vector **z) {
  const double *ys[SV_MAX_TERMS];
  double *zs[SV_MAX_TERMS];
  if (ns > SV_MAX_TERMS) return -1;
  for (int k = 0; k < nv; k++) {
    for (int j = 0; j < ns; j++) ys[j] = DATA(y[j][k]), zs[j] = DATA(z[j][k]);
    const double *xd = DATA(x[k]);
    for (sunindextype i = 0, n = LEN(x[k]); i < n; i++) {
      double xi = xd[i];
      for (int j = 0; j < ns; j++) zs[j][i] = a[j] * xi + ys[j][i];
    }
  }
  return 0;
}

/* Z[k] = sum_j c[j] X[j][k] */
static int linear_combination_array(int nv, int ns, realtype *c, N_Vector **x, N_Vector *z) {
  const double *xs[SV_MAX_TERMS];
  if (ns > SV_MAX_TERMS) return -1;
  for (int k = 0; k < nv; k++) {
    for (int j = 0; j < ns; j++) xs[j] = DATA(x[j][k]);
    double *zd = DATA(z[k]);
    for (sunindextype i = 0, n = LEN(z[k]); i < n; i++) {
      double s = c[0] * xs[0][i];
      for (int j = 1; j < ns; j++) s += c[j] * xs[j][i];
      zd[i] = s;
    }
  }
  return 0;
}

void sim_vector_ops_small(N_Vector v) {
  struct _generic_N_Vector_Ops *o = v->ops;
  o->nvlinearsum = linear_sum, o->nvconst = constant, o->nvprod = prod, o->nvdiv = divide;
  o->nvscale = scale, o->nvabs = absolute, o->nvinv = inverse, o->nvaddconst = add_const;
  o->nvdotprod = o->nvdotprodlocal = dot;
  o->nvmaxnorm = o->nvmaxnormlocal = max_norm;
  o->nvwrmsnorm = wrms_norm, o->nvwrmsnormmask = wrms_norm_mask;
  o->nvmin = o->nvminlocal = minimum;
  o->nvwl2norm = wl2_norm;
  o->nvl1norm = o->nvl1normlocal = l1_norm;
  o->nvcompare = compare;
  o->nvinvtest = o->nvinvtestlocal = inv_test;
  o->nvconstrmask = o->nvconstrmasklocal = constr_mask;
  o->nvminquotient = o->nvminquotientlocal = min_quotient;
  o->nvwsqrsumlocal = wsqr_sum, o->nvwsqrsummasklocal = wsqr_sum_mask;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
  o->nvdotprodmulti = dot_multi;
  o->nvlinearsumvectorarray = linear_sum_array;
  o->nvscalevectorarray = scale_array;
  o->nvconstvectorarray = const_array;
  o->nvwrmsnormvectorarray = wrms_norm_array;
  o->nvwrmsnormmaskvectorarray = wrms_norm_mask_array;
  o->nvscaleaddmultivectorarray = scale_add_multi_array;
  o->nvlinearcombinationvectorarray = linear_combination_array;
}
