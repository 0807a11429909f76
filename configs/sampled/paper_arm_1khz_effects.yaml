# The paper's arm at 1 kHz (paper_arm_1khz.yaml) in a real arm's loop: every loop effect on, at typical values.
# Each section is optional and off when left out; sensors and delay need simulation.mode: sampled.
# The start-up transient needs 78 N.m here: a limit of 70 N.m (or 60 with the payload) loses the arm.
extends: paper_arm_1khz.yaml
name: paper_arm_1khz_effects
description: The paper's arm at 1 kHz with a torque limit, encoders, a delay of one sample, friction and a payload
actuator:
  torque_limit: 80.0          # [N.m] per joint, or a list, or 'urdf' (the URDF's effort limits)
sensors:
  seed: 1                     # the noise is drawn from this seed: reruns are equal bit for bit
  noise:                      # standard deviation per signal [rad, rad/s], one value or one per joint
    q: 0.0
    q_m: 0.0
  encoder:                    # counts per revolution; the motor side reflected to the joint:
    link_counts: 131072       #   2^17-count link encoder
    motor_counts: 13107200    #   2^17 counts on the motor behind a 100:1 gear
  velocity: backward_difference   # measured | backward_difference | filtered (with velocity_filter_hz [Hz])
delay:
  samples: 1                  # the torque computed at sample k is applied at sample k + 1
friction:                     # the plant's only; the controller does not know it
  motor_viscous: 0.02         # [N.m.s/rad]
  motor_coulomb: 0.2          # [N.m], smoothed as f_c tanh(dq_m / coulomb_width)
  coulomb_width: 0.01         # [rad/s]
  link_viscous: 0.0           # [N.m.s/rad]
mismatch:                     # the true plant; the controller is sized from the nominal arm, K and J above
  payload:
    frame: tip                # any frame of the URDF model
    mass: 0.5                 # [kg]
    com: [0.0, 0.0, 0.0]      # [m] in the frame
    inertia: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # about the centre of mass, URDF order ixx ixy ixz iyy iyz izz [kg.m^2]
  stiffness_scale: 0.9        # true K = 0.9 K (one value or one per joint)
  motor_inertia_scale: 1.1    # true J = 1.1 J
  link_mass_scale: 1.0        # link masses and inertias
