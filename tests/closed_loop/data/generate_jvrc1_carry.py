#!/usr/bin/env python3
"""Writes jvrc1_carry.yaml: assets/scenes/generate.py's carry fitted to JVRC-1
(tests/control/model/data/jvrc1.yaml), with generate_jvrc1.py's common edits. Run
`python3 generate_jvrc1_carry.py` in this folder.
"""
import os

from generate_jvrc1 import HERE, common, generate


def carry():
    return common(generate.carry(), "carry")


if __name__ == "__main__":
    with open(os.path.join(HERE, "jvrc1_carry.yaml"), "w") as f:
        f.write(carry())
