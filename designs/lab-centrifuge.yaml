# lab-centrifuge.yaml -- the reference rig: the seed paper's test rig with the
# gaps filled as docs/model.md section 6 fixes them. Every part of the
# project (tests, fits, reports) means this rig when it says "reference".
# Keys, units and ranges: docs/design-keys.md.

name: lab centrifuge (seed paper's test rig, docs/model.md section 6)

# Rotor. unbalance and natural frequency: paper (omega_1 = 50 rad/s is the
# translational mode with balls and fluid aboard; m_u r_u = 512 g mm matches
# the ball's capacity, eq. 9). Mass and damping ratio: docs/model.md assumptions
# (M_r = rotor, shaft and motor stator on the bushings; elastomer bushings
# damp strongly). k = M_tot omega_1^2 follows from them.
rotor:
  mass_kg: 2.90
  unbalance_g_mm: 512
  natural_frequency_rad_s: 50
  damping_ratio: 0.08

# Ball. One ball of 7.6 g: paper. Density (bearing steel), diameter (from
# mass and density), track radius (from eq. 9, (rho_b - rho_fl) V R_b =
# 512 g mm) and start at psi = pi, at rest: docs/model.md.
ball:
  density_kg_m3: 7850
  mass_g: 7.6
  diameter_mm: 12.27
  track_radius_mm: 74.6
  start_psi_rad: 3.14159265358979

# Fluid. Density, viscosity and the spin-up coefficient beta_fl of eq. (5):
# paper. Volume in the annulus: docs/model.md assumption (annulus partly filled).
fluid:
  density_kg_m3: 760
  viscosity_mm2_s: 0.65
  volume_ml: 60
  beta_fl: 720e-6

# Drag. The wall-contact stand-in for Jan & Chen's curve, with its constants:
# docs/model.md section 3 (the paper's fitted formula is not available).
drag:
  law: wall
  wall_kappa0: 4.9
  wall_kappa_inf: 1.6
  wall_re_t: 1000

# Friction. Coulomb as in the paper; mu and the tanh regularisation speed:
# docs/model.md assumptions (small, as the paper found friction had little effect).
friction:
  model: coulomb
  mu: 1.5e-4
  v_eps_m_s: 1e-4

# Drive. Linear ramp 0 -> 70 rad/s at 6 rad/s^2 (nominal at 11.667 s), held
# to 25 s: nominal speed from the paper, ramp shape from its fig. 9 (docs/model.md).
drive:
  accel_rad_s2: 6
  nominal_rad_s: 70
  end_s: 25

# Virtual mass of the ball in the fluid, C_A = 2 for a ball touching a wall:
# paper.
virtual_mass:
  enabled: true
  ca: 2

# Solver: the schema defaults, written out so a run of this file does not
# change when a default does. output_dt 0.01 s is 4 samples per camera frame
# (the paper's camera runs at 25 frames per second).
solver:
  rtol: 1e-6
  atol_m: 1e-9
  atol_rad: 1e-6
  output_dt_s: 0.01
  max_steps: 100000
