# ur5 with flexible joints under the adaptive DSC (configs/arms/ur5_fj.yaml) picking up a 2 kg payload at tool0
# at 1 s and releasing it at 2.5 s: the plant's links change during the run, the controller is not told
# (fjdsc.loop_effects.payload). The reference is the arm config's sinusoid (ur5_pick_place.yaml carries the part
# along a pick-and-place path).
extends: ../arms/ur5_fj.yaml
name: ur5_payload_sinusoid
description: >-
  ur5 (configs/arms/ur5_fj.yaml) picking up a 2 kg point mass at tool0 at t = 1 s and releasing it at
  t = 2.5 s, its mass blended in and out over 20 ms; the adaptive DSC is sized without it.

payload:
  mass: 2.0            # [kg], a point mass
  frame: tool0         # centred at tool0's origin (offset 0)
  pick_up: 1.0         # [s]
  release: 2.5         # [s]
  transition: 0.02     # [s]: the mass is blended in and out by the quintic smoothstep

simulation:
  duration: 4.0        # [s]
