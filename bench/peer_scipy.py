#!/usr/bin/python3
"""peer_scipy.py -- the reference rig's run-up in plain SciPy beside autobal's.

The same equations as src/model (docs/model.md section 2) for the reference rig
(designs/lab-centrifuge.yaml: one ball, one fluid ring, wall drag law,
Coulomb friction regularised by tanh, virtual mass C_A = 2), written as a
SciPy user would: rotor-frame state (u, v, u', v', psi, omega_b, omega_fl),
the 4x4 mass-matrix system solved twice per evaluation (frictionless for the
normal load, then with friction), LSODA at the design's tolerances, the run
split at the ramp's kink as autobal splits it, output every 0.01 s.

usage: /usr/bin/python3 bench/peer_scipy.py (Debian's Python, which has python3-scipy)
       [BENCH_SIMULATE] [scipy_runs]
  BENCH_SIMULATE: the built bench_simulate (default build/bench/bench_simulate),
  run from the repository root. Prints both times per run-up, in-process, one
  core, the ratio, and both synchronisation delays (they must agree).
"""
import math
import re
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

# designs/lab-centrifuge.yaml in SI units
M_R, UNBALANCE, OMEGA_1, ZETA = 2.90, 512e-6, 50.0, 0.08
RHO_B, M_B, D, R, PSI0 = 7850.0, 7.6e-3, 12.27e-3, 74.6e-3, 3.14159265358979
RHO_FL, NU, V_FL, BETA = 760.0, 0.65e-6, 60e-6, 720e-6
KAPPA0, KAPPA_INF, RE_T = 4.9, 1.6, 1000.0
MU, V_EPS = 1.5e-4, 1e-4
ACCEL, NOMINAL, END = 6.0, 70.0, 25.0
CA = 2.0
RTOL, ATOL_M, ATOL_RAD, OUTPUT_DT = 1e-6, 1e-9, 1e-6, 0.01
G = 9.81

V = math.pi * D**3 / 6
AREA = math.pi * D**2 / 4
M_E = (RHO_B - RHO_FL) * V
RHO_V = RHO_FL * V
ADDED = CA * RHO_V
M_APP = M_B - RHO_V
M_FL = RHO_FL * V_FL
J_FL = M_FL * R * R
M_TOT = M_R + M_FL + M_B
K = M_TOT * OMEGA_1**2
C = 2 * ZETA * math.sqrt(K * M_TOT)
T_NOMINAL = NOMINAL / ACCEL


def drive(t):
    if t < T_NOMINAL:
        return ACCEL * t, ACCEL
    return NOMINAL, 0.0


def morrison_remainder(re_):
    a = re_ / 5.0
    x = re_ / 263000.0
    return (2.6 * a / (1 + a**1.52) + 0.411 * x**0.06 / (x**8 + 1)
            + 0.25 * (re_ / 1e6) / (1 + re_ / 1e6))


def drag_force(v):
    speed = abs(v)
    re_ = speed * D / NU
    wall = KAPPA_INF + (KAPPA0 - KAPPA_INF) / (1 + re_ / RE_T)
    speed_cd = wall * (24 * NU / D + speed * morrison_remainder(re_))
    return 0.5 * RHO_FL * AREA * speed_cd * v


