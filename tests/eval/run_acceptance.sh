#!/usr/bin/env bash
# Acceptance evaluation of issue 4 (not run in CI): trains the method and its two baselines on 6 of the 8
# MANN dog clips for the Fox and the elephant, evaluates each on the 2 held-out clips, prints a table.
#
#   tests/eval/run_acceptance.sh BUILD_DIR OUT_DIR          # default settings (the CLI's default budget)
#   STEPS=400 tests/eval/run_acceptance.sh BUILD_DIR OUT_DIR # a smaller budget (say so when reporting)
#
# Held out (never trained on): D1_010_KAN01_004 (run) and D1_009_KAN01_002 (walk/trot).
set -euo pipefail
BUILD=${1:?usage: run_acceptance.sh BUILD_DIR OUT_DIR}
OUT=${2:?usage: run_acceptance.sh BUILD_DIR OUT_DIR}
HERE=$(cd "$(dirname "$0")" && pwd)
DATA=${P2M_SHARED_DATA:-$HERE/../../../shared/data}
P2M=$BUILD/bin/p2m
THREADS=${THREADS:-2}
mkdir -p "$OUT"

TRAIN=(D1_004_KAN01_001 D1_007_KAN01_001 D1_008_KAN01_001 D1_010_KAN01_002 D1_053_KAN01_002 D1_ex03_KAN02_012)
HELD=(D1_010_KAN01_004 D1_009_KAN01_002)
SRC=(); for c in "${TRAIN[@]}"; do SRC+=("$DATA/dog/$c.bvh"); done
EVAL=(); for c in "${HELD[@]}"; do EVAL+=("$DATA/dog/$c.bvh"); done
declare -A TARGETS=([fox]="$DATA/gltf/Fox.glb" [elephant]="$DATA/zoo/ganimator_Elephant_idle1.bvh")

STEP_ARGS=()
if [[ -n "${STEPS:-}" ]]; then STEP_ARGS=(--steps "$STEPS"); fi

for target in fox elephant; do
  for variant in p2m frame-level no-gan; do
    name=$target-$variant
    if [[ ! -f "$OUT/$name.json" ]]; then
      start=$(date +%s)
      "$P2M" train --source "${SRC[@]}" --target "${TARGETS[$target]}" --out "$OUT/$name.p2m" \
        --variant "$variant" --threads "$THREADS" "${STEP_ARGS[@]}" --progress-every 100 > "$OUT/$name.train.log"
      end=$(date +%s)
      echo "$((end - start))" > "$OUT/$name.seconds"
      "$P2M" eval --model "$OUT/$name.p2m" --input "${EVAL[@]}" --json > "$OUT/$name.json"
      "$P2M" retarget --model "$OUT/$name.p2m" --input "${EVAL[0]}" --out "$OUT/$name.run.bvh" > /dev/null
    fi
    echo "done $name ($(cat "$OUT/$name.seconds") s)"
  done
done

python3 "$HERE/acceptance_table.py" "$OUT"
