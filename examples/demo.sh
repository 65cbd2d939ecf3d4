#!/usr/bin/env bash
# The main job: installs what is missing, builds the release preset, then replays drives
# through the whole system with `otl replay` (learning on-line from the camera, evaluating,
# writing a report):
#   1. a synthetic KITTI-format drive written by `otl synth`, evaluated on a second one;
#   2. the real KITTI tracking sequence 0000 (frames 20..129) taught by its KITTI-trained RRC
#      camera detections (auto-discovered), when ../shared/data/kitti (or $OTL_DATA_DIR) exists.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

toolchains/install-packages.sh host
cmake --preset release >/dev/null
cmake --build --preset release

OTL="$ROOT/build/release/bin/otl"
OUT="$ROOT/build/release/demo"
rm -rf "$OUT"
mkdir -p "$OUT"

echo "== otl synth: a 300-frame training drive and a 100-frame evaluation drive"
"$OTL" synth --out "$OUT/synth-train" --frames 300 --seed 2021 --quiet
"$OTL" synth --out "$OUT/synth-eval" --frames 100 --seed 7 --quiet
echo "== otl replay (synthetic drive, held-out drive for evaluation)"
"$OTL" replay "$OUT/synth-train" --eval "$OUT/synth-eval" --out "$OUT/replay-synth" --checkpoint-every 100
REPORTS=("$OUT/replay-synth/index.html")

DATA="${OTL_DATA_DIR:-$ROOT/../shared/data/kitti}"
if [[ -d "$DATA" ]]; then
  echo "== otl replay $DATA (KITTI tracking 0000, RRC camera detections, last 20 % of the frames held out)"
  "$OTL" replay "$DATA" --sequence 0000 --out "$OUT/replay-kitti-0000" --ablation
  REPORTS+=("$OUT/replay-kitti-0000/index.html")
  DETS="$DATA/detections/tracking/training"
  echo "== otl replay $DATA (RRC cars and pedestrians + PointRCNN cyclists teaching together)"
  "$OTL" replay "$DATA" --sequence 0000 --out "$OUT/replay-kitti-0000-rrc-pointrcnn" \
    --detections car="$DETS/rrc_Car/0000.txt" --detections pedestrian="$DETS/rrc_Pedestrian/0000.txt" \
    --detections cyclist="$DETS/pointrcnn_Cyclist/0000.txt"
  REPORTS+=("$OUT/replay-kitti-0000-rrc-pointrcnn/index.html")
else
  echo "== no KITTI data at $DATA: only the synthetic drive was replayed"
fi
echo
echo "Reports (open in a browser):"
printf '  %s\n' "${REPORTS[@]}"
