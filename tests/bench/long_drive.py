#!/usr/bin/env python3
"""Issue 15 item 7: the long drive and the drift benchmark, on drives `otl replay --synth`
generates in memory (docs/benchmarks.md "## long drive and drift (issue 15)").

  long   a steady-traffic drive of --frames frames (default 20 000): per --window frames the
         prequential macro-F1, samples learned, forest nodes, trees replaced, samples lost and
         peak RSS (metrics.json prequential_windows), and memory.required_bytes.
  drift  drive A (default domain) then drive B (other domain knobs) from A's checkpoint, beside a
         forest that learns B alone; tree replacement on and off side by side.
  speed  frames/s of the long-drive configuration over --frames frames (default 200).

Every run is `otl replay --synth ...`; the commands are printed before they run, and the
tables are printed from the runs' metrics.json.  Usage:
  tests/bench/long_drive.py long  [--frames 20000] [--out /tmp/otl-long] [--otl build/release/bin/otl]
  tests/bench/long_drive.py drift [--a-frames 1000] [--b-frames 800] [--window 100] [--out /tmp/otl-drift]
  tests/bench/long_drive.py report DIR   (the table of a finished or interrupted long run)
"""
import argparse
import json
import os
import subprocess
import sys
import time

# Steady traffic: every agent enters during the drive (late entry 1, over the whole drive), agents
# farther than 150 m from the ego wait or leave, and no plaza (it is at the drive's start only).
# Counts per 100 frames, scaled with the drive's length: about the density of `otl synth`'s
# default 300-frame drive.
PER_100_FRAMES = {"cars": 4, "pedestrians": 2.65, "cyclists": 1.35, "parked": 2}
STEADY = ["--late-entry", "1", "--entry-window", "1", "--retire-distance", "150", "--no-plaza"]
COMMON = ["--config", "ecu", "--pictures", "0", "--no-comparators", "--eval-split", "0", "--force"]
# Drive B's domain: objects 30 % smaller (A's forest then calls B's cyclists and some of its cars
# pedestrians), a sensor whose reflectance reads 0.6 x, and a class mix with twice the
# pedestrians and four times the cyclists per frame.
B_DOMAIN = ["--object-scale", "0.7", "--intensity-scale", "0.6"]
B_MIX_FACTORS = {"cars": 1.0, "pedestrians": 2.0, "cyclists": 4.0, "parked": 1.0}


def agents(frames, factors=None):
    parts = []
    for kind, per in PER_100_FRAMES.items():
        n = int(round(per * frames / 100.0 * (factors or {}).get(kind, 1.0)))
        parts.append("%s=%d" % (kind, n))
    return ["--agents", ",".join(parts)]


def start(otl, args, log):
    cmd = ["nice", "-n", "10", otl, "replay"] + args
    print("$ " + " ".join(cmd), flush=True)
    os.makedirs(os.path.dirname(os.path.abspath(log)), exist_ok=True)
    return subprocess.Popen(cmd, stderr=open(log, "w")), log, time.time()


def wait(*started):
    for proc, log, began in started:
        code = proc.wait()
        print("  exit %d after %.0f s (stderr: %s)" % (code, time.time() - began, log), flush=True)
        if code != 0:
            sys.exit(code)


def run(otl, args, log):
    wait(start(otl, args, log))


def metrics(out):
    with open(os.path.join(out, "metrics.json")) as f:
        return json.load(f)


