# JVRC-1 walking on flat ground, 2 m (the paper's short walk fitted to JVRC-1's legs).
name: jvrc1_flat
terrain:
  - {type: plane, name: floor, friction: 0.8}
robot:
  description: ../../control/model/data/jvrc1.yaml
  base: {position: [0, 0]}   # height: soles on the floor, half-sitting
stances:
  # JVRC-1's sole centres are at x = 0.0736, y = +0.1088 / -0.1061 in half-sitting. Every
  # transition takes 0.5 s: with eq. (17)'s timing the single supports last 0.88 s and JVRC-1
  # (soles 8 cm wide, CoM 0.86 m up) falls at 7 s; with 0.4, 0.5 or 0.6 s it completes.
  - walk: {from: [0.0736, 0.0013], to: [2.0736, 0.0013], step_length: 0.2, step_width: 0.215, first: right, surface: floor, duration: 0.5}
