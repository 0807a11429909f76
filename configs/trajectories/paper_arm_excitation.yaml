# The paper's two-link flexible-joint arm and gains (configs/paper/baseline.yaml) on
# an identification excitation instead of sin(2 pi t): the periodic Fourier series of
# Swevers et al. (1997), 0.1 Hz base, 5 harmonics (0.1..0.5 Hz), drawn coefficients.
name: paper_arm_excitation
description: >-
  Paper arm and gains, every estimate from 0, tracking a 5-harmonic Fourier-series
  excitation (base 0.1 Hz, peak deviation 1 rad per joint) drawn with seed 1 and
  scaled into the URDF's limits; the run starts on q_d(0), q_m = q + K^-1 G(q).

robot:
  urdf: ../../urdf/two_link_fj.urdf   # relative to this file; or `name: ur5` for example-robot-data
  gravity: [0.0, -9.8, 0.0]           # [m/s^2]; the arm moves in the vertical x-y plane

joints:
  stiffness: 100.0          # K [N.m/rad], one value for all joints or a list
  motor_inertia: 0.0197     # J [kg.m^2]

reference:
  # q_i = q_i0 + sum_l a_il/(w l) sin(w l t) - b_il/(w l) cos(w l t), w = 2 pi base_frequency.
  # No initial_state: the run starts on q_d(0), q_d'(0) (q_m at static equilibrium).
  type: excitation
  base_frequency: 0.1       # [Hz]: period 10 s
  harmonics: 5
  offset: 0.0               # [rad], the mean of q_d over a period
  draw:
    seed: 1
    amplitude: 1.0          # [rad], peak |q - offset| (as the paper's amplitude), less if the limits say so
    margin: 0.05            # of each joint's range at each end, and 5 % below its velocity limit

controller:
  type: adaptive_dsc
  gains:                    # a number (all joints), a list, or {schedule: sin, amplitude: A, omega: w}
    Lambda1: 60.0           # [1/s]
    Lambda2: 60.0           # [N.m.s/rad]
    Lambda3: 150.0          # [1/s]
    Lambda4: 5.0            # [N.m.s/rad]
    tau1: 0.001             # [s]
    tau2: 0.001             # [s]
    Gamma1: 5.0e-5
    Gamma2: 5.0e-5
    Gamma3: 5.0e-5
    Gamma4: 5.0e-5
    eta1: 5.0e-4
    eta2: 5.0e-4
    eta3: 5.0e-4
    eta4: 5.0e-4
  theta_hat0:
    fraction: 0.0           # of the nominal theta1..theta4; or theta1: [...], ..., theta4: [...]
  # projection:             # optional, off by default (eq. 38 as printed): keep estimates in intervals, e.g.
  #   theta4: {lower_fraction: 0.75, upper_fraction: 2.0}   # of nominal; or {lower: [...], upper: [...]}
  # (theta1..theta4 each optional; configs/paper/bounded/ uses it)

simulation:
  duration: 5.0             # [s]
  mode: continuous          # continuous (co-simulation) or sampled (Controller.step at sample_rate)
  method: BDF               # stiff integrator: BDF, Radau or LSODA
  rtol: 1.0e-6
  atol: 1.0e-8
  output_rate: 1000.0       # [Hz], rows of timeseries.csv
