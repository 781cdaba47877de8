#!/usr/bin/env python3
"""The two contact-rich MANN walks held out in time (standard library only): the frames of each (60 fps)
that are trained on, and its last ~20 % that is scored, after a gap of 100 frames. One definition for the
paired benchmark's dog-temporal pair (make_paired.py) and run_acceptance.sh's SPLIT=temporal.

    walk_spans.py      prints "CLIP FIRST END trained|held" per span, for the shell
"""
import sys

TRAINED = {"D1_053_KAN01_002": (0, 2900), "D1_ex03_KAN02_012": (0, 2700)}
HELD_OUT = {"D1_053_KAN01_002": (3000, 3844), "D1_ex03_KAN02_012": (2800, 3594)}


def main():
    for part, spans in (("trained", TRAINED), ("held", HELD_OUT)):
        for clip, (first, end) in spans.items():
            print(clip, first, end, part)
    return 0


if __name__ == "__main__":
    sys.exit(main())
