#!/usr/bin/env python3
"""Writes jvrc1_carry.yaml: assets/scenes/generate.py's carry fitted to JVRC-1
(tests/control/model/data/jvrc1.yaml), through generate.carry()'s keyword parameters. Run
`python3 generate_jvrc1_carry.py` in this folder.

pedestal_setback, box_width, box_depth, palm_from_back and palm_pitch are not generate.py
parameters: they edit its output.
Measured in closed loop (13 Dec, default ControllerConfig, tests/closed_loop/jvrc1_carry_test):
- Pedestal: JVRC-1 crouches to a 0.75 m CoM for the two-handed grasp (knees 1.5 rad, knee axes
  at x 0.19-0.25) and its knees pressed the pedestal's front face (x 0.24): the soles carried
  100-250 N of +x friction with their CoPs pinned at the heels through the grasp and the robot
  fell at 2.7 s. With the front face 0.08 m further (0.05 is not enough: CoPs still at the heels)
  the grasp and lift complete and the fall moves to 6.8 s, in the first carried side step (see
  jvrc1_carry_test.cpp). The box's centre stays 0.02 m over the pedestal (0.12: it tips off).
- Box height, width, palm pitch (kept at Mistral's): JVRC-1's wrist has no pitch joint, so with
  Mistral's grasp (palm x up, fingers forward) the forearm is horizontal and the elbow 0.24 m
  behind the wrist at the box's height; its shoulders are at z 1.35 (Mistral 1.16), and the
  grasp posture leans the chest back onto WAIST_P's limit. A higher box (0.875-0.925), a wider
  one (0.36, 0.42: the shoulders are 0.48 m apart, Mistral's 0.40) or palms pitched 0.2-0.5 rad
  (from 0.7 some stance is unreachable) did not move the falls (2.7-3.2 s without the setback,
  6.5-6.9 s with it); at 1.025 m the hanging right hand is pushed into the pedestal.
Measured again on 13 Dec 18:00 (postures torque-limited and loaded since a542ef5; each stance's
posture and the box's pose every 0.1 s printed from the controller):
- Box height: at 0.825 the grasp posture crouches to a 0.74 m CoM (knees 1.52 rad) and every
  carried stance to 0.815 m (knees 1.1, WAIST_P on its limit -0.47), its single supports at the
  0.85 torque share. With the forearms horizontal (no wrist pitch) and JVRC-1's shoulders at
  z 1.35, the box's centre at 0.925 (carried at 1.025) gives carried CoMs of 0.885-0.889 m,
  knees 0.6-0.7 rad, single-support static torques 0.64-0.74 tau_max (none torque-limited).
- Box depth and grasp place: JVRC-1's hand touches the box only with its locked thumb (1 cm proud
  of the palm, its face 0.075-0.165 m along the fingers from the wrist), at one or two points,
  so only the box's centre under the thumbs keeps it from turning about the line between them.
  Mistral's 0.3 m box with the palms 0.045 from its back face has its centre 6 cm ahead of the
  thumbs: it pitched 0.6 rad in the lift and slid 4 cm down the palms. Grasped at its centre it
  stays level, but the forearm (L/R_ELBOW_P_S, elbow to wrist, thicker than the hand) then lies
  beside the box's back corner and touches it (47-630 N, 5.6-8.0 s). A box 0.18 m deep with the
  palm frames 0.05 m from its back face (the wrists 0.03 m behind it) puts its centre within
  1 cm of the thumbs: level through the lift (0.06 rad). With the committed palm frames (inside
  the thumb) the thumbs still touch at one point each from the first single support and the box
  turns there (6.2 s); with the palm frames on the thumb's face (requests.md, jvrc-corniche) it
  is carried to 21 s (jvrc1_carry_test.cpp).
- Pedestal width 0.2 (Mistral's; its front face still set back 0.08): 10.5 s against 6.8 s at
  0.28 with the 0.18 m box.
"""
import os

from generate_jvrc1 import BASE, HERE, ROBOT, generate

