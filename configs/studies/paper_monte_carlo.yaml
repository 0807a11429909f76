# 1,000 runs of the paper's arm (section 4, Figure 2) with the paper's gains, each on an arm whose
# joint stiffness K and motor inertia J are drawn within +-30 % of the paper's values (100 N.m/rad,
# 0.0197 kg.m^2), from random initial estimates.
name: paper_monte_carlo
description: >-
  The paper's arm and gains over 1,000 runs of 5 s. What varies: the true joint stiffness K
  (uniform 70-130 N.m/rad, both joints alike) and motor inertia J (uniform 0.01379-0.02561 kg.m^2),
  so the plant is up to 30 % off the paper's, and the initial estimates theta_hat(0), a fraction
  drawn uniformly in [0, 1] of the true theta1..theta4 (theta1 the arm's base parameters, theta2..4
  from the drawn K and J). The controller knows neither K nor J: it estimates them (theta2..4).
base: paper/baseline
draws:
  joints.stiffness: {uniform: [70.0, 130.0]}                # [N.m/rad]
  joints.motor_inertia: {uniform: [0.01379, 0.02561]}       # [kg.m^2]
  controller.theta_hat0.fraction: {uniform: [0.0, 1.0]}
repeat: 1000
seed: 2026
