/* small_dense.c -- the Newton systems (I - gamma J) x = b of CVODES's BDF
 * steps, 7 to 20 unknowns: a dense LU linear solver, and the dense
 * matrix's arithmetic, both compiled with the project.
 *
 * Why: as for small_vector.c, Debian's libsundials is built without
 * optimisation; its dense LU substitution (SUNDlsMat_denseGETRS) alone was
 * 8 % of a run-up's instructions and the factorisation, copy and shift of
 * the matrix another 3 %. The matrix stays a SUNDIALS dense matrix
 * (column-major, same ID), so CVODES's difference-quotient Jacobian fills
 * it as before; only its table of operations differs, and its clones (the
 * Jacobian CVODES saves between setups) get the same table.
 *
 * The factorisation is LAPACK's getrf order: partial pivoting by column,
 * row swaps across the whole matrix, multipliers stored below the diagonal.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sim_impl.h"

/* ---- matrix operations ---- */

static int mat_zero(SUNMatrix a) {
  memset(SM_DATA_D(a), 0, sizeof(double) * (size_t)SM_LDATA_D(a));
  return 0;
}

static int mat_copy(SUNMatrix a, SUNMatrix b) { /* b = a */
  memcpy(SM_DATA_D(b), SM_DATA_D(a), sizeof(double) * (size_t)SM_LDATA_D(a));
  return 0;
}

static int mat_scale_add_identity(realtype c, SUNMatrix a) { /* a = c a + I */
  sunindextype n = SM_COLUMNS_D(a);
  double *d = SM_DATA_D(a);
  for (sunindextype k = 0; k < n * n; k++) d[k] *= c;
  for (sunindextype j = 0; j < n; j++) d[j * n + j] += 1.0;
  return 0;
}

static SUNMatrix mat_clone(SUNMatrix a) {
  SUNMatrix b = SUNDenseMatrix(SM_ROWS_D(a), SM_COLUMNS_D(a), a->sunctx);
  if (b) sim_dense_matrix_ops(b);
  return b;
}

void sim_dense_matrix_ops(SUNMatrix a) {
  a->ops->zero = mat_zero;
  a->ops->copy = mat_copy;
  a->ops->scaleaddi = mat_scale_add_identity;
  a->ops->clone = mat_clone;
}

/* ---- linear solver ---- */

typedef struct lu_content {
  sunindextype n;
  sunindextype *piv; /* row swapped with row k at step k */
  sunindextype last_flag;
} lu_content;

static SUNLinearSolver_Type lu_type(SUNLinearSolver ls) { (void)ls; return SUNLINEARSOLVER_DIRECT; }
static SUNLinearSolver_ID lu_id(SUNLinearSolver ls) { (void)ls; return SUNLINEARSOLVER_CUSTOM; }
static int lu_initialize(SUNLinearSolver ls) { ((lu_content *)ls->content)->last_flag = 0; return 0; }
static sunindextype lu_last_flag(SUNLinearSolver ls) { return ((lu_content *)ls->content)->last_flag; }

/* Factor a in place; a vanishing pivot is SUNDIALS's recoverable
 * SUNLS_LUFACT_FAIL (CVODES then retries with a smaller step). */
static int lu_setup(SUNLinearSolver ls, SUNMatrix m) {
  lu_content *c = ls->content;
  sunindextype n = c->n;
  double *a = SM_DATA_D(m);
  for (sunindextype k = 0; k < n; k++) {
    double *col = a + k * n;
    sunindextype p = k;
    for (sunindextype i = k + 1; i < n; i++)
      if (fabs(col[i]) > fabs(col[p])) p = i;
    c->piv[k] = p;
    if (col[p] == 0) return (int)(c->last_flag = SUNLS_LUFACT_FAIL);
    if (p != k)
      for (sunindextype j = 0; j < n; j++) {
        double t = a[j * n + k];
        a[j * n + k] = a[j * n + p], a[j * n + p] = t;
      }
    double inv = 1.0 / col[k];
    for (sunindextype i = k + 1; i < n; i++) col[i] *= inv;
    for (sunindextype j = k + 1; j < n; j++) {
      double *cj = a + j * n, f = cj[k];
      if (f != 0)
        for (sunindextype i = k + 1; i < n; i++) cj[i] -= f * col[i];
    }
  }
  return (int)(c->last_flag = 0);
}

/* The substitutions of lu_solve, inlined where n is a constant so that
 * the compiler unrolls them for the common sizes; the same operations in
 * the same order whatever n, so the same bits. */
static inline __attribute__((always_inline)) void lu_substitute(const int n, const double *a,
                                                                 const sunindextype *piv, double *v) {
  for (int k = 0; k < n; k++) {
    int p = (int)piv[k];
    double t = v[k];
    v[k] = v[p], v[p] = t;
  }
  for (int k = 0; k < n; k++) {
    const double *col = a + k * n;
    double vk = v[k];
    for (int i = k + 1; i < n; i++) v[i] -= col[i] * vk;
  }
  for (int k = n - 1; k >= 0; k--) {
    const double *col = a + k * n;
    double vk = v[k] / col[k];
    v[k] = vk;
    for (int i = 0; i < k; i++) v[i] -= col[i] * vk;
  }
}

/* x = A^-1 b with the factors, in a local copy (n <= MDL_MAX_STATE): the
 * compiler then need not assume that x and the factors overlap. One run-up
 * solves it once per Newton iteration and once more per sensitivity. */
static int lu_solve(SUNLinearSolver ls, SUNMatrix m, N_Vector x, N_Vector b, realtype tol) {
  (void)tol;
  const lu_content *c = ls->content;
  const int n = (int)c->n;
  const double *a = SM_DATA_D(m), *bd = N_VGetArrayPointer(b);
  double v[MDL_MAX_STATE];
  for (int i = 0; i < n; i++) v[i] = bd[i];
  switch (n) { /* n = 4 + 2 balls + races + 2 for a bushing: 7, 9, 10, 11 */
  case 7: lu_substitute(7, a, c->piv, v); break;
  case 9: lu_substitute(9, a, c->piv, v); break;
  case 10: lu_substitute(10, a, c->piv, v); break;
  case 11: lu_substitute(11, a, c->piv, v); break;
  default: lu_substitute(n, a, c->piv, v); break;
  }
  double *xd = N_VGetArrayPointer(x);
  for (int i = 0; i < n; i++) xd[i] = v[i];
  ((lu_content *)ls->content)->last_flag = 0;
  return 0;
}

static int lu_free(SUNLinearSolver ls) {
  if (!ls) return 0;
  if (ls->content) free(((lu_content *)ls->content)->piv), free(ls->content);
  ls->content = NULL;
  SUNLinSolFreeEmpty(ls);
  return 0;
}

SUNLinearSolver sim_dense_solver(SUNMatrix a, SUNContext sunctx) {
  if (SM_COLUMNS_D(a) > MDL_MAX_STATE) return NULL;
  SUNLinearSolver ls = SUNLinSolNewEmpty(sunctx);
  if (!ls) return NULL;
  ls->ops->gettype = lu_type, ls->ops->getid = lu_id, ls->ops->initialize = lu_initialize;
  ls->ops->setup = lu_setup, ls->ops->solve = lu_solve, ls->ops->lastflag = lu_last_flag;
  ls->ops->free = lu_free;
  lu_content *c = calloc(1, sizeof *c);
  ls->content = c;
  if (c) c->n = SM_COLUMNS_D(a), c->piv = malloc(sizeof(sunindextype) * (size_t)c->n);
  if (!c || !c->piv) return lu_free(ls), NULL;
  return ls;
}