def window_table(m, title):
    rows = m["prequential_windows"]
    print("\n" + title)
    print("| frames | clusters | prequential macro-F1 | accuracy | samples learned | nodes | trees replaced |"
          " splits refused | samples lost | peak RSS (MiB) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for w in rows:
        print("| %d-%d | %d | %.3f | %.3f | %d | %d | %d | %d | %d | %.1f |" % (
            w["first_frame"], w["end_frame"], w["clusters"], w["macro_f1"], w["accuracy"], w["samples_learned"],
            w["nodes"], w["trees_replaced"], w["splits_refused"], w["samples_lost"], w["peak_rss_kb"] / 1024.0))
    f = m["forest"]
    print("\nforest: trees_replaced %d, splits_refused %d, samples_lost %d, pipeline_samples_lost %d; "
          "memory.required_bytes %d; samples learned %s; peak RSS %.1f MiB" % (
              f["trees_replaced"], f["splits_refused"], f["samples_lost"], f["pipeline_samples_lost"],
              m["memory"]["required_bytes"], m["samples_learned"], m.get("peak_rss_kb", 0) / 1024.0))


def long_drive(a):
    frames = a.frames
    run(a.otl, ["--synth", str(a.seed), "--frames", str(frames)] + agents(frames) + STEADY + COMMON +
        ["--prequential-window", str(a.window), "--checkpoint-every", str(a.window * 5), "--out", a.out],
        a.out + ".log")
    window_table(metrics(a.out), "long drive, %d frames (seed %d)" % (frames, a.seed))


def speed(a):
    frames = a.frames
    start = time.time()
    cpu0 = os.times()
    run(a.otl, ["--synth", str(a.seed), "--frames", str(frames)] + agents(frames) + STEADY + COMMON +
        ["--prequential-window", str(frames), "--out", a.out], a.out + ".log")
    cpu1 = os.times()
    wall = time.time() - start
    cpu = (cpu1.children_user - cpu0.children_user) + (cpu1.children_system - cpu0.children_system)
    print("%d frames: %.1f s wall (%.2f frames/s), %.1f s CPU (%.1f ms a frame); load average %s" % (
        frames, wall, frames / wall, cpu, 1000.0 * cpu / frames, os.getloadavg()))


def drift(a):
    """Both arms at once, and B alone beside A then B: the runs are independent."""
    out = a.out
    drive_a = ["--synth", str(a.seed), "--frames", str(a.a_frames)] + agents(a.a_frames) + STEADY
    drive_b = (["--synth", str(a.seed + 1), "--frames", str(a.b_frames)] +
               agents(a.b_frames, B_MIX_FACTORS) + STEADY + B_DOMAIN)
    window = ["--prequential-window", str(a.window)]
    arms = (("replacement_on", []), ("replacement_off", ["--no-tree-replacement"]))
    wait(*[start(a.otl, drive_a + COMMON + window + flag + ["--out", os.path.join(out, arm, "A")],
                 os.path.join(out, arm, "A.log")) for arm, flag in arms])
    runs = []
    for arm, flag in arms:
        checkpoint = os.path.join(out, arm, "A", "checkpoint.otl")
        runs.append(start(a.otl, drive_b + COMMON + window + flag + ["--model-in", checkpoint, "--out",
                                                                     os.path.join(out, arm, "A_then_B")],
                          os.path.join(out, arm, "A_then_B.log")))
        runs.append(start(a.otl, drive_b + COMMON + window + flag + ["--out", os.path.join(out, arm, "B_alone")],
                          os.path.join(out, arm, "B_alone.log")))
    wait(*runs)
    for arm, _ in arms:
        ma, mab, mb = (metrics(os.path.join(out, arm, run)) for run in ("A", "A_then_B", "B_alone"))
        print("\n### %s" % arm)
        wa = ma["prequential_windows"][-1]
        print("A: %d samples, last window macro-F1 %.3f, trees replaced %d" % (
            wa["samples_learned"], wa["macro_f1"], wa["trees_replaced"]))
        print("| B frames | B samples (A then B) | A then B macro-F1 | B samples (B alone) | B alone macro-F1 |"
              " ratio | trees replaced in B (A then B / B alone) |")
        print("|---|---|---|---|---|---|---|")
        for wab, wb in zip(mab["prequential_windows"], mb["prequential_windows"]):
            ratio = wab["macro_f1"] / wb["macro_f1"] if wb["macro_f1"] > 0 else float("nan")
            print("| %d-%d | %d | %.3f | %d | %.3f | %.2f | %d / %d |" % (
                wab["first_frame"], wab["end_frame"], wab["samples_learned"] - wa["samples_learned"],
                wab["macro_f1"], wb["samples_learned"], wb["macro_f1"], ratio,
                wab["trees_replaced"] - wa["trees_replaced"], wb["trees_replaced"]))
        for name, m in (("A then B", mab), ("B alone", mb)):
            f = m["forest"]
            print("%s: forest.trees_replaced %d, splits_refused %d, samples_lost %d, pipeline_samples_lost %d, "
                  "memory.required_bytes %d, prequential macro-F1 over B %.3f" % (
                      name, f["trees_replaced"], f["splits_refused"], f["samples_lost"], f["pipeline_samples_lost"],
                      m["memory"]["required_bytes"], m["prequential"]["macro_f1"]))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mode", choices=["long", "drift", "speed", "report"])
    p.add_argument("dir", nargs="?")
    p.add_argument("--otl", default="build/release/bin/otl")
    p.add_argument("--frames", type=int)
    p.add_argument("--a-frames", type=int, default=1000)
    p.add_argument("--b-frames", type=int, default=800)
    p.add_argument("--window", type=int)
    p.add_argument("--seed", type=int, default=2021)
    p.add_argument("--out")
    a = p.parse_args()
    if a.mode == "report":
        window_table(metrics(a.dir), a.dir)
        return
    defaults = {"long": (20000, 1000, "/tmp/otl-long"), "speed": (200, 200, "/tmp/otl-speed"),
                "drift": (0, 100, "/tmp/otl-drift")}[a.mode]
    a.frames = a.frames or defaults[0]
    a.window = a.window or defaults[1]
    a.out = a.out or defaults[2]
    {"long": long_drive, "speed": speed, "drift": drift}[a.mode](a)


if __name__ == "__main__":
    main()
