#!/usr/bin/python3
"""Single pass against offline (issue 15 item 8): on `otl orf-synth` streams, the online
forest that sees each of the 1000 training samples once, in stream order (`otl orf-curve
--step 1000 --steps 1`, plus the mode flags given), against an offline random forest
(sklearn RandomForestClassifier(n_estimators=100, max_depth=50)) fitted on the same 1000
rows with the same 61 features; both scored by macro-F1 on the stream's 2000 held-out
samples.  One row per data seed, then mean +- sample std and the gap in points.

Evaluation seeds: orf-synth --seed 2021..2030 (the default).  Tuning was done on other
seeds (--data-seeds 3001,3002,3003,3004,3005); see docs/benchmarks.md, "One pass vs offline".

Needs Debian's python3-sklearn; run with /usr/bin/python3 from the repository root:

  /usr/bin/python3 tests/bench/one_pass_vs_offline.py [--otl build/release/bin/otl]
      [--data-seeds 2021,...,2030] [--forest-seed 2021] [--work DIR] [--json OUT] -- [orf-curve flags]

Exit 0 when every run worked (the criterion's verdict is printed, not the exit code).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np
from sklearn.datasets import load_svmlight_file
from sklearn.ensemble import RandomForestClassifier
from sklearn.metrics import f1_score

FEATURES = 61
CLASSES = 3


def run(command):
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(command)}: exit {done.returncode}\n{done.stderr}")
    return done.stdout


def load(path):
    x, y = load_svmlight_file(path, n_features=FEATURES, zero_based=False)
    return x.toarray().astype(np.float32), y.astype(int)


def one_pass_f1(otl, train, test, forest_seed, flags, work, tag):
    out = os.path.join(work, f"curve_{tag}.json")
    run([otl, "orf-curve", train, test, "--step", "1000", "--steps", "1", "--seeds", "1",
         "--seed", str(forest_seed), "--json", out] + flags)
    with open(out) as f:
        steps = json.load(f)["steps"]
    if len(steps) != 1 or steps[0]["samples"] != 1000:
        sys.exit(f"{out}: expected one step at 1000 samples, got {steps}")
    return steps[0]["macro_f1_mean"]


def offline_f1(train, test, forest_seed):
    x_train, y_train = load(train)
    x_test, y_test = load(test)
    forest = RandomForestClassifier(n_estimators=100, max_depth=50, random_state=forest_seed)
    forest.fit(x_train, y_train)
    return float(f1_score(y_test, forest.predict(x_test), labels=list(range(CLASSES)), average="macro",
                          zero_division=0))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--otl", default="build/release/bin/otl")
    p.add_argument("--data-seeds", default=",".join(str(s) for s in range(2021, 2031)))
    p.add_argument("--forest-seed", type=int, default=2021)
    p.add_argument("--work")
    p.add_argument("--json")
    p.add_argument("flags", nargs="*", help="orf-curve flags after --")
    a = p.parse_args()
    seeds = [int(s) for s in a.data_seeds.split(",") if s]
    work = a.work or tempfile.mkdtemp(prefix="one_pass_")
    os.makedirs(work, exist_ok=True)
    rows = []
    print(f"{'data seed':>9}  {'one pass':>8}  {'offline':>8}  {'gap (pp)':>8}")
    for s in seeds:
        train = os.path.join(work, f"train_{s}.libsvm")
        test = os.path.join(work, f"test_{s}.libsvm")
        run([a.otl, "orf-synth", train, test, "--seed", str(s)])
        online = one_pass_f1(a.otl, train, test, a.forest_seed, a.flags, work, s)
        offline = offline_f1(train, test, a.forest_seed)
        rows.append({"data_seed": s, "one_pass_macro_f1": online, "offline_macro_f1": offline})
        print(f"{s:9d}  {online:8.4f}  {offline:8.4f}  {100 * (online - offline):+8.2f}", flush=True)
    online = [r["one_pass_macro_f1"] for r in rows]
    offline = [r["offline_macro_f1"] for r in rows]
    gaps = [100 * (x - y) for x, y in zip(online, offline)]
    std = (lambda v: statistics.stdev(v) if len(v) > 1 else 0.0)
    print(f"{'mean':>9}  {statistics.mean(online):8.4f}  {statistics.mean(offline):8.4f}  {statistics.mean(gaps):+8.2f}")
    print(f"{'std':>9}  {std(online):8.4f}  {std(offline):8.4f}  {std(gaps):8.2f}")
    verdict = "met" if statistics.mean(gaps) >= -1.0 else "NOT met"
    print(f"criterion one pass >= offline - 1 pp (means over {len(seeds)} seeds): {verdict}; "
          f"flags: {' '.join(a.flags) or '(none: pure online pass, paper parameters)'}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"flags": a.flags, "forest_seed": a.forest_seed, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
