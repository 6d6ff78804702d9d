#!/usr/bin/env python3
"""Writes jvrc1_corniche.yaml (generate_jvrc1_carry.py writes jvrc1_carry.yaml): assets/scenes/generate.py's scenes fitted to
JVRC-1 (tests/control/model/data/jvrc1.yaml). Run `python3 generate_jvrc1.py` in this folder
(`--out FILE` and the keyword options below write a variant elsewhere, for experiments).

jvrc1_flat.yaml is written by hand with the `walk:` generator.
"""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "assets", "scenes"))
import generate  # noqa: E402

# JVRC-1's soles are at x 0.0736, y +0.1088 / -0.1061 from the base in half-sitting: the base
# goes 0.0536 m back so that they start at Mistral's x = 0.02 (1.7 cm wider than its 0.09).
BASE = "base: {position: [-0.0536, -0.0013]}"
ROBOT = "description: ../../control/model/data/jvrc1.yaml"
# Every walk transition takes 0.5 s (see jvrc1_flat.yaml).
WALK_DURATION = 0.5
# JVRC-1's pelvis is 0.10 m higher than Mistral's: with the plank at Mistral's 0.90 m its first
# palm placement fell at 5.8 s (base yawed 0.6 rad reaching down and out); at 1.00 m the palm
# lands and the robot goes on to the ridge.
PLANK_TOP = 1.0
# x where the plank starts (generate.py: 0.80 for Mistral); it ends at generate.py's 3.10. With
# the paper's momentum weight (momentum_xy 1) JVRC-1's arms swing up to z 0.97 in the approach
# walk and the left hand pressed the plank's end at 0.80 (3.39 s); at 0.88 it still grazed it
# once the swings restarted from the actual position (4345dbf: 3.5 s, 44-235 N); from 0.92 the
# walk is clear.
PLANK_START = 0.92
# Palm placements less than PALM_INSET inside the plank's start go FIRST_PALMS_AHEAD further
# along it (generate.py's first two, 0.95 and 0.93, to 1.0 and 0.98): with the plank from 0.92
# they were 3 and 1 cm inside its end, the palm polygon (±0.03 m in x) hanging over it.
PALM_INSET = 0.08
FIRST_PALMS_AHEAD = 0.05
# y of the feet in the shuffle along the ridge (generate.py puts both soles on its centre line,
# y 0): the left sole goes +RIDGE_FEET_Y, the right one −RIDGE_FEET_Y (0.035 at most on the
# 0.15 m ridge with JVRC-1's ±0.04 m soles).
RIDGE_FEET_Y = 0.0
# Yaw of the palm placements about the plank's normal, degrees (0: generate.py's palm frame
# aligned with the world, which for JVRC-1's LeftPalm frame points the fingers outboard, +y;
# -45: forward and outboard). The palm is the locked thumb's face (jvrc1.yaml), 2 x 9 cm, its
# long side along the fingers. Measured 13 Dec 20:50-21:00 (server, defaults / eq18_1khz.yaml):
# at 0 (the long side across the plank) the hand sat on one thumb corner (CoP pinned at the
# polygon's x edge, one contact point) and the robot fell at 17.9 s in the first left single
# supports on the ridge (L_HIP_R at its 100 N·m, CoM drifting to y -0.12); -30, -45, -60 all
# complete at both settings (74.81 s, CoM RMS 1.2-1.4 mm, friction 0.01-0.15 %); -90 completes
# at the defaults but at 1 kHz eq. (18) the forearm, then along the plank, lowers the elbow onto
# it (23.4 s). -45 is the middle of that range.
PALM_YAW = -45.0
# y of the palm placements (generate.py: 0.38; the plank follows, its inner edge PLANK_INSET
# inboard of the palm centre): with the thumb frame 0.12 m from the wrist along the fingers, at
# yaw -45 this keeps the wrist at y ~0.315, within 1.5 cm of where the former palm frame (0.08 m
# from the wrist, yaw 0) put it.
PALM_Y = 0.40


