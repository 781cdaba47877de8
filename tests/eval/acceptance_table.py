#!/usr/bin/env python3
"""Prints the acceptance table of issue 4 from the OUT_DIR of run_acceptance.sh (standard library only).

  tests/eval/acceptance_table.py OUT_DIR

Columns: training seconds, mean jitter (x100, / H) and its split into the root's own path and the
positions relative to the root, contact consistency, foot sliding, precision at 0.2 / 0.225 / 0.25 / 0.275 H
and recall at 0.25 H (below 0.2 H every run scores 0); then the acceptance ratios per target (jitter against frame-level, contact points
above frame-level, precision against no-gan).
"""
import json
import os
import sys

TARGETS = ("fox", "elephant")
VARIANTS = ("p2m", "frame-level", "no-gan")


def load(out, name):
    with open(os.path.join(out, name + ".json")) as f:
        j = json.load(f)
    with open(os.path.join(out, name + ".seconds")) as f:
        j["seconds"] = f.read().strip()
    return j


def main():
    if len(sys.argv) != 2:
        print("usage: acceptance_table.py OUT_DIR", file=sys.stderr)
        return 2
    out = sys.argv[1]
    print(f"{'target':9} {'variant':12} {'train s':>7} {'jitter':>7} {'root':>6} {'rel':>6} {'contact':>8} "
          f"{'slide':>6} {'p@.2':>6} {'p@.225':>6} {'p@.25':>6} {'p@.275':>6} {'r@.25':>6}")
    rows = {}
    for target in TARGETS:
        for variant in VARIANTS:
            name = f"{target}-{variant}"
            try:
                j = load(out, name)
            except OSError:
                continue
            m = j["mean"]
            prec = dict(zip(m["epsilons"], m["precision_curve"]))
            rec = dict(zip(m["epsilons"], m["recall_curve"]))
            rows[name] = (m, prec)
            print(f"{target:9} {variant:12} {j['seconds']:>7} {m['jitter']:7.3f} {m.get('jitter_root', 0):6.3f} "
                  f"{m.get('jitter_root_relative', 0):6.3f} {100 * m['contact_consistency']:7.1f}% "
                  f"{m['foot_slide']:6.3f} {100 * prec[0.2]:5.1f}% {100 * prec[0.225]:5.1f}% {100 * prec[0.25]:5.1f}% "
                  f"{100 * prec[0.275]:5.1f}% {100 * rec[0.25]:5.1f}%")
    for target in TARGETS:
        names = [f"{target}-{v}" for v in VARIANTS]
        if not all(n in rows for n in names):
            continue
        (p, pp), (f, _), (_, np_) = (rows[n] for n in names)
        print(f"{target}: jitter {p['jitter'] / f['jitter']:.2f}x frame-level (needs <= 0.5), root-relative "
              f"{p['jitter_root_relative'] / f['jitter_root_relative']:.2f}x; contact {100 * p['contact_consistency']:.1f}% "
              f"({100 * (p['contact_consistency'] - f['contact_consistency']):+.1f} points); precision@0.25H "
              f"{100 * pp[0.25]:.1f}% vs no-gan {100 * np_[0.25]:.1f}%")
    return 0


if __name__ == "__main__":
    sys.exit(main())
