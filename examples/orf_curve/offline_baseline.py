#!/usr/bin/python3
"""Offline baseline of the paper's learning curve (Fig. 3): a batch random forest refit
from scratch on the first k*step training samples, evaluated on the test set after each
step, repeated over seeds.  Prints the same table and JSON as `otl orf-curve`.

Needs Debian's python3-sklearn; run with /usr/bin/python3.  No test depends on it.

  /usr/bin/python3 examples/orf_curve/offline_baseline.py --train TRAIN.libsvm --test TEST.libsvm \
      [--step 100] [--steps 10] [--seeds 10] [--seed 2021] [--features 61] [--classes 3] [--json OUT.json]
"""
import argparse
import json
import statistics
import sys

import numpy as np
from sklearn.datasets import load_svmlight_file
from sklearn.ensemble import RandomForestClassifier
from sklearn.metrics import confusion_matrix, f1_score


def load(path, features):
    try:
        x, y = load_svmlight_file(path, n_features=features, zero_based=False)
    except ValueError as error:  # sklearn names the problem, not the line
        sys.exit(f"{path}: {error}")
    return x.toarray().astype(np.float32), y.astype(int)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--train", required=True)
    p.add_argument("--test", required=True)
    p.add_argument("--step", type=int, default=100)
    p.add_argument("--steps", type=int, default=10)
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--seed", type=int, default=2021)
    p.add_argument("--features", type=int, default=61)
    p.add_argument("--classes", type=int, default=3)
    p.add_argument("--trees", type=int, default=100)
    p.add_argument("--depth", type=int, default=50)
    p.add_argument("--json")
    a = p.parse_args()
    x_train, y_train = load(a.train, a.features)
    x_test, y_test = load(a.test, a.features)
    labels = list(range(a.classes))
    steps = []
    for k in range(1, a.steps + 1):
        n = min(k * a.step, len(y_train))
        if (k - 1) * a.step >= len(y_train):
            break
        acc, f1, confusion = [], [], np.zeros((a.classes, a.classes), dtype=np.int64)
        for s in range(a.seeds):
            forest = RandomForestClassifier(n_estimators=a.trees, max_depth=a.depth, random_state=a.seed + s)
            forest.fit(x_train[:n], y_train[:n])
            predicted = forest.predict(x_test)
            acc.append(float(np.mean(predicted == y_test)))
            f1.append(float(f1_score(y_test, predicted, labels=labels, average="macro", zero_division=0)))
            confusion += confusion_matrix(y_test, predicted, labels=labels)
        std = (lambda v: statistics.stdev(v) if len(v) > 1 else 0.0)
        steps.append({"samples": n, "acc_mean": statistics.mean(acc), "acc_std": std(acc),
                      "macro_f1_mean": statistics.mean(f1), "macro_f1_std": std(f1),
                      "confusion": confusion.tolist()})
    print(f"{'samples':>8}  {'accuracy':<17}  {'macro-F1':<17}")
    for st in steps:
        print(f"{st['samples']:8d}  {st['acc_mean']:.4f} +- {st['acc_std']:.4f}  "
              f"{st['macro_f1_mean']:.4f} +- {st['macro_f1_std']:.4f}")
    print(f"({a.seeds} seeds from {a.seed}, sklearn RandomForestClassifier(n_estimators={a.trees}, "
          f"max_depth={a.depth}) refit on the first k*step samples)")
    if a.json:
        with open(a.json, "w") as out:
            json.dump({"steps": steps}, out)


if __name__ == "__main__":
    main()
