#!/usr/bin/env python3
"""cut_clip.py on a real MANN clip (CRLF): the piece read back by bvh.py (an independent reader) has the
frames asked for, each equal to the source's frame at that offset, the same skeleton and frame time; a span
outside the clip is refused with one line and no file.

    check_cut_clip.py SHARED_DATA_DIR WORK_DIR
"""
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "cli"))
import bvh  # noqa: E402
from cli_checks import Checks  # noqa: E402


def cut(src, first, end, out):
    return subprocess.run([sys.executable, os.path.join(HERE, "cut_clip.py"), src, str(first), str(end), out],
                          capture_output=True, text=True, timeout=120)


def main():
    data, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    checks = Checks(None, timeout=120)  # only check/finish: the tool under test is cut_clip.py, run here
    check = checks.check
    src = os.path.join(data, "dog", "D1_053_KAN01_002.bvh")
    out = os.path.join(work, "piece.bvh")
    run = cut(src, 3000, 3012, out)
    check("cut_clip.py exits 0", run.returncode == 0, run.stderr)
    whole, piece = bvh.read(src), bvh.read(out)
    check("the piece has 12 frames", piece.frames == 12, piece.frames)
    check("the same joints", piece.skeleton.names == whole.skeleton.names)
    check("the same frame time", abs(piece.frame_time - whole.frame_time) < 1e-12, (piece.frame_time, whole.frame_time))
    check("frame k of the piece is frame 3000 + k of the clip (rotations)",
          np.allclose(piece.rotations, whole.rotations[3000:3012], atol=1e-9))
    check("and translations", np.allclose(piece.translations, whole.translations[3000:3012], atol=1e-9))
    bad = os.path.join(work, "bad.bvh")
    run = cut(src, 3800, 4000, bad)
    lines = run.stderr.strip().splitlines()
    check("a span past the clip's end exits non-zero", run.returncode != 0, run.returncode)
    check("with one line naming the file and the frames", len(lines) == 1 and src in lines[0] and "3844" in lines[0], run.stderr)
    check("and writes nothing", not os.path.exists(bad) and not os.path.exists(bad + ".tmp"))
    return checks.finish()


if __name__ == "__main__":
    sys.exit(main())
