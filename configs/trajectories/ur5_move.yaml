# UR5 (example-robot-data) with flexible joints (configs/ur5_fj.yaml: K, J, gains) on
# point-to-point moves instead of a sinusoid: three targets reached in turn by
# time-optimal, jerk-limited moves (ruckig) at 0.3 of the URDF's velocity limits.
name: ur5_move
description: >-
  UR5 with harmonic-drive joint flexibility, estimates from 50 % of nominal, the gains
  of configs/ur5_fj.yaml; from q0 = (0, -1.2, 1.5, -1.9, -1.57, 0) rad through two
  postures and back to q0, each move time-optimal under |dq| <= 0.3 v_URDF,
  |ddq| <= 2/s |dq|max, |dddq| <= 10/s |ddq|max, resting 0.5 s at each target.

robot:
  name: ur5                 # example-robot-data's ur5_robot.urdf; `urdf: path` works the same
  gravity: [0.0, 0.0, -9.81]  # [m/s^2], base z up

joints:
  # K [N.m/rad]: the joint's torsional stiffness. UR joints are strain-wave
  # (harmonic-drive) gears, ratio 101: joints 1-3 are UR "size 3" (150 N.m,
  # a size-25/32 gear), joints 4-6 "size 1" (28 N.m, a size-14 gear). Harmonic
  # Drive's catalogue stiffness of those sizes is K1..K3 = 2.0e4..4.4e4 and
  # 2.9e3..4.7e3 N.m/rad (low-torque to high-torque region). We take the
  # low-torque value K1: tracking about a posture works at small torques, and
  # the joint's bearings and flanges only add compliance. Known to a factor ~2.
  stiffness: [20000.0, 20000.0, 20000.0, 3000.0, 3000.0, 3000.0]
  # J [kg.m^2]: rotor inertia reflected through the gear, J = N^2 J_rotor with
  # N = 101 and J_rotor (motor rotor + wave generator) ~ 2e-5 kg.m^2 for the
  # size-3 drive, ~ 5e-6 kg.m^2 for size 1: 0.20 and 0.05 kg.m^2. Same order as
  # the 0.1 kg.m^2 "armature" of MuJoCo Menagerie's UR5e model.
  motor_inertia: [0.20, 0.20, 0.20, 0.05, 0.05, 0.05]

initial_state:
  # q: the move's start, at rest; q_m = q + K^-1 G(q) (left out: static equilibrium).
  q: [0.0, -1.2, 1.5, -1.9, -1.57, 0.0]                              # [rad]

reference:
  # Every target keeps the elbow bent and wrist 2 away from 0 (no singularity) and lies
  # well inside the URDF's limits.
  type: move
  positions:                # [rad], the targets in order
    - [0.5, -1.0, 1.2, -1.6, -1.3, 0.4]
    - [-0.4, -1.5, 1.8, -2.2, -1.8, -0.3]
    - [0.0, -1.2, 1.5, -1.9, -1.57, 0.0]
  start_time: 0.2           # [s] at rest on q0 first
  dwell: 0.5                # [s] at rest on each target
  velocity_scale: 0.3       # of the URDF's <limit velocity> (3.15, 3.2 rad/s): 0.945, 0.96 rad/s
  # max_acceleration and max_jerk left out: 2/s x the velocity limit, 10/s x the acceleration limit

controller:
  type: adaptive_dsc
  # Printed by (docs/gain_selection.md explains each step):
  #   fjdsc gains configs/ur5_fj.yaml --bandwidth 20
  # a bandwidth ladder per joint (Lambda1 = w, Lambda2 = rho w d, Lambda3 = rho^2 w,
  # Lambda4 = rho^3 w J, tau = 1/(rho^4 w), rho = 3) with w raised where the filter
  # lag K tau w_ref / (Lambda1 Lambda2) would exceed 0.5 % of the amplitude; Gamma
  # normalised to a 1 s adaptation time along the reference and bounded so that no
  # estimate moves by more than its own size in 1 s; eta to a 1 % bias (eta2 also
  # holding K-hat^-1 within 2x of K^-1 against the filter-lag drift).
  gains:
    Lambda1: [35.54, 26.17, 39.37, 33.8, 33.42, 85.89]  # [1/s]
    Lambda2: [122.8, 181.3, 100.1, 24.45, 25.01, 4.416]  # [N.m.s/rad]
    Lambda3: [319.9, 235.5, 354.3, 304.2, 300.8, 773]  # [1/s]
    Lambda4: [191.9, 141.3, 212.6, 45.62, 45.12, 116]  # [N.m.s/rad]
    tau1: [0.0003474, 0.0004718, 0.0003136, 0.0003653, 0.0003694, 0.0001437]  # [s]
    tau2: [0.0003474, 0.0004718, 0.0003136, 0.0003653, 0.0003694, 0.0001437]  # [s]
    Gamma1: [2.187, 0.02731, 1.623, 17.07, 0.006746, 7.342, 0.006746, 0.359, 0.02504, 0.1153, 2.299, 0.006746, 0.5832, 0.006746, 0.05671, 0.01699, 0.01032, 0.006746, 0.006746, 0.06811, 0.006746, 0.006746, 0.018, 0.01549, 0.01113, 0.0054, 0.005972, 0.006746, 0.1442, 0.006153, 0.006811, 0.003809, 0.001824, 0.00228, 0.002493, 0.002344]  # one per base parameter
    Gamma2: [0.0001012, 8.519e-06, 2.553e-05, 0.0006936, 0.0007074, 0.0001359]
    Gamma3: [3.371e+09, 5.442e+07, 4.759e+08, 3.954e+07, 3.91e+07, 1.005e+08]
    Gamma4: [2.61, 0.6625, 1.529, 0.1781, 0.1761, 0.2635]
    eta1: 0.0003648
    eta2: 14.14
    eta3: 2.966e-12
    eta4: 0.0001233
  theta_hat0:
    fraction: 0.5           # every estimate (beta, K^-1, K, J) starts at 50 % of its true value

simulation:
  duration: 6.0             # [s]: the last target is reached at 4.91 s; the steady metrics are over the last second
  mode: continuous
  method: BDF
  rtol: 1.0e-6
  atol: 1.0e-8
  output_rate: 500.0        # [Hz]
