/* bushing.c -- frequency-dependent elastomer bushings (docs/model.md §4).
 *
 * A standard linear solid per direction: the static spring k (= k_1) in
 * parallel with a Maxwell branch k_2 -- c_2. The branch's internal
 * displacement s obeys c_2 s' = k_2 (x - s) in the fixed frame; with
 * s = sigma e^{i phi_R} that is c_2 (sigma' + i Omega sigma) = k_2 (w - sigma).
 * At low frequency the branch relaxes (stiffness k_1), at high frequency it
 * adds k_2: the bushing stiffens and damps most near omega ~ k_2 / c_2.
 */
#include "rotor.h"

double complex bushing_internal_rate(const mdl_params *p, double complex w, double complex sigma,
                                     double omega) {
  return p->k2 / p->c2 * (w - sigma) - I * omega * sigma;
}
