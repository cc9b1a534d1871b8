/* fluid.h -- spin-up of the fluid ring by the annulus walls (paper eq. 5),
 * with the optional Ekman law beta(Omega) = beta sqrt(Omega / Omega_ref). */
#ifndef AB_MODEL_FLUID_H
#define AB_MODEL_FLUID_H

#include "params.h"

/* Spin-up coefficient of race r at rotor speed omega, N m s/rad. */
double fluid_beta(const mdl_params *p, const mdl_race *r, double omega);
/* Torque of the walls on the ring, N m. */
double fluid_spinup_torque(const mdl_params *p, const mdl_race *r, double omega, double omega_fl);
/* Ekman transfer of beta to another fluid at the same geometry and speed:
 * beta scales as rho_fl sqrt(nu). */
double fluid_beta_transfer(double beta_ref, double rho_ref, double nu_ref, double rho, double nu);

#endif
