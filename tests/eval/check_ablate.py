#!/usr/bin/env python3
"""`p2m train --ablate` does what it says, read back from the model file's loss history (`p2m eval --history`).

  tests/eval/check_ablate.py P2M SAMPLES_DIR

Two steps on the project's samples per ablation; the generator's total must be the weighted sum of its terms
with the default weights (docs/method.md §5) (cycle 1, auto-encoding 0.1, ee offset 5, ee velocity 100, contact 5, adversarial 0.1; the grounded root's
ground contact 5 and penetration 5; the root loss 2)
and the ablated term's weight 0 (dm-to-g and root: the term is not computed at all); an unknown ablation is one
error line and exit 1 with no model file.
"""
import json
import os
import subprocess
import sys
import tempfile

W = {"cycle": 1, "auto_encoding": 0.1, "ee_offset": 5, "ee_velocity": 100, "contact": 5, "adversarial_pose": 0.1,
     "adversarial_motion": 0.1, "ground_contact": 5, "penetration": 5, "root": 2}
ABLATED = {None: [], "contact": ["contact"], "ee": ["ee_offset", "ee_velocity"], "dm-to-g": ["adversarial_motion"],
           "root": ["root"]}
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def main():
    p2m, samples = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        model = os.path.join(tmp, "m.p2m")
        for ablation, zero in ABLATED.items():
            cmd = [p2m, "train", "--source", os.path.join(samples, "dog_walk_short.bvh"), "--target",
                   os.path.join(samples, "trex_poses.bvh"), "--out", model, "--steps", "2", "--batch", "2",
                   "--window", "16", "--threads", "1"] + (["--ablate", ablation] if ablation else [])
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            h = json.loads(subprocess.run([p2m, "eval", "--model", model, "--history"], check=True,
                                          capture_output=True, text=True).stdout)["history"]
            check(len(h) == 2, f"{ablation}: 2 history records")
            for r in h:
                want = sum(w * r[k] for k, w in W.items() if k not in zero)
                full = sum(w * r[k] for k, w in W.items())
                check(abs(r["generator_total"] - want) <= 1e-4 * max(1, abs(want)),
                      f"{ablation}: step {r['step']} G total {r['generator_total']:.6f} = weighted sum without "
                      f"{zero or 'nothing'} {want:.6f}")
                if zero and ablation not in ("dm-to-g", "root"):
                    check(abs(full - want) > 1e-5, f"{ablation}: the ablated term counted {full - want:.2g} (not 0)")
            if ablation == "root":
                check(all(r["root"] == 0 for r in h), "root: no root term in the G step")
            else:
                check(all(r["root"] != 0 for r in h), f"{ablation}: the root term is in the G step")
            if ablation == "dm-to-g":
                check(all(r["adversarial_motion"] == 0 for r in h), "dm-to-g: no D_M term in the G step")
            else:
                check(all(r["adversarial_motion"] != 0 for r in h), f"{ablation}: the D_M term is in the G step")
        os.remove(model)
        r = subprocess.run([p2m, "train", "--source", os.path.join(samples, "dog_walk_short.bvh"), "--target",
                            os.path.join(samples, "trex_poses.bvh"), "--out", model, "--ablate", "nope"],
                           capture_output=True, text=True)
        lines = r.stderr.strip().splitlines()
        check(r.returncode == 1 and len(lines) == 1 and "--ablate" in lines[0] and "nope" in lines[0]
              and not os.path.exists(model), f"unknown ablation: one line, exit 1, no file ({r.stderr.strip()})")
    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