def rhs(t, y):
    u, v, ud, vd, psi, wb, wfl = y
    om, al = drive(t)
    w, wd = complex(u, v), complex(ud, vd)
    acc_known = 2j * om * wd + 1j * al * w - om * om * w
    c, s = math.cos(psi), math.sin(psi)
    e_psi = complex(c, s)
    rotor = (UNBALANCE * (om * om - 1j * al) - (K * w + C * (wd + 1j * om * w))
             - M_TOT * acc_known + M_E * R * wb * wb * e_psi)
    drag = drag_force(R * (wfl - wb))
    a = np.array([[M_TOT, 0, -M_E * R * s, 0],
                  [0, M_TOT, M_E * R * c, 0],
                  [-M_APP * s, M_APP * c, (M_B + ADDED) * R, -(RHO_V + ADDED) * R],
                  [0, 0, -ADDED * R * R, J_FL + ADDED * R * R]])
    b = np.array([rotor.real, rotor.imag,
                  drag - M_APP * (acc_known * e_psi.conjugate()).imag,
                  BETA * (om - wfl) - R * drag])
    acc = np.linalg.solve(a, b)
    a_n = ((complex(acc[0], acc[1]) + acc_known) * e_psi.conjugate()).real
    n_r = M_B * R * wb * wb - RHO_V * R * wfl * wfl - M_APP * a_n
    normal = math.hypot(max(n_r, 0.0), M_E * G)
    b[2] += -MU * normal * math.tanh(R * (wb - om) / V_EPS)
    acc = np.linalg.solve(a, b)
    return [ud, vd, acc[0], acc[1], wb - om, acc[2], acc[3]]


def run_up():
    """Ball speed on the output grid; LSODA, split at the ramp's kink."""
    atol = [ATOL_M] * 4 + [ATOL_RAD] * 3
    grid = np.arange(0, END + 1e-9, OUTPUT_DT)
    first = np.append(grid[grid < T_NOMINAL], T_NOMINAL)  # the kink's state starts part 2
    y0 = [0, 0, 0, 0, PSI0, 0, 0]
    a = solve_ivp(rhs, (0, T_NOMINAL), y0, method="LSODA", t_eval=first, rtol=RTOL, atol=atol)
    b = solve_ivp(rhs, (T_NOMINAL, END), a.y[:, -1], method="LSODA", t_eval=grid[grid >= T_NOMINAL],
                  rtol=RTOL, atol=atol)
    a_t, a_speed = a.t[:-1], a.y[5][:-1]
    return np.concatenate([a_t, b.t]), np.concatenate([a_speed, b.y[5]]), a.nfev + b.nfev



def sync_delay(t, speed):
    """docs/model.md section 5, as src/solve/metrics.c reads it from the samples."""
    band = 0.01 * NOMINAL
    out = [i for i in range(len(t)) if t[i] >= T_NOMINAL - 1e-12 and abs(speed[i] - NOMINAL) > band]
    if not out:
        return 0.0
    i = out[-1]
    if i + 1 >= len(t):
        return t[-1] - T_NOMINAL
    a, b = abs(speed[i] - NOMINAL) - band, abs(speed[i + 1] - NOMINAL) - band
    return t[i] + a / (a - b) * (t[i + 1] - t[i]) - T_NOMINAL


def autobal_run(bench):
    out = subprocess.run([bench, "designs/lab-centrifuge.yaml", "50", "--no-reference"],
                         check=True, capture_output=True, text=True).stdout
    ms = float(re.search(r"([0-9.]+) ms CPU", out).group(1))
    delay = float(re.search(r"sync_delay ([0-9.]+) s", out).group(1))
    return ms, delay, out


def main():
    bench = sys.argv[1] if len(sys.argv) > 1 else "build/bench/bench_simulate"
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    best, delay, nfev = math.inf, math.nan, 0
    for _ in range(runs):
        c0 = time.process_time()
        t, speed, nfev = run_up()
        best = min(best, time.process_time() - c0)
        delay = sync_delay(t, speed)
    ms, ab_delay, out = autobal_run(bench)
    print(f"SciPy LSODA: {1e3 * best:.0f} ms CPU per run-up (best of {runs}), {nfev} RHS evaluations, "
          f"sync_delay {delay:.4f} s")
    print(f"autobal:     {ms:.2f} ms CPU per run-up (50 runs), sync_delay {ab_delay:.4f} s")
    print("  " + out.splitlines()[1])
    print(f"ratio SciPy / autobal, in-process: {1e3 * best / ms:.0f}x")


if __name__ == "__main__":
    main()
