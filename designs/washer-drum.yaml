# washer-drum.yaml -- a washer-like drum: a heavy, softly mounted rotor
# (22 kg, critical speed 30 rad/s, 10 % damping) with a 4000 g mm load
# unbalance and one 22 g steel ball on a 215 mm race in 300 ml of a thin
# fluid. Its capacity m_b R_b (with the fluid's buoyancy) is 1.03 times
# the unbalance, so the ball only just balances it: at the end of the run
# psi is 0.22 rad off pi and the residual whirl (54 um) above the 47 um
# "balanced" line. A second rig beside the paper's, for the diagnosis's tests
# (tests/test_diagnose_washer.c). Keys, units and ranges:
# docs/design-keys.md.

name: washer-like drum (22 kg, one 22 g ball in a 215 mm race)
rotor:
  mass_kg: 22
  unbalance_g_mm: 4000
  natural_frequency_rad_s: 30
  damping_ratio: 0.1
ball:
  density_kg_m3: 7850
  mass_g: 22
  diameter_mm: 17.5
  track_radius_mm: 215
  start_psi_rad: 2.5
fluid:
  density_kg_m3: 1050
  viscosity_mm2_s: 3
  volume_ml: 300
  beta_fl: 5e-3
drag:
  law: wall
  wall_kappa0: 4.9
  wall_kappa_inf: 1.6
  wall_re_t: 1000
friction:
  model: coulomb
  mu: 3e-4
  v_eps_m_s: 1e-4
drive:
  accel_rad_s2: 4
  nominal_rad_s: 60
  end_s: 40
virtual_mass:
  enabled: true
  ca: 2
solver:
  rtol: 1e-6
  atol_m: 1e-9
  atol_rad: 1e-6
  output_dt_s: 0.01
  max_steps: 200000