# Rotation of both palm frames about the world y axis (the box faces' normal), rad: the fingers
# point forward and down at this angle. 0: Mistral's grasp.
PALM_PITCH = 0.0
# Box centre on its pedestal (Mistral's 0.34 / 0.825) and its width between the palms (y; JVRC-1's
# shoulders are 0.48 m apart, Mistral's 0.40).
BOX_X = 0.32
BOX_Z = 0.925
BOX_WIDTH = 0.3
# The box's depth (x; Mistral's 0.3) and its palm contacts' distance from its face towards the
# robot (generate.py: 0.045), m: see above.
BOX_DEPTH = 0.18
PALM_FROM_BACK = 0.05
# The pedestal's face towards the robot moved back by this (m; its far face stays) to clear the
# crouched knees: generate.py's pedestal is 0.2 m deep, its front face 0.1 m before the box centre.
PEDESTAL_SETBACK = 0.08
# The pedestal's y size and the course's centre line y (generate.py's defaults are Mistral's 0.2
# and 0.42 since c114196: its right thigh hit a 0.28 m pedestal beside the box). JVRC-1 keeps
# 0.36: with 0.42 its first carried side step is 0.21 m (0.18 here) and it fell in it (7.2 s
# against 14.7 s, 13 Dec, with the torque-limited, loaded postures); the 0.2 m pedestal: above.
PEDESTAL_WIDTH = 0.2
COURSE_SIDE = 0.36
# Mistral's palm frames on the box's +y / -y faces (generate.carry: palm x up, z out of the box).
LEFT_PALM = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]  # rows of columns([0, 0, 1], [1, 0, 0], [0, 1, 0])
RIGHT_PALM = [[0, -1, 0], [0, 0, -1], [1, 0, 0]]


def quaternion(R):
    return generate.fmt(generate.quat_from_matrix(R))


def edit(text, old, new):
    n = text.count(old)
    if n == 0:
        raise SystemExit(f"generate_jvrc1_carry.py: '{old}' not in generate.py's output")
    return text.replace(old, new)


def carry(palm_pitch=PALM_PITCH, box_x=BOX_X, box_z=BOX_Z, box_width=BOX_WIDTH,
          box_depth=BOX_DEPTH, palm_from_back=PALM_FROM_BACK, pedestal_setback=PEDESTAL_SETBACK,
          pedestal_width=PEDESTAL_WIDTH, side=COURSE_SIDE, name="jvrc1_carry", **kw):
    """The carry for JVRC-1; kw goes to generate.carry (duration_scale, step_height, ...)."""
    base = tuple(float(v) for v in BASE.split("[")[1].split("]")[0].split(","))
    t = generate.carry(robot=ROBOT.split(": ")[1], box_x=box_x, box_z=box_z, name=name, base=base,
                       pedestal_width=pedestal_width, side=side,
                       generated_by="tests/closed_loop/data/generate_jvrc1_carry.py for JVRC-1.",
                       **kw)
    if pedestal_setback != 0.0:
        h = box_z - 0.125  # the pedestal's top: the box is 0.25 m tall
        t = edit(t, f"name: pedestal, position: [{generate.num(box_x)}, 0, {generate.num(h / 2)}], "
                    f"size: [0.2, {generate.num(pedestal_width)}, {generate.num(h)}]",
                 f"name: pedestal, position: [{generate.num(box_x + pedestal_setback / 2)}, 0, "
                 f"{generate.num(h / 2)}], size: [{generate.num(0.2 - pedestal_setback)}, "
                 f"{generate.num(pedestal_width)}, "
                 f"{generate.num(h)}]")
    if box_depth != 0.3 or palm_from_back != 0.045:
        x0 = generate.num(box_x - 0.15 + 0.045)
        x1 = generate.num(box_x - box_depth / 2 + palm_from_back)
        for y in ("0.15", "-0.15"):
            t = edit(t, f"position: [{x0}, {y}, ", f"position: [{x1}, {y}, ")
    if box_width != 0.3 or box_depth != 0.3:
        t = edit(t, "size: [0.3, 0.3, 0.25]",
                 f"size: [{generate.num(box_depth)}, {generate.num(box_width)}, 0.25]")
    if box_width != 0.3:
        for side in (1, -1):
            t = edit(t, f", {generate.num(side * 0.15)}, {generate.num(box_z)}]",
                     f", {generate.num(side * box_width / 2)}, {generate.num(box_z)}]")
    if palm_pitch != 0.0:
        tilt = generate.ry(palm_pitch)
        for R in (LEFT_PALM, RIGHT_PALM):
            t = edit(t, f"quaternion: {quaternion(R)}",
                     f"quaternion: {quaternion(generate.matmul(tilt, R))}")
    return t


if __name__ == "__main__":
    with open(os.path.join(HERE, "jvrc1_carry.yaml"), "w") as f:
        f.write(carry())
