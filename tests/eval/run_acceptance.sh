#!/usr/bin/env bash
# Acceptance evaluation of issue 12 (not run in CI): trains the method and its two baselines on the MANN dog
# clips that are not held out, for the Fox, the elephant and a chicken (a biped target), evaluates each on
# the held-out clips raw (--cleanup off: the network's output) and cleaned (--cleanup on), on the clips
# as written, and prints every metric (acceptance_table.py).
#
#   tests/eval/run_acceptance.sh BUILD_DIR OUT_DIR                  # default settings (the CLI's default budget)
#   STEPS=400 tests/eval/run_acceptance.sh BUILD_DIR OUT_DIR        # a smaller budget (say so when reporting)
#   TARGETS="fox" VARIANTS="p2m frame-level" ...                    # a subset
#   ROOT_HEIGHT=integrated ...                                      # METHOD's integrated root (the "before")
#   PRECISION=fp32 SEED=2 ...                                       # p2m train --precision / --seed (default auto, 1)
#   TRAIN_ARGS="--loss-weight contact=50 --steps 4800" ...          # more p2m train options, as given
#   SPLIT=temporal ...                                              # the walks held out in time (below)
#
# Held out (never trained on): D1_010_KAN01_004 (a run: the dog's feet are rarely planted) and the two
# contact-rich walks D1_053_KAN01_002 and D1_ex03_KAN02_012 (the dog in contact half the time or more).
# SPLIT=temporal holds out only the walks' ends, as the paired benchmark's dog-temporal pair does
# (tests/eval/walk_spans.py): frames 3000-3843 of D1_053 and 2800-3593 of D1_ex03 (60 fps); the frames
# before them, less a gap of 100, are trained on. Their standing and weight shifting, which no other clip
# has, is then in the training data; the frames scored are still never trained on (docs/status.md,
# session 19, has what each split measures).
set -euo pipefail
BUILD=${1:?usage: run_acceptance.sh BUILD_DIR OUT_DIR}
OUT=${2:?usage: run_acceptance.sh BUILD_DIR OUT_DIR}
HERE=$(cd "$(dirname "$0")" && pwd)
DATA=${P2M_SHARED_DATA:-$HERE/../../../shared/data}
P2M=$BUILD/bin/p2m
THREADS=${THREADS:-2}
mkdir -p "$OUT"

TRAIN=(D1_004_KAN01_001 D1_007_KAN01_001 D1_008_KAN01_001 D1_009_KAN01_002 D1_010_KAN01_002)
HELD=(D1_010_KAN01_004 D1_053_KAN01_002 D1_ex03_KAN02_012)
SRC=(); for c in "${TRAIN[@]}"; do SRC+=("$DATA/dog/$c.bvh"); done
EVAL=(); for c in "${HELD[@]}"; do EVAL+=("$DATA/dog/$c.bvh"); done
cut() {  # cut CLIP FIRST END: frames [FIRST, END) of CLIP as $OUT/clips/CLIP_FIRST_END.bvh; prints that path
  local piece=$OUT/clips/$1_$2_$3.bvh
  mkdir -p "$OUT/clips"
  [[ -f "$piece" ]] || python3 "$HERE/cut_clip.py" "$DATA/dog/$1.bvh" "$2" "$3" "$piece"
  echo "$piece"
}
case ${SPLIT:-clips} in
  clips) ;;
  temporal)
    EVAL=("$DATA/dog/D1_010_KAN01_004.bvh")
    while read -r clip first end part; do
      piece=$(cut "$clip" "$first" "$end")
      if [[ $part == trained ]]; then SRC+=("$piece"); else EVAL+=("$piece"); fi
    done < <(python3 "$HERE/walk_spans.py")
    ;;
  *) echo "run_acceptance.sh: SPLIT=${SPLIT} is not clips or temporal" >&2; exit 2 ;;
esac
declare -A POSES=(
  [fox]="$DATA/gltf/Fox.glb"
  [elephant]="$DATA/zoo/ganimator_Elephant_idle1.bvh"
  [chicken]="$DATA/zoo/truebones_Chicken_Walk.bvh $DATA/zoo/truebones_Chicken_IdlePecking.bvh"
)

STEP_ARGS=()
if [[ -n "${STEPS:-}" ]]; then STEP_ARGS=(--steps "$STEPS"); fi
ROOT_ARGS=(--root-height "${ROOT_HEIGHT:-grounded}")
RUN_ARGS=(--precision "${PRECISION:-auto}" --seed "${SEED:-1}")
read -r -a EXTRA_ARGS <<< "${TRAIN_ARGS:-}"

for target in ${TARGETS:-fox elephant chicken}; do
  for variant in ${VARIANTS:-p2m frame-level no-gan}; do
    name=$target-$variant
    if [[ ! -f "$OUT/$name.p2m" || ! -f "$OUT/$name.seconds" ]]; then
      start=$(date +%s)
      # shellcheck disable=SC2086
      "$P2M" train --source "${SRC[@]}" --target ${POSES[$target]} --out "$OUT/$name.p2m" \
        --variant "$variant" --threads "$THREADS" "${STEP_ARGS[@]}" "${ROOT_ARGS[@]}" "${RUN_ARGS[@]}" --progress-every 100 \
        ${EXTRA_ARGS[@]+"${EXTRA_ARGS[@]}"} > "$OUT/$name.train.log"
      end=$(date +%s)
      echo "$((end - start))" > "$OUT/$name.seconds"
    fi
    for cleanup in off on; do
      json=$OUT/$name.cleanup-$cleanup.json
      [[ -f "$json" ]] || "$P2M" eval --model "$OUT/$name.p2m" --input "${EVAL[@]}" --cleanup "$cleanup" --json > "$json"
    done
    [[ -f "$OUT/$name.walk.bvh" ]] || "$P2M" retarget --model "$OUT/$name.p2m" --input "${EVAL[1]}" --out "$OUT/$name.walk.bvh" > /dev/null
    echo "done $name ($(cat "$OUT/$name.seconds") s)"
  done
done

python3 "$HERE/acceptance_table.py" "$OUT"
