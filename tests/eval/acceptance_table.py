#!/usr/bin/env python3
"""Prints the acceptance table of issue 12 from the OUT_DIR of run_acceptance.sh (standard library only).

  tests/eval/acceptance_table.py OUT_DIR

One row per (target, variant, cleanup) and held-out clip, then the mean over the contact-rich walks
(D1_053_KAN01_002, D1_ex03_KAN02_012, or under SPLIT=temporal their held-out ends, named as
D1_053_KAN01_002_3000_3844). Columns, all on the clip as written: jitter (x100, / H) and its root
part, contact consistency, foot slide on the source's contact frames as a multiple of the dog's own,
contact_height (mean |planted foot height above the target's ground| / H), penetration (frames with a foot
more than 0.02 H under it), any_under (frames with any joint that far under: a tail, the hips; "-" in
files written before it existed), source_contact (share of the dog's (frame, foot) in contact), precision at 0.25 H.
Then the issue's targets on the walks: raw contact_height <= 0.06, penetration <= 5 %, consistency >= 0.85
and 5 points above frame-level; cleaned contact_height <= 0.03, penetration <= 1 %, slide <= 2x, consistency
>= 0.92.
"""
import json
import os
import sys

TARGETS = ("fox", "elephant", "chicken")
VARIANTS = ("p2m", "frame-level", "no-gan")
CLEANUPS = ("off", "on")
WALKS = ("D1_053_KAN01_002", "D1_ex03_KAN02_012")


def short(clip):
    return os.path.splitext(os.path.basename(clip))[0]


def load(out, name, cleanup):
    path = os.path.join(out, f"{name}.cleanup-{cleanup}.json")
    with open(path) as f:
        return json.load(f)


def slide_ratio(c):
    return c["foot_slide"] / c["source_foot_slide"] if c["source_foot_slide"] > 0 else float("nan")


def walk_mean(clips):
    walks = [c for c in clips if short(c["clip"]).startswith(WALKS)]
    if not walks:
        return None
    keys = ("jitter", "jitter_root", "contact_consistency", "contact_height", "penetration", "body_penetration",
            "source_contact", "precision", "foot_slide", "source_foot_slide")
    m = {k: sum(c[k] for c in walks) / len(walks) for k in keys if all(k in c for c in walks)}
    m["clip"] = "walks (mean)"
    return m


def row(target, variant, cleanup, c):
    print(f"{target:9} {variant:12} {cleanup:4} {short(c['clip']):18} {c['jitter']:7.3f} {c['jitter_root']:6.3f} "
          f"{100 * c['contact_consistency']:6.1f}% {slide_ratio(c):6.2f}x {c['contact_height']:7.3f} "
          f"{100 * c['penetration']:6.1f}% {percent(c.get('body_penetration'))} {100 * c['source_contact']:6.1f}% "
          f"{100 * c['precision']:6.1f}%")


def percent(x):
    return f"{100 * x:6.1f}%" if x is not None else f"{'-':>7}"


def main():
    if len(sys.argv) != 2:
        print("usage: acceptance_table.py OUT_DIR", file=sys.stderr)
        return 2
    out = sys.argv[1]
    print(f"{'target':9} {'variant':12} {'clean':4} {'clip':18} {'jitter':>7} {'root':>6} {'contact':>7} "
          f"{'slide':>7} {'planted':>7} {'under':>7} {'any_u':>7} {'src_c':>7} {'p@.25':>7}")
    walks = {}
    for target in TARGETS:
        for variant in VARIANTS:
            for cleanup in CLEANUPS:
                name = f"{target}-{variant}"
                try:
                    j = load(out, name, cleanup)
                except OSError:
                    continue
                for c in j["clips"]:
                    row(target, variant, cleanup, c)
                m = walk_mean(j["clips"])
                if m:
                    row(target, variant, cleanup, m)
                    walks[(target, variant, cleanup)] = m
    print()
    for target in TARGETS:
        p_raw, f_raw = walks.get((target, "p2m", "off")), walks.get((target, "frame-level", "off"))
        p_on = walks.get((target, "p2m", "on"))
        if p_raw:
            gap = 100 * (p_raw["contact_consistency"] - f_raw["contact_consistency"]) if f_raw else float("nan")
            print(f"{target} raw p2m on the walks: contact_height {p_raw['contact_height']:.3f} H (<= 0.06), "
                  f"penetration {100 * p_raw['penetration']:.1f} % (<= 5), consistency "
                  f"{100 * p_raw['contact_consistency']:.1f} % (>= 85, {gap:+.1f} points over frame-level, >= +5)")
        if p_on:
            print(f"{target} cleaned p2m on the walks: contact_height {p_on['contact_height']:.3f} H (<= 0.03), "
                  f"penetration {100 * p_on['penetration']:.1f} % (<= 1; any joint {percent(p_on.get('body_penetration')).strip()}), slide {slide_ratio(p_on):.2f}x the dog's "
                  f"(<= 2), consistency {100 * p_on['contact_consistency']:.1f} % (>= 92)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
