# Walking on flat ground, 2 m (the paper's short walk). The server's default scene.
name: flat
terrain:
  - {type: plane, name: floor, friction: 0.8}
robot:
  description: ../robots/mistral.yaml
  base: {position: [0, 0]}   # height: soles on the floor, half-sitting
stances:
  # Mistral's sole centres are at x = 0.02, y = +-0.09 in half-sitting
  - walk: {from: [0.02, 0], to: [2.02, 0], step_length: 0.2, step_width: 0.18, first: right, surface: floor}
