#!/bin/sh
# Regenerates the golden files of the current formats (docs/model-format.md, "Compatibility"):
#   model-v1.otlm       compact model, format 1
#   checkpoint-v3.otlc  checkpoint, format 3 (the same training run)
#   probes.libsvm       12 fixed feature vectors (61 features, labels 0..2)
#   probes.expected     what model-v1.otlm predicts for them: "class confidence" per line
# from a tiny deterministic training run (seeded synthetic data, one online pass).  Run it
# ONLY when a format version changes, and keep the files of the previous versions: the tests
# prove that the new build still reads them (or clearly refuses them).  checkpoint-v2.otlc is
# such a file: the same run written by otl 0.2.0's checkpoint format 2.
# usage: tests/data/golden/make_golden.sh [path/to/otl]   (default build/release/bin/otl)
set -eu
otl=${1:-build/release/bin/otl}
here=$(dirname "$0")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$otl" orf-synth "$tmp/train.libsvm" "$here/probes.libsvm" --train-samples 1000 --test-samples 12 --seed 2021
"$otl" orf-train "$tmp/train.libsvm" --out "$here/model-v1.otlm" --checkpoint-out "$here/checkpoint-v3.otlc" \
  --trees 6 --tests 6 --counter 10 --depth 8 --nodes 31 --seed 2021
"$otl" orf-predict --model "$here/model-v1.otlm" "$here/probes.libsvm" --predictions "$here/probes.expected"
ls -l "$here"
