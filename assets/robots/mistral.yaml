# Mistral: Corniche's own HRP-2-class humanoid (the default robot of every scene).
# Schema: control/model/robot_description.hpp. Paths are relative to this file.
name: mistral
urdf: mistral.urdf

# Contact surfaces. Each frame's z is the contact normal, from the environment into the robot.
# Vertices are in the frame's xy-plane, counter-clockwise.
contacts:
  - name: left_foot
    frame: l_sole
    vertices: [[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]]
    friction: 0.8
  - name: right_foot
    frame: r_sole
    vertices: [[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]]
    friction: 0.8
  - name: left_hand
    frame: l_palm
    vertices: [[0.04, 0.05], [-0.04, 0.05], [-0.04, -0.05], [0.04, -0.05]]
    friction: 0.6
  - name: right_hand
    frame: r_palm
    vertices: [[0.04, 0.05], [-0.04, 0.05], [-0.04, -0.05], [0.04, -0.05]]
    friction: 0.6

end_effectors:
  left_foot: l_sole
  right_foot: r_sole
  left_hand: l_palm
  right_hand: r_palm
  left_gripper: l_gripper_frame
  right_gripper: r_gripper_frame
  head: head
  torso: chest

# Both soles flat on the ground (z = 0), CoM above the support (checked by
# tests/control/model/robot_description_test.cpp with our own forward kinematics).
# Pelvis height: 0.10 (hip) + 2 x 0.30 cos(0.5) (thigh, shin) + 0.10 (ankle to sole).
half_sitting:
  base_position: [0.0, 0.0, 0.7265496]
  base_orientation: [0.0, 0.0, 0.0, 1.0]
  joints:
    l_hip_pitch: -0.5
    l_knee: 1.0
    l_ankle_pitch: -0.5
    r_hip_pitch: -0.5
    r_knee: 1.0
    r_ankle_pitch: -0.5
    l_shoulder_pitch: 0.1
    l_shoulder_roll: 0.15
    l_elbow: -0.5
    r_shoulder_pitch: 0.1
    r_shoulder_roll: -0.15
    r_elbow: -0.5

# Joint PD gains (joint-space position control in the simulator, posture holding).
gains:
  default: {kp: 400.0, kd: 8.0}
  joints:
    l_hip_yaw: {kp: 1500.0, kd: 20.0}
    l_hip_roll: {kp: 3000.0, kd: 30.0}
    l_hip_pitch: {kp: 3000.0, kd: 30.0}
    l_knee: {kp: 3000.0, kd: 30.0}
    l_ankle_pitch: {kp: 2000.0, kd: 20.0}
    l_ankle_roll: {kp: 2000.0, kd: 20.0}
    r_hip_yaw: {kp: 1500.0, kd: 20.0}
    r_hip_roll: {kp: 3000.0, kd: 30.0}
    r_hip_pitch: {kp: 3000.0, kd: 30.0}
    r_knee: {kp: 3000.0, kd: 30.0}
    r_ankle_pitch: {kp: 2000.0, kd: 20.0}
    r_ankle_roll: {kp: 2000.0, kd: 20.0}
    chest_yaw: {kp: 2000.0, kd: 20.0}
    chest_pitch: {kp: 3000.0, kd: 30.0}
    neck_yaw: {kp: 100.0, kd: 2.0}
    neck_pitch: {kp: 100.0, kd: 2.0}
    l_gripper: {kp: 20.0, kd: 0.5}
    r_gripper: {kp: 20.0, kd: 0.5}

# Effort-limit overrides (the URDF carries the nominal ones). Empty: the URDF values stand.
torque_limits: {}

# Reflected rotor inertia (kg m^2), added to the mass matrix diagonal (HRP-2 order of size).
rotor_inertia:
  l_hip_yaw: 0.10
  l_hip_roll: 0.15
  l_hip_pitch: 0.15
  l_knee: 0.15
  l_ankle_pitch: 0.10
  l_ankle_roll: 0.08
  r_hip_yaw: 0.10
  r_hip_roll: 0.15
  r_hip_pitch: 0.15
  r_knee: 0.15
  r_ankle_pitch: 0.10
  r_ankle_roll: 0.08
  chest_yaw: 0.10
  chest_pitch: 0.12
  neck_yaw: 0.03
  neck_pitch: 0.03
  l_shoulder_pitch: 0.08
  l_shoulder_roll: 0.08
  l_shoulder_yaw: 0.06
  l_elbow: 0.06
  l_wrist_yaw: 0.04
  l_wrist_pitch: 0.04
  l_gripper: 0.005
  r_shoulder_pitch: 0.08
  r_shoulder_roll: 0.08
  r_shoulder_yaw: 0.06
  r_elbow: 0.06
  r_wrist_yaw: 0.04
  r_wrist_pitch: 0.04
  r_gripper: 0.005

# Pairs kept apart by the collision velocity dampers of the whole-body QP (control/wholebody/
# collision.hpp; gains in DamperSettings::collision_*). Self: the hands against the torso, pelvis
# and thighs, the forearms against the thighs, the hands against each other. Environment: the
# forearms against every scene surface (the palms rest on planks, the forearm must not: on
# corniche it landed on the plank's edge before the palm). Not listed on purpose: feet/shins
# against each other (4 cm apart at rest; on the corniche ridge the planned tandem steps bring
# them within the safety distance and the dampers kept the right foot from its placement:
# "contact 'right_foot' of stance 51 not made"), forearms against chest/pelvis (5.8 cm at rest,
# within reach of the interval while carrying).
collisions:
  self:
    - {a: l_hand, b: chest}
    - {a: l_hand, b: pelvis}
    - {a: l_hand, b: l_thigh}
    - {a: l_forearm, b: l_thigh}
    - {a: r_hand, b: chest}
    - {a: r_hand, b: pelvis}
    - {a: r_hand, b: r_thigh}
    - {a: r_forearm, b: r_thigh}
    - {a: l_hand, b: r_hand}
  environment: [l_forearm, r_forearm]
