# Two steps on flat ground for the corniche-preview tool test (explicit stances, no generator).
name: two_steps
terrain:
  - {type: plane, name: ground, position: [0, 0, 0], friction: 0.8}
robot:
  description: ../../../../assets/robots/mistral.yaml
  base: {position: [0, 0]}
stances:
  - contacts:
      - {robot: left_foot, surface: ground, position: [0.0, 0.09, 0], quaternion: [1, 0, 0, 0]}
      - {robot: right_foot, surface: ground, position: [0.0, -0.09, 0], quaternion: [1, 0, 0, 0]}
  - contacts:
      - {robot: left_foot, surface: ground, position: [0.0, 0.09, 0], quaternion: [1, 0, 0, 0]}
  - contacts:
      - {robot: left_foot, surface: ground, position: [0.0, 0.09, 0], quaternion: [1, 0, 0, 0]}
      - {robot: right_foot, surface: ground, position: [0.2, -0.09, 0], quaternion: [1, 0, 0, 0]}
  - contacts:
      - {robot: right_foot, surface: ground, position: [0.2, -0.09, 0], quaternion: [1, 0, 0, 0]}
  - contacts:
      - {robot: left_foot, surface: ground, position: [0.2, 0.09, 0], quaternion: [1, 0, 0, 0]}
      - {robot: right_foot, surface: ground, position: [0.2, -0.09, 0], quaternion: [1, 0, 0, 0]}
