#!/usr/bin/env python3
"""Fleet merge benchmark (issue 20, docs/benchmarks.md "## fleet merge (issue 20)").

A base drive fixes the forest's warm-up feature scaling; three vehicles start from the base
checkpoint (otl replay --model-in) and learn three different synthetic drives (different
seeds and agent mixes); `otl model merge` combines their checkpoints.  Every forest is then
scored the same way on a fourth drive it never saw: `otl dataset --synth` turns the fourth
drive's ground-truth-matched clusters into labelled descriptor rows, `otl orf-predict` scores
each forest's compact model on them (macro-F1 over the three classes).  Beside them: the
base alone, the majority class of the vehicles' training ground truth, and a forest trained
from the base on the union of the three vehicles' learned samples (one online pass, the
vehicles' samples in vehicle order) as an upper reference.

usage: tests/bench/fleet_merge.py [--otl build/release/bin/otl] [--work DIR] [--frames 400]
                                  [--base-frames 150] [--keep]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

# name, seed, agent mix (otl synth --agents); the evaluation drive uses the default mix.
VEHICLES = [
    ("vehicle1", 101, "cars=14,pedestrians=4,cyclists=1,parked=6"),
    ("vehicle2", 102, "cars=6,pedestrians=10,cyclists=2,parked=6"),
    ("vehicle3", 103, "cars=8,pedestrians=3,cyclists=7,parked=6"),
]
BASE_SEED = 100
EVAL_SEED = 104


def run(cmd, log):
    log.write("$ " + " ".join(cmd) + "\n")
    log.flush()
    out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log.write(out.stdout)
    if out.returncode != 0:
        sys.stderr.write(out.stdout)
        raise SystemExit(f"failed ({out.returncode}): {' '.join(cmd)}")
    return out.stdout


def macro_f1(otl, model, rows, log):
    text = run([otl, "orf-predict", "--model", model, rows], log)
    m = re.search(r"samples (\d+)\s+accuracy ([0-9.]+)\s+macro-F1 ([0-9.]+)", text)
    return int(m.group(1)), float(m.group(2)), float(m.group(3))


def read_labels(path):
    with open(path) as f:
        return [int(line.split()[0]) for line in f if line.strip()]


def majority_macro_f1(train_labels, test_labels, classes=3):
    majority = max(range(classes), key=lambda k: (train_labels.count(k), -k))
    f1 = []
    for k in range(classes):
        tp = sum(1 for t in test_labels if t == k and majority == k)
        fp = sum(1 for t in test_labels if t != k and majority == k)
        fn = sum(1 for t in test_labels if t == k and majority != k)
        f1.append(0.0 if tp == 0 else 2 * tp / (2 * tp + fp + fn))
    return majority, sum(f1) / classes


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--otl", default="build/release/bin/otl")
    ap.add_argument("--work", help="working directory (default: a temporary one, removed at the end)")
    ap.add_argument("--frames", type=int, default=400, help="frames of each vehicle's drive and of the evaluation drive")
    ap.add_argument("--base-frames", type=int, default=150)
    ap.add_argument("--keep", action="store_true", help="keep the working directory")
    a = ap.parse_args()
    otl = os.path.abspath(a.otl)
    work = a.work or tempfile.mkdtemp(prefix="otl-fleet-")
    os.makedirs(work, exist_ok=True)
    log = open(os.path.join(work, "log.txt"), "w")
    j = lambda *p: os.path.join(work, *p)
    try:
        run([otl, "synth", "--out", j("base"), "--frames", str(a.base_frames), "--seed", str(BASE_SEED), "--quiet"], log)
        run([otl, "replay", j("base"), "--out", j("base-run"), "--no-comparators", "--force"], log)
        base_ckpt = j("base-run", "checkpoint.otl")
        run([otl, "synth", "--out", j("eval"), "--frames", str(a.frames), "--seed", str(EVAL_SEED), "--quiet"], log)
        run([otl, "dataset", j("eval"), "--out", j("eval.libsvm")], log)
        checkpoints, train_labels, union = [], [], []
        for name, seed, agents in VEHICLES:
            run([otl, "synth", "--out", j(name), "--frames", str(a.frames), "--seed", str(seed), "--agents", agents,
                 "--quiet"], log)
            # Learn every frame: hold out the evaluation drive's first frames (never scored here).
            run([otl, "replay", j(name), "--model-in", base_ckpt, "--eval", j("eval"), "--out", j(name + "-run"),
                 "--no-comparators", "--force"], log)
            shutil.rmtree(j(name))  # ~1.8 MB a frame
            checkpoints.append(j(name + "-run", "checkpoint.otl"))
            with open(j(name + "-run", "samples.libsvm")) as f:
                union.extend(line for line in f if line.strip())
        merge_out = run([otl, "model", "merge", *checkpoints, "--out", j("fleet.ckpt"), "--model-out", j("fleet.otl")], log)
        with open(j("union.libsvm"), "w") as f:
            f.writelines(union)
        run([otl, "orf-train", j("union.libsvm"), "--resume", base_ckpt, "--out", j("union.otl")], log)
        test = read_labels(j("eval.libsvm"))
        train = [int(line.split()[0]) for line in union]
        rows = [("base (before the drives)", j("base-run", "model.otl"))]
        rows += [(f"{name} (seed {seed}, {agents})", j(name + "-run", "model.otl")) for name, seed, agents in VEHICLES]
        rows += [("merged (otl model merge)", j("fleet.otl")), ("union of the samples (reference)", j("union.otl"))]
        print(f"evaluation drive: seed {EVAL_SEED}, {a.frames} frames, {len(test)} ground-truth rows "
              f"(car {test.count(0)}, pedestrian {test.count(1)}, cyclist {test.count(2)}); "
              f"vehicle drives {a.frames} frames, base drive {a.base_frames} frames")
        print(merge_out.strip())
        print(f"{'forest':58s} {'accuracy':>9s} {'macro-F1':>9s}")
        scores = {}
        for label, model in rows:
            n, acc, f1 = macro_f1(otl, model, j("eval.libsvm"), log)
            scores[label] = f1
            print(f"{label:58s} {acc:9.4f} {f1:9.4f}")
        majority, f1 = majority_macro_f1(train, test)
        print(f"{'majority class of the training samples (class %d)' % majority:58s} {'':9s} {f1:9.4f}")
        best_single = max(v for k, v in scores.items() if k.startswith("vehicle"))
        merged = scores["merged (otl model merge)"]
        print(f"merged - best single vehicle: {merged - best_single:+.4f} macro-F1")
        return 0 if merged >= best_single else 1
    finally:
        log.close()
        if not a.work and not a.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
