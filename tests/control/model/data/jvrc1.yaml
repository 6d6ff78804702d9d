# JVRC-1 robot description for the tests and for the other engineers' tools. The URDF stays
# in ../shared (never copied into the repo); paths are relative to this file, which sits at
# <repo>/tests/control/model/data/, and the shared dir is <repo>/../shared.
name: jvrc1
urdf: ../../../../../shared/robots/jvrc1/urdf/jvrc1.urdf
# package://jvrc_description/... resolves here (its package.xml names jvrc_description).
package_dirs: [../../../../../shared/robots/jvrc1]

# Contact frames (z = contact normal, environment -> robot). Soles from mc_rtc's rsdf
# surfaces LeftFootCenter / RightFootCenter. Palms on the locked thumb's face, where the hand
# touches (jvrc-carry's measurement, checked on the meshes with the URDF's visual yaw 1.5708):
# in l_wrist the wrist hull's palm side is at y -0.0315, and L_UTHUMB_S + L_LTHUMB_S (joint at
# (0, -0.033, -0.084), locked at 0) reach y -0.0419 over x +-0.01, z -0.0795..-0.1605 (flat),
# 1.04 cm proud of it; mirrored for the right hand. The frame's y runs along the fingers.
frames:
  - {name: LeftSole, parent: L_ANKLE_P_S, xyz: [0.030310, -0.001217, -0.107736]}
  - {name: RightSole, parent: R_ANKLE_P_S, xyz: [0.030310, -0.001217, -0.107736]}
  - {name: LeftPalm, parent: l_wrist, xyz: [0.0, -0.042, -0.12], rpy: [-1.5707963, 0.0, 0.0]}
  - {name: RightPalm, parent: r_wrist, xyz: [0.0, 0.042, -0.12], rpy: [1.5707963, 0.0, 0.0]}
  - {name: LeftGripper, parent: l_wrist, xyz: [0.0, -0.0085, -0.095], rpy: [3.14, 0.0, 0.0]}
  - {name: RightGripper, parent: r_wrist, xyz: [0.0, 0.0085, -0.095], rpy: [3.14, 0.0, 0.0]}

# Locked (frozen at 0, merged into their parents) for the closed loop: in the flat walk the
# whole-body QP swung the chest roll WAIST_R to its +-0.87 rad limits at every step (Mistral has
# no chest roll) and JVRC-1 fell at 7 s; locked, the walk completes (tests/closed_loop/
# jvrc1_test.cpp). The neck and the grippers (with their mimic fingers) are not used by any
# scene: locking them takes 5 more variables out of every whole-body QP.
locked_joints: {WAIST_R: 0.0, NECK_Y: 0.0, NECK_R: 0.0, NECK_P: 0.0, R_UTHUMB: 0.0, L_UTHUMB: 0.0}

contacts:
  # The soles are the flat bottom faces of the foot meshes (z = -0.1077 in *_ANKLE_P_S: a
  # heel pad x -0.061..-0.041 and a toe pad x 0.036..0.137 / 0.106, y +-0.042, the toe cut
  # on the outer side), 3 mm inset, in the LeftSole/RightSole frames; mc_rtc's 0.20 x 0.08
  # rectangle ran 8 mm past the heel, where Bullet has no contact.
  - name: left_foot
    frame: LeftSole
    vertices: [[0.104, -0.038], [0.072, 0.040], [-0.089, 0.040], [-0.089, -0.038]]
    friction: 0.7
  - name: right_foot
    frame: RightSole
    vertices: [[0.072, -0.038], [0.104, 0.040], [-0.089, 0.040], [-0.089, -0.038]]
    friction: 0.7
  # The hands: the thumb's 2 x 8.1 cm flat face, 2 mm inset across. With the former palm (the
  # wrist's side, 6 x 8 cm, 1 cm short of the thumb) the QP used moments the thumb cannot take:
  # on the JVRC-1 corniche the palm rolled 0.8 deg and slid at the friction limit (tangential
  # 0.61 f_z against mu 0.6) in 11 % of its samples, the run's whole 2.3 % friction figure; with
  # these 0.04 %. On the carry (jvrc-carry) the box touches only the thumb: 9.2 -> 21.2 s.
  - name: left_hand
    frame: LeftPalm
    vertices: [[0.008, 0.04], [-0.008, 0.04], [-0.008, -0.04], [0.008, -0.04]]
    friction: 0.6
  - name: right_hand
    frame: RightPalm
    vertices: [[0.008, 0.04], [-0.008, 0.04], [-0.008, -0.04], [0.008, -0.04]]
    friction: 0.6

