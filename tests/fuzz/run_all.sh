#!/usr/bin/env bash
# The long fuzz runs of docs/fuzzing.md: every libFuzzer target of the fuzz preset for
# SECONDS each (default 600), one after the other in one process each (one core), each from its seed
# corpus in tests/fuzz/corpus/<name>/ plus a scratch corpus in build/fuzz/corpora/<name>/
# (kept between runs; new inputs land there, never in the source tree).
#   cmake --preset fuzz && cmake --build --preset fuzz
#   tests/fuzz/run_all.sh 600                   # every target, 10 minutes each
#   tests/fuzz/run_all.sh 600 libsvm checkpoint # only those
# The KITTI-derived targets also start from the real data when it is there
# ($OTL_DATA_DIR or ../shared/data/kitti): a few velodyne frames cut to 64 KiB, the
# calibration, label, oxts and detection files.  Nothing of it is copied into the source tree.
# A crash stops that target and leaves crash-<sha1> in build/fuzz/corpora/<name>/; the
# summary line of each target (executions, coverage, crashes) goes to build/fuzz/corpora/summary.txt.
set -uo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
SECONDS_EACH=${1:-600}
shift || true
BIN=$ROOT/build/fuzz/bin
WORK=$ROOT/build/fuzz/corpora
DATA=${OTL_DATA_DIR:-$ROOT/../shared/data/kitti}
TARGETS=("$@")
if [[ ${#TARGETS[@]} -eq 0 ]]; then
  TARGETS=(velodyne calib labels detections frame_names cluster_features compact_model checkpoint libsvm resume_state)
fi
declare -A MAX_LEN=([velodyne]=65536 [calib]=4096 [labels]=4096 [detections]=4096 [frame_names]=1024
                    [cluster_features]=65536 [compact_model]=65536 [checkpoint]=262144 [libsvm]=65536
                    [resume_state]=262144)

# Real-data seeds (run time only): small slices of the KITTI files each target reads.
seed_from_data() {
  local name=$1 dir=$2
  [[ -d $DATA ]] || return 0
  local t=$DATA/tracking/training
  case $name in
    velodyne|cluster_features)
      find "$t/velodyne" -name '*.bin' 2>/dev/null | sort | head -4 | while read -r f; do
        head -c 65536 "$f" >"$dir/kitti-$(basename "$(dirname "$f")")-$(basename "$f")"
      done ;;
    calib) for f in "$t"/calib/*.txt; do [[ -f $f ]] && cp "$f" "$dir/kitti-calib-$(basename "$f")"; done ;;
    labels)
      for f in "$t"/label_02/*.txt; do [[ -f $f ]] && head -c 4096 "$f" >"$dir/kitti-label02-$(basename "$f")"; done
      find "$DATA/object/training/label_2" -name '*.txt' 2>/dev/null | sort | head -4 | while read -r f; do
        cp "$f" "$dir/kitti-label2-$(basename "$f")"; done ;;
    detections)
      find "$DATA/detections" -name '*.txt' 2>/dev/null | sort | head -12 | while read -r f; do
        head -c 4096 "$f" >"$dir/kitti-det-$(basename "$(dirname "$f")")-$(basename "$f")"; done ;;
    frame_names)
      find "$t/velodyne" -name '*.bin' -printf '%f\n' 2>/dev/null | sort | head -16 >"$dir/kitti-names.txt" ;;
  esac
}

mkdir -p "$WORK"
: >"$WORK/summary.txt"
failed=0
for name in "${TARGETS[@]}"; do
  exe=$BIN/otl_fuzz_$name
  if [[ ! -x $exe ]]; then echo "run_all.sh: no $exe (build the fuzz preset)" >&2; failed=1; continue; fi
  scratch=$WORK/$name
  mkdir -p "$scratch"
  seed_from_data "$name" "$scratch"
  log=$WORK/$name.log
  echo "== $name: ${SECONDS_EACH}s (log: $log)"
  (cd "$scratch" && "$exe" -max_total_time="$SECONDS_EACH" -max_len="${MAX_LEN[$name]}" \
      -rss_limit_mb=2048 -print_final_stats=1 "$scratch" "$ROOT/tests/fuzz/corpus/$name") >"$log" 2>&1
  rc=$?
  stats=$(grep -E '^#[0-9]+[[:space:]]+(DONE|INITED)' "$log" | tail -1)
  crashes=$(find "$scratch" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'timeout-*' -o -maxdepth 1 -name 'oom-*' | wc -l)
  line="$name: rc=$rc ${stats} crash/timeout/oom files: $crashes"
  echo "$line" | tee -a "$WORK/summary.txt"
  [[ $rc -ne 0 ]] && failed=1
done
exit $failed
