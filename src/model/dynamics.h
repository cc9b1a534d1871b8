/* dynamics.h -- the right-hand side y' = f(t, y) of the balancer.
 *
 * State (rotor-fixed frame for the rotor, see rotor.h):
 *   y[0..3]            u, v, u', v'     rotor centre, m and m/s
 *   y[4+2k], y[5+2k]   psi_k, omega_b,k ball k: angle relative to the rotor
 *                                        (rad), absolute speed (rad/s)
 *   y[4+2nb+j]         omega_fl,j       fluid ring of race j, rad/s
 *   then, with bushing viscoelasticity, sigma_u, sigma_v (m).
 * Every evaluation solves the (2 + nb + nr)-square mass-matrix system of
 * docs/model.md §2 twice: without friction to get the normal load, then with it.
 */
#ifndef AB_MODEL_DYNAMICS_H
#define AB_MODEL_DYNAMICS_H

#include "drive.h"
#include "params.h"

#define MDL_MAX_STATE (4 + 3 * AB_MAX_BALLS + 2)

static inline int mdl_psi_index(int k) { return 4 + 2 * k; }
static inline int mdl_ball_speed_index(int k) { return 5 + 2 * k; }
static inline int mdl_fluid_index(const mdl_params *p, int j) { return 4 + 2 * p->n_balls + j; }
static inline int mdl_bushing_index(const mdl_params *p) { return 4 + 2 * p->n_balls + p->n_races; }

/* What an evaluation also knows, for output. */
typedef struct mdl_aux {
  double phi, omega, alpha;            /* drive */
  double normal[AB_MAX_BALLS];         /* total contact load N, N */
  double re[AB_MAX_BALLS];             /* |v_rel| d / nu with fluid speed (eq. 7) */
  double cd[AB_MAX_BALLS];             /* C_D(Re) */
  double drag[AB_MAX_BALLS];           /* drag force, N */
  double friction[AB_MAX_BALLS];       /* friction force, N */
} mdl_aux;

int mdl_state_size(const mdl_params *p);
/* docs/model.md §6: rotor centred at rest, fluid at rest, balls at rest at start_psi. */
void mdl_initial_state(const mdl_params *p, double *y);
/* ydot = f(t, y); aux may be NULL. Returns 0, or 1 if the mass matrix is
 * singular (recoverable for CVODES: it retries with a smaller step). */
int mdl_rhs(const mdl_params *p, const mdl_drive *drive, double t, const double *y,
            double *ydot, mdl_aux *aux);

#endif
