/* fluid.c -- the rigid-ring fluid of docs/model.md §2 and the Ekman option of §4. */
#include "fluid.h"

double fluid_beta(const mdl_params *p, const mdl_race *r, double omega) {
  if (!p->ekman_on) return r->beta;
  /* Linear Ekman spin-up: the boundary layer thins as 1/sqrt(Omega). */
  return r->beta * sqrt(fabs(omega) / p->omega_ref);
}

double fluid_spinup_torque(const mdl_params *p, const mdl_race *r, double omega, double omega_fl) {
  return fluid_beta(p, r, omega) * (omega - omega_fl);
}

double fluid_beta_transfer(double beta_ref, double rho_ref, double nu_ref, double rho, double nu) {
  return beta_ref * (rho / rho_ref) * sqrt(nu / nu_ref);
}
