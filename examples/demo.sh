#!/usr/bin/env bash
# The main job: installs what is missing, builds the release preset and runs otl on the
# real KITTI sample (../shared/data/kitti or $OTL_DATA_DIR) when present, else on a small
# KITTI-format directory written for the occasion.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

toolchains/install-packages.sh host
cmake --preset release >/dev/null
cmake --build --preset release

OTL="$ROOT/build/release/bin/otl"
DATA="${OTL_DATA_DIR:-$ROOT/../shared/data/kitti}"
if [[ -d "$DATA" ]]; then
  echo "== otl info $DATA"
  "$OTL" info "$DATA"
else
  SAMPLE="$ROOT/build/release/sample-kitti"
  echo "== no KITTI data at $DATA: writing a synthetic KITTI-format sample to $SAMPLE"
  rm -rf "$SAMPLE"
  "$OTL" write-sample "$SAMPLE"
  echo "== otl info $SAMPLE"
  "$OTL" info "$SAMPLE"
fi
