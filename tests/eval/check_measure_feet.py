#!/usr/bin/env python3
"""measure_feet.py's slide decomposition on synthetic BVH files whose answer is known by hand: a body that
glides with both feet planted slides 1 unit a frame per foot, all of which a root following the feet
removes (slide_root_cancelled 0), the same at every position in the stance; legs that swing their feet
apart symmetrically slide as much, none of which a root move removes.

    check_measure_feet.py OUT_DIR"""
import json
import math
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
FRAMES = 20
HIERARCHY = """HIERARCHY
ROOT Hips
{
  OFFSET 0 50 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LLeg
  {
    OFFSET -10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -50 0
    }
  }
  JOINT RLeg
  {
    OFFSET 10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -50 0
    }
  }
  JOINT Head
  {
    OFFSET 0 20 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 10 0
    }
  }
}
"""


def write(path, rows):
    lines = [HIERARCHY, "MOTION", f"Frames: {len(rows)}", "Frame Time: 0.0333333"]
    lines += [" ".join(f"{v:.6f}" for v in r) for r in rows]
    path.write_text("\n".join(lines) + "\n")


def frame(x=0.0, left_z=0.0, right_z=0.0):
    # Hips position and rotation, then each leg's Z rotation (degrees), the head still.
    return [x, 50, 0, 0, 0, 0, left_z, 0, 0, right_z, 0, 0, 0, 0, 0]


def measure(out, source, target):
    r = subprocess.run([sys.executable, str(HERE / "measure_feet.py"), "--source", str(source), "--target", str(target),
                        "--poses", str(source), "--feet", "LLeg_End=LLeg_End", "RLeg_End=RLeg_End",
                        "--source-head", "Head_End", "--target-head", "Head_End", "--json"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL measure_feet.py exits {r.returncode}: {r.stderr.strip()}")
    return json.loads(r.stdout)


failures = 0


def check(what, ok, detail=""):
    global failures
    print(("ok   " if ok else "FAIL ") + what + (f" ({detail})" if detail and not ok else ""))
    failures += not ok


def main():
    out = pathlib.Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    source = out / "standing.bvh"
    write(source, [frame() for _ in range(FRAMES)])  # every foot planted on every frame
    glide = out / "glide.bvh"
    write(glide, [frame(x=float(f)) for f in range(FRAMES)])
    # Feet at 50 * sin(angle) from under the hips: 0.1 degree more a frame, the left foot left, the right right.
    swing = out / "swing.bvh"
    write(swing, [frame(left_z=-0.1 * f, right_z=0.1 * f) for f in range(FRAMES)])

    g = measure(out, source, glide)
    h = g["H_target"]  # from the hips: the leg's chain (10 across, 50 down) plus the head's (20 + 10)
    check("H is the leg's chain plus the head's", abs(h - 90.0) < 1e-9, h)
    expected = 100.0 / h  # 1 unit a frame, in % of H
    check("the gliding body's feet slide 1 unit a frame", abs(g["foot_slide"] - expected) < 1e-6, g["foot_slide"])
    check("a root following the planted feet removes all of it", abs(g["slide_root_cancelled"]) < 1e-6, g["slide_root_cancelled"])
    bins = g["slide_by_stance_position"]
    check("the stance positions are the six bins", list(bins) == ["0", "1", "2", "3-4", "5-7", "8+"], list(bins))
    check("the same slide at every position in the stance", all(abs(v - expected) < 1e-6 for v in bins.values()), bins)

    s = measure(out, source, swing)
    # Frames 1..19 move each foot 50 (sin(0.1 t deg) - sin(0.1 (t - 1) deg)) across: their mean telescopes.
    swing_slide = 100 * 50 * math.sin(math.radians(0.1 * (FRAMES - 1))) / (FRAMES - 1) / h
    check("the swinging feet slide as their angles say", abs(s["foot_slide"] - swing_slide) < 1e-6, (s["foot_slide"], swing_slide))
    check("a root move removes none of a symmetric swing", abs(s["slide_root_cancelled"] - s["foot_slide"]) < 1e-9,
          (s["slide_root_cancelled"], s["foot_slide"]))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
