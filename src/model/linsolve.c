/* linsolve.c -- Doolittle LU with partial pivoting, for n <= 18.
 * The mass matrix is not symmetric (docs/model.md's fluid row carries only the
 * virtual-mass reaction), so Cholesky does not apply. */
#include "linsolve.h"

#include <math.h>

/* The 2 x 2 system of one ball in one race, unrolled: the same pivoting
 * and operations as the loops below. */
static int factor2(double *a, int *piv) {
  piv[0] = 0, piv[1] = 1;
  if (fabs(a[2]) > fabs(a[0])) {
    double t0 = a[0], t1 = a[1];
    a[0] = a[2], a[1] = a[3], a[2] = t0, a[3] = t1;
    piv[0] = 1, piv[1] = 0;
  }
  if (a[0] == 0.0) return -1;
  a[2] /= a[0];
  a[3] -= a[2] * a[1];
  return a[3] == 0.0 ? -1 : 0;
}

int lin_factor(int n, double *a, int *piv) {
  if (n == 2) return factor2(a, piv);
  for (int i = 0; i < n; i++) piv[i] = i;
  for (int col = 0; col < n; col++) {
    int best = col;
    for (int r = col + 1; r < n; r++)
      if (fabs(a[r * n + col]) > fabs(a[best * n + col])) best = r;
    if (a[best * n + col] == 0.0) return -1;
    if (best != col) {
      for (int c = 0; c < n; c++) {
        double t = a[col * n + c];
        a[col * n + c] = a[best * n + c];
        a[best * n + c] = t;
      }
      int t = piv[col]; piv[col] = piv[best]; piv[best] = t;
    }
    double inv = 1.0 / a[col * n + col];
    for (int r = col + 1; r < n; r++) {
      double f = a[r * n + col] * inv;
      if (f == 0.0) continue;
      a[r * n + col] = f;
      for (int c = col + 1; c < n; c++) a[r * n + c] -= f * a[col * n + c];
    }
  }
  return 0;
}

void lin_solve(int n, const double *lu, const int *piv, double *b) {
  if (n == 2) {
    double x0 = b[piv[0]], x1 = b[piv[1]] - lu[2] * b[piv[0]];
    x1 /= lu[3];
    b[0] = (x0 - lu[1] * x1) / lu[0], b[1] = x1;
    return;
  }
  double x[32];
  for (int i = 0; i < n; i++) x[i] = b[piv[i]];
  for (int i = 0; i < n; i++)
    for (int c = 0; c < i; c++) x[i] -= lu[i * n + c] * x[c];
  for (int i = n - 1; i >= 0; i--) {
    for (int c = i + 1; c < n; c++) x[i] -= lu[i * n + c] * x[c];
    x[i] /= lu[i * n + i];
  }
  for (int i = 0; i < n; i++) b[i] = x[i];
}