def base_xy():
    return tuple(float(v) for v in BASE.split("[")[1].split("]")[0].split(","))


def yaw_quaternion(deg):
    return generate.fmt(generate.quat_from_matrix(generate.rz(math.radians(deg))))


def corniche(palm_yaw=PALM_YAW, plank_top=PLANK_TOP, walk_duration=WALK_DURATION,
             plank_start=PLANK_START, first_palms_ahead=FIRST_PALMS_AHEAD,
             ridge_feet_y=RIDGE_FEET_Y, palm_y=PALM_Y, name="jvrc1_corniche", **kw):
    """The corniche for JVRC-1; kw goes to generate.corniche (shuffle_step, ...)."""
    t = generate.corniche(robot=ROBOT.split(": ")[1], walk_duration=walk_duration,
                          plank_top=plank_top, palm_y=palm_y, name=name, base=base_xy(),
                          generated_by="tests/closed_loop/data/generate_jvrc1.py for JVRC-1.",
                          **kw)
    if plank_start != 0.80:
        end = 1.95 + 2.3 / 2
        old = "name: plank, position: [1.95, "
        if t.count(old) != 1:
            raise SystemExit("generate_jvrc1.py: the plank is not at generate.py's x 1.95")
        t = t.replace(old, f"name: plank, position: [{generate.num((plank_start + end) / 2)}, ")
        t = t.replace("size: [2.3, 0.16, 0.04]", f"size: [{generate.num(end - plank_start)}, 0.16, 0.04]")
    if first_palms_ahead != 0.0:
        lines = []
        for line in t.split("\n"):
            key = "surface: plank, position: ["
            if key in line:
                x = float(line.split(key)[1].split(",")[0])
                if x < plank_start + PALM_INSET:
                    line = line.replace(key + line.split(key)[1].split(",")[0] + ",",
                                        key + generate.num(x + first_palms_ahead) + ",")
            lines.append(line)
        t = "\n".join(lines)
    if ridge_feet_y != 0.0:
        lines = []
        for line in t.split("\n"):
            for foot, sign in (("left_foot", 1.0), ("right_foot", -1.0)):
                key = f"robot: {foot}, surface: "
                head, sep, tail = line.partition("position: [")
                pos, _, rest = tail.partition("]")
                xyz = pos.split(", ")
                if key in head and sep and len(xyz) == 3 and float(xyz[1]) == 0.0:
                    xyz[1] = generate.num(sign * ridge_feet_y)
                    line = head + sep + ", ".join(xyz) + "]" + rest
            lines.append(line)
        t = "\n".join(lines)
    if palm_yaw != 0.0:
        old = "surface: plank, position: "
        lines = []
        for line in t.split("\n"):
            if old in line:
                line = line.replace("quaternion: [1, 0, 0, 0]",
                                    f"quaternion: {yaw_quaternion(palm_yaw)}")
            lines.append(line)
        t = "\n".join(lines)
    return t


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "jvrc1_corniche.yaml"))
    ap.add_argument("--palm-yaw", type=float, default=PALM_YAW)
    ap.add_argument("--plank-top", type=float, default=PLANK_TOP)
    ap.add_argument("--plank-start", type=float, default=PLANK_START)
    ap.add_argument("--first-palms-ahead", type=float, default=FIRST_PALMS_AHEAD)
    ap.add_argument("--ridge-feet-y", type=float, default=RIDGE_FEET_Y)
    ap.add_argument("--palm-y", type=float, default=PALM_Y)
    ap.add_argument("--set", action="append", default=[],
                    help="generate.corniche keyword, e.g. --set shuffle_step=0.1")
    a = ap.parse_args()
    kw = {}
    for s in a.set:
        k, v = s.split("=")
        kw[k] = float(v)
    with open(a.out, "w") as f:
        f.write(corniche(palm_yaw=a.palm_yaw, plank_top=a.plank_top, plank_start=a.plank_start,
                         first_palms_ahead=a.first_palms_ahead, ridge_feet_y=a.ridge_feet_y,
                         palm_y=a.palm_y, **kw))
