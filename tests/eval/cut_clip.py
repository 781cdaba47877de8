#!/usr/bin/env python3
"""Frames [FIRST, END) of a BVH clip, written as a clip of their own (standard library only).

    cut_clip.py IN.bvh FIRST END OUT.bvh

The hierarchy and the frame time are copied as they are and the chosen frame rows are copied as text, so
the piece holds exactly the source's numbers (no Euler angles re-derived). run_acceptance.sh's temporal
split trains on the front of a walk and holds out its end this way.
"""
import os
import sys


def split_motion(text, path):
    head, sep, motion = text.partition("MOTION")
    if not sep:
        raise ValueError(f"{path}: no MOTION section")
    lines = [ln.strip() for ln in motion.splitlines() if ln.strip()]
    if len(lines) < 2 or not lines[0].startswith("Frames:") or not lines[1].startswith("Frame Time:"):
        raise ValueError(f"{path}: expected 'Frames:' and 'Frame Time:' after MOTION")
    frames = int(lines[0].split(":", 1)[1])
    rows = lines[2:]
    if len(rows) < frames:
        raise ValueError(f"{path}: header says {frames} frames, the file has {len(rows)} rows")
    return head, lines[1], rows[:frames]


def cut(text, first, end, path="clip"):
    head, frame_time, rows = split_motion(text, path)
    if not 0 <= first < end <= len(rows):
        raise ValueError(f"{path}: frames [{first}, {end}) are not inside its {len(rows)} frames")
    piece = rows[first:end]
    return "\n".join([head.rstrip("\n"), "MOTION", f"Frames: {len(piece)}", frame_time, *piece]) + "\n"


def main():
    if len(sys.argv) != 5:
        print("usage: cut_clip.py IN.bvh FIRST END OUT.bvh", file=sys.stderr)
        return 2
    src, first, end, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    try:
        with open(src, newline=None) as f:  # universal newlines: a CRLF file's rows come without the \r
            text = cut(f.read(), first, end, src)
    except (OSError, ValueError) as e:
        print(f"cut_clip.py: {e}", file=sys.stderr)
        return 1
    with open(out + ".tmp", "w") as f:
        f.write(text)
    os.replace(out + ".tmp", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
