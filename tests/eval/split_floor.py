#!/usr/bin/env python3
"""The pose-set floor of the dog pair under other choices of held-out clips (a diagnostic for issue 14).

  tests/eval/split_floor.py OUT_DIR [--split report|swap|temporal]... [--data DIR]

The dog pair's joint angle error cannot go below what picking the nearest pose of the target's pose set
reaches (gt_metrics.pose_set_oracle). That floor depends on which clips are held out, because the pose set is
the training clips' ground truth. Each split is built with make_paired.build into OUT_DIR/<split>/dog (a
pair directory that report.py's functions and `p2m train` can use) and its floor printed per held-out clip and
per tenth of each clip:

  report    the report's split: D1_009_KAN01_002 and D1_ex03_KAN02_012 held out
  swap      D1_009_KAN01_002 and D1_053_KAN01_002 held out, D1_ex03_KAN02_012 trained on
  temporal  the report's dog-temporal pair: the last ~20 % of each of D1_053, D1_ex03 and D1_009 held out (a gap
            of 100 source frames after the part trained on), every other clip trained on
"""
import argparse
import contextlib
import io
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gt_metrics  # noqa: E402
import make_paired  # noqa: E402


def clip(name, span=None):
    return (f"dog/{name}.bvh", span)


OTHERS = [clip("D1_004_KAN01_001"), clip("D1_007_KAN01_001"), clip("D1_008_KAN01_001"), clip("D1_010_KAN01_002"),
          clip("D1_010_KAN01_004")]
SPLITS = {
    "report": (make_paired.PAIRS["dog"]["train"], make_paired.PAIRS["dog"]["eval"]),
    # D1_ex03 first: make_paired analyses the skeleton on the first training clip (as the report puts D1_053 first).
    "swap": ([clip("D1_ex03_KAN02_012")] + OTHERS, [clip("D1_009_KAN01_002"), clip("D1_053_KAN01_002")]),
    # The report's second dog pair (make_paired.PAIRS["dog-temporal"]).
    "temporal": (make_paired.PAIRS["dog-temporal"]["train"], make_paired.PAIRS["dog-temporal"]["eval"]),
}


def check_held_out(name, train, held):
    """Refuses a split whose held-out frames are also trained on (the whole file, or overlapping spans)."""
    for path, span in held:
        for t_path, t_span in train:
            if t_path != path:
                continue
            if span is None or t_span is None or (t_span[0] < span[1] and span[0] < t_span[1]):
                raise SystemExit(f"split_floor.py: split {name}: held-out {path} {span or 'whole'} overlaps the "
                                 f"training {t_span or 'whole'}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--split", action="append", choices=sorted(SPLITS), help="default: all")
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                                   "shared", "data"))
    a = ap.parse_args()
    for name in a.split or sorted(SPLITS):
        train, held = SPLITS[name]
        check_held_out(name, train, held)
        cfg = dict(make_paired.PAIRS["dog"], train=train, eval=held)
        root = os.path.join(a.out, name)
        if not os.path.exists(os.path.join(root, "dog", "pair.json")):
            with contextlib.redirect_stdout(io.StringIO()):  # make_paired reports what it wrote
                make_paired.build("dog", cfg, a.data, root)
        frames = gt_metrics.pose_set_oracle_frames(os.path.join(root, "dog"))
        every = np.concatenate(list(frames.values()))
        print(f"{name}: floor {every.mean():.2f} deg (median {np.median(every):.2f}) over {every.size} held-out frames")
        for clip_name, e in frames.items():
            tenths = " ".join(f"{t.mean():.1f}" for t in np.array_split(e, 10))
            print(f"  {clip_name}: {e.mean():.2f} (median {np.median(e):.2f}); by tenths: {tenths}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
