/* linsolve.h -- LU with partial pivoting for the small mass-matrix systems. */
#ifndef AB_MODEL_LINSOLVE_H
#define AB_MODEL_LINSOLVE_H

/* Factor the n x n row-major matrix a in place; piv gets the row order.
 * Returns 0, or -1 if a pivot vanishes. */
int lin_factor(int n, double *a, int *piv);
/* Solve with the factors; b is overwritten by the solution. */
void lin_solve(int n, const double *lu, const int *piv, double *b);

#endif
