# Walking on flat ground, 10 m (the paper's long walk).
name: flat_long
terrain:
  - {type: plane, name: floor, friction: 0.8}
robot:
  description: ../robots/mistral.yaml
  base: {position: [0, 0]}
stances:
  - walk: {from: [0.02, 0], to: [10.02, 0], step_length: 0.25, step_width: 0.18, first: right, surface: floor}
