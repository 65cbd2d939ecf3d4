#!/bin/sh
# Regenerates the golden files of the current formats (docs/model-format.md, "Compatibility"):
#   model-v2.otlm       compact model, format 2 (stamped with the writing otl's release)
#   checkpoint-v4.otlc  checkpoint, format 4 (the same training run, stamped the same)
#   probes.libsvm       12 fixed feature vectors (61 features, labels 0..2)
#   probes.expected     what model-v2.otlm predicts for them: "class confidence" per line
# from a tiny deterministic training run (seeded synthetic data, one online pass).  Run it
# ONLY when a format version changes, and keep the files of the previous versions: the tests
# prove that the new build still reads them (or clearly refuses them).  Kept from earlier
# formats, the same run: model-v1.otlm (compact model 1), checkpoint-v3.otlc (checkpoint 3)
# and checkpoint-v2.otlc (checkpoint 2, as otl 0.2.0 wrote it).  golden_run.hpp states this
# run's options and the release it ran with, for the tests: change it with them.  The host
# tests read the files from here; the Cortex-M7 image embeds them at configure time.
# usage: tests/data/golden/make_golden.sh [path/to/otl]   (default build/release/bin/otl)
set -eu
otl=${1:-build/release/bin/otl}
here=$(dirname "$0")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$otl" orf-synth "$tmp/train.libsvm" "$here/probes.libsvm" --train-samples 1000 --test-samples 12 --seed 2021
# --memory-bytes 43288: what --nodes 31 bought when the first goldens were made (the storage
# accounting, so the budget --nodes gives, changed since; the pools are the same): every
# golden is one training run, so each format's file is the others' bytes re-framed.
"$otl" orf-train "$tmp/train.libsvm" --out "$here/model-v2.otlm" --checkpoint-out "$here/checkpoint-v4.otlc" \
  --trees 6 --tests 6 --counter 10 --depth 8 --memory-bytes 43288 --seed 2021
"$otl" orf-predict --model "$here/model-v2.otlm" "$here/probes.libsvm" --predictions "$here/probes.expected"
ls -l "$here"
