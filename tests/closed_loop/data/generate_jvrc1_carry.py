#!/usr/bin/env python3
"""Writes jvrc1_carry.yaml: assets/scenes/generate.py's carry fitted to JVRC-1
(tests/control/model/data/jvrc1.yaml), through generate.carry()'s keyword parameters. Run
`python3 generate_jvrc1_carry.py` in this folder.

pedestal_setback, box_width and palm_pitch are not generate.py parameters: they edit its output.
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
"""
import os

from generate_jvrc1 import BASE, HERE, ROBOT, generate

# Rotation of both palm frames about the world y axis (the box faces' normal), rad: the fingers
# point forward and down at this angle. 0: Mistral's grasp.
PALM_PITCH = 0.0
# Box centre on its pedestal (Mistral's 0.34 / 0.825) and its width between the palms (y; JVRC-1's
# shoulders are 0.48 m apart, Mistral's 0.40).
BOX_X = 0.34
BOX_Z = 0.825
BOX_WIDTH = 0.3
# The pedestal's face towards the robot moved back by this (m; its far face stays) to clear the
# crouched knees: generate.py's pedestal is 0.2 m deep, its front face 0.1 m before the box centre.
PEDESTAL_SETBACK = 0.08
# The pedestal's y size and the course's centre line y (generate.py's defaults are Mistral's 0.2
# and 0.42 since c114196: its right thigh hit a 0.28 m pedestal beside the box). JVRC-1 keeps
# 0.28 and 0.36: with 0.42 its first carried side step is 0.21 m (0.18 here) and it fell in it
# (7.2 s against 14.7 s, 13 Dec, with the torque-limited, loaded postures).
PEDESTAL_WIDTH = 0.28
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
          pedestal_setback=PEDESTAL_SETBACK, pedestal_width=PEDESTAL_WIDTH, side=COURSE_SIDE,
          name="jvrc1_carry", **kw):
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
    if box_width != 0.3:
        t = edit(t, "size: [0.3, 0.3, 0.25]", f"size: [0.3, {generate.num(box_width)}, 0.25]")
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
