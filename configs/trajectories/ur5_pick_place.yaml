# UR5 (configs/arms/ur5_fj.yaml: K, J, gains suggested for this reference) picking a 2 kg part and placing it:
# from its home posture to above the pick, down to the pick, (part picked up, the controller not told),
# up and over to above the place, down to the place (part released), back home. Joint-space via points
# at rest at each (blend: stop), each pause a repeated point.
extends: ../arms/ur5_fj.yaml
name: ur5_pick_place
description: >-
  ur5 with flexible joints through four via points (above the pick, the pick, above the place, the place),
  stopping at each; a 2 kg point mass at tool0 picked up during the pause at the pick (t = 2.0 s) and
  released during the pause at the place (t = 4.8 s), blended in and out over 20 ms; estimates from 50 %
  of nominal, gains from `gains: suggest` for this reference.

reference:
  type: waypoints
  blend: stop                # at rest at every via point (the gripper closes and opens at rest)
  times: [0.0, 1.2, 1.8, 2.2, 2.8, 4.0, 4.6, 5.0, 6.0]   # [s]
  positions:                 # [rad]: shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3
    - [0.0, -1.2, 1.5, -1.9, -1.57, 0.0]      # home
    - [0.6, -1.1, 1.5, -2.0, -1.57, 0.6]      # above the pick
    - [0.6, -0.95, 1.55, -2.17, -1.57, 0.6]   # the pick: the tool lowered
    - [0.6, -0.95, 1.55, -2.17, -1.57, 0.6]   # ... paused (part picked up at 2.0 s)
    - [0.6, -1.1, 1.5, -2.0, -1.57, 0.6]      # above the pick
    - [-0.6, -1.1, 1.5, -2.0, -1.57, -0.6]    # above the place
    - [-0.6, -0.95, 1.55, -2.17, -1.57, -0.6] # the place
    - [-0.6, -0.95, 1.55, -2.17, -1.57, -0.6] # ... paused (part released at 4.8 s)
    - [0.0, -1.2, 1.5, -1.9, -1.57, 0.0]      # home

payload:
  mass: 2.0                  # [kg], a point mass
  frame: tool0               # centred at tool0's origin
  pick_up: 2.0               # [s], in the pause at the pick
  release: 4.8               # [s], in the pause at the place
  transition: 0.02           # [s]: the mass is blended in and out by the quintic smoothstep

simulation:
  duration: 7.0              # [s]: home again at 6.0 s; the steady metrics are over the last second