end_effectors:
  left_foot: LeftSole
  right_foot: RightSole
  left_hand: LeftPalm
  right_hand: RightPalm
  left_gripper: LeftGripper
  right_gripper: RightGripper
  head: NECK_P_S
  torso: WAIST_R_S

# mc_rtc's half-sitting (half_sitting.txt in the shared dir; joints not listed are 0) and
# default attitude.
half_sitting:
  base_position: [0.0, 0.0, 0.8275]
  base_orientation: [0.0, 0.0, 0.0, 1.0]
  joints:
    R_HIP_P: -0.38
    R_HIP_R: -0.01
    R_KNEE: 0.72
    R_ANKLE_R: -0.01
    R_ANKLE_P: -0.33
    L_HIP_P: -0.38
    L_HIP_R: 0.02
    L_KNEE: 0.72
    L_ANKLE_R: -0.02
    L_ANKLE_P: -0.33
    WAIST_P: 0.13
    R_SHOULDER_P: -0.052
    R_SHOULDER_R: -0.17
    R_ELBOW_P: -0.52
    L_SHOULDER_P: -0.052
    L_SHOULDER_R: 0.17
    L_ELBOW_P: -0.52

gains:
  default: {kp: 1000.0, kd: 10.0}

# Reflected rotor inertias from the original JVRC-1 VRML model (kg m^2).
rotor_inertia:
  R_HIP_P: 0.1925
  R_HIP_R: 0.1813
  R_HIP_Y: 0.1237
  R_KNEE: 0.1305
  R_ANKLE_R: 0.0653
  R_ANKLE_P: 0.1337
  L_HIP_P: 0.1925
  L_HIP_R: 0.1813
  L_HIP_Y: 0.1237
  L_KNEE: 0.1305
  L_ANKLE_R: 0.0653
  L_ANKLE_P: 0.1337
  WAIST_Y: 0.1221
  WAIST_P: 0.1813
  R_SHOULDER_P: 0.1210
  R_SHOULDER_R: 0.1210
  R_SHOULDER_Y: 0.1231
  R_ELBOW_P: 0.1054
  R_ELBOW_Y: 0.1240
  R_WRIST_R: 0.0876
  R_WRIST_Y: 0.1240
  L_SHOULDER_P: 0.1210
  L_SHOULDER_R: 0.1210
  L_SHOULDER_Y: 0.1231
  L_ELBOW_P: 0.1054
  L_ELBOW_Y: 0.1240
  L_WRIST_R: 0.0876
  L_WRIST_Y: 0.1240

# Per-robot controller settings (assets/controller/README.md; defaults < this < --controller).
# momentum_xy 0.3 (paper: 1): in JVRC-1's single supports the QP's CoP sits on the sole's inner
# edge (y -0.038) and the CoM is 4.9 / 7.8 cm (median / p90) beside it, so the L = 0 momentum
# task can only get its L̇x through the vertical force (∂L̇x/∂z̈ = m·l): at weight 1 it outweighs
# com_z (1·(62.4·0.078)² = 23.7 > 20) and, with the posture task off the contact limbs, the CoM
# sank and the flat walk fell at 2.8 s (posture engineer, 13 Dec). JVRC-1 flat with it at
# today's defaults: 11.5 s, CoM RMS 2.2 mm (2.0 without). The same setting completes the
# corniche (tests/closed_loop/data/jvrc1_corniche.yaml: 74.8 s, 1.2 mm in the server; at weight
# 1 it fell at 17-39 s, the left sole on its inner edge and L_HIP_R at its 100 N·m limit in the
# single supports on the ridge). posture 0.2, posture_on_contact_limbs and momentum_from_plan
# keep the values these JVRC-1 runs were measured with (the defaults before 13 Dec 18:45).
# Each of the four is still needed on the corniche (13 Dec 21:10, server, thumb palms, palms
# yawed -45; each variant keeps momentum_xy 0.3 and the paper's defaults otherwise): no other
# pin falls at 6.5 s; posture 0.2 only at 6.1 s; posture_on_contact_limbs only at 4.3 s; both
# gains (posture 2) at 11.3 s; no pin at all (momentum_xy 1 too) with replan's bounded replan
# start (its candidate of this session) at 30.0 s. JVRC-1 flat with momentum_xy 0.3 alone
# completes (1.0 mm).
controller:
  weights:
    momentum_xy: 0.3
    posture: 0.2
  gains:
    posture_on_contact_limbs: true
    momentum_from_plan: true
