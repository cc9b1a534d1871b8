# two-ball-spindle.yaml -- a small spindle with two balls in one race: a
# rig of a user's own, not the paper's. Two 5 g steel balls balance a 300 g mm
# unbalance with a capacity 2 m_e R_b = 396 g mm, so they cannot both sit
# at pi: they settle symmetrically at psi = pi +- D with cos D = m_u r_u /
# (2 m_e R_b) = 0.757, D = 0.712 rad (docs/model.md section 5).
# Keys, units and ranges: docs/design-keys.md.

name: two-ball spindle (two 5 g balls, one race)

# Rotor: 1.2 kg on its supports, critical speed 80 rad/s.
rotor:
  mass_kg: 1.2
  unbalance_g_mm: 300
  natural_frequency_rad_s: 80
  damping_ratio: 0.08

# Two equal balls in one race; the second starts just touching the first
# (ball.spacing_rad left to its default). Per-ball values would go in a
# list under balls: (balls.0.*, balls.1.*), see docs/design-keys.md.
ball:
  count: 2
  races: 1
  density_kg_m3: 7850
  mass_g: 5
  track_radius_mm: 45
  start_psi_rad: 3.14159265358979
  # The oil film squeezed out between two balls damps their impact: at the
  # default 2 N s/m the pair, meeting again at 3.8 s, bounced for two
  # seconds, 0.3 mm apart at random in the drive's noise (a fit then sat at
  # twice the camera's noise there); at 20 N s/m the contact is over-
  # damped (critical is 2 sqrt(k m_red) = 14 N s/m).
  contact_damping_n_s_m: 20

# 10 cSt silicone oil (PMX-200 10 cSt, data/fluids.csv).
fluid:
  density_kg_m3: 935
  viscosity_mm2_s: 10
  volume_ml: 20
  beta_fl: 1.5e-3

drag:
  law: wall

friction:
  model: coulomb
  mu: 1.5e-4

# Ramp 0 -> 150 rad/s at 10 rad/s^2 (nominal at 15 s), held to 25 s.
drive:
  accel_rad_s2: 10
  nominal_rad_s: 150
  end_s: 25

virtual_mass:
  enabled: true
  ca: 2

# Tighter than the default 1e-6: the two balls run together until past the
# critical speed and then part, and when they part psi depends on
# everything before it (d psi / d ln beta_fl ~ 80 rad at 11 s), integration
# error included: at 1e-6 it leaves ~0.02 rad there, above a camera's
# noise; at 1e-8, 0.002 rad, for 10 % more steps.
solver:
  rtol: 1e-8
