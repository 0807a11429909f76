# 1,000 runs of the paper's arm (section 4, Figure 2) with the paper's gains, each on a true arm whose
# joint stiffness K and motor inertia J are off the nominal by up to +-30 % (the controller is sized
# from the paper's values and does not know the true ones), from random initial estimates.
name: paper_monte_carlo
description: >-
  The paper's arm and gains over 1,000 runs of 5 s under parameter mismatch. What varies: the true
  joint stiffness K and motor inertia J, each scaled by a factor drawn uniformly in [0.7, 1.3] (both
  joints alike; mismatch.stiffness_scale, mismatch.motor_inertia_scale), so the plant is up to 30 %
  off the nominal 100 N.m/rad and 0.0197 kg.m^2 the controller was sized from; and the initial
  estimates theta_hat(0), a fraction drawn uniformly in [0, 1] of the NOMINAL theta1..theta4. The
  link inertial parameters are not varied: each change of them is a new rigid model, compiled anew.
base: paper/baseline
draws:
  mismatch.stiffness_scale: {uniform: [0.7, 1.3]}
  mismatch.motor_inertia_scale: {uniform: [0.7, 1.3]}
  controller.theta_hat0.fraction: {uniform: [0.0, 1.0]}
repeat: 1000
seed: 2026
