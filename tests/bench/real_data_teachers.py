#!/usr/bin/env python3
"""Issue 14's real-data table: every camera teacher of the shared KITTI tracking 0000
sweeps under every evaluation protocol, each score beside its comparators.

    python3 tests/bench/real_data_teachers.py [--otl build/release/bin/otl] [--data ../shared/data/kitti]
                                              [--out build/release/real-data-teachers]

Runs `otl replay` once per (teacher, protocol), reads each run's metrics.json and prints
two markdown tables (docs/benchmarks.md, "Real-data teachers"): pseudo-label quality and
samples learned per teacher, then held-out macro-F1 (over the classes present) of the
camera-taught forest next to gt_balanced_teacher, perfect_camera and majority.
"""
import argparse
import json
import os
import subprocess
import sys

CLASSES = ["car", "pedestrian", "cyclist"]


def teachers(data):
    d = os.path.join(data, "detections/tracking/training")
    return [
        ("RRC (car, pedestrian)", ["--detector", "rrc"], None),
        ("YOLOX (car, pedestrian)", ["--detector", "yolox"], None),
        ("YOLOv8s COCO filtered (frames 100-129 only)", ["--detector", "yolov8s_coco_filtered", "--frames", "100:130"],
         "frames 100-129"),
        ("PointRCNN (LiDAR 3D; car, pedestrian, cyclist)", ["--detector", "pointrcnn"], None),
        ("RRC car + RRC pedestrian + PointRCNN cyclist",
         ["--detections", "car=" + os.path.join(d, "rrc_Car/0000.txt"),
          "--detections", "pedestrian=" + os.path.join(d, "rrc_Pedestrian/0000.txt"),
          "--detections", "cyclist=" + os.path.join(d, "pointrcnn_Cyclist/0000.txt")], None),
    ]


def protocols(data):
    return [
        ("last 20 % held out", []),
        ("learn 20-99, score 100-129", ["--eval-frames", "100:130"]),
        ("learn 100-129, score 20-99", ["--eval-frames", "20:100"]),
        ("learn 20-129, score object frames", ["--eval", os.path.join(data, "object/training")]),
    ]


def replay(otl, data, out, args):
    cmd = [otl, "replay", data, "--out", out, "--pictures", "0"] + args
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
    with open(os.path.join(out, "metrics.json")) as f:
        return json.load(f)


def f3(v):
    return "-" if v is None else "%.3f" % v


def quality_row(name, pl, learned):
    """Pseudo-labels per class (labelled / precision / recall, truth) and samples learned."""
    cells = []
    for i, cls in enumerate(CLASSES):
        truth = sum(pl["confusion"][i])  # rows: truth car / ped. / cyc. / none
        cells.append("%d / %s / %s (truth %d)" % (
            pl["labelled"][cls], f3(pl["precision"][cls]) if pl["labelled"][cls] else "-",
            f3(pl["recall"][cls]) if truth else "-", truth))
    return "| %s | %s | %s | %s | %d / %d / %d |" % (
        name, cells[0], cells[1], cells[2], learned["car"], learned["pedestrian"], learned["cyclist"])


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    p = argparse.ArgumentParser()
    p.add_argument("--otl", default=os.path.join(root, "build/release/bin/otl"))
    p.add_argument("--data", default=os.environ.get("OTL_DATA_DIR", os.path.join(os.path.dirname(root), "shared/data/kitti")))
    p.add_argument("--out", default=os.path.join(root, "build/release/real-data-teachers"))
    a = p.parse_args()
    quality, scores = [], []
    for t_name, t_args, restriction in teachers(a.data):
        for k, (p_name, p_args) in enumerate(protocols(a.data)):
            if restriction and k > 0 and k < 3:
                continue  # a time block outside the detector's frames teaches nothing
            out = os.path.join(a.out, "t%d_p%d" % (len(scores), k))
            m = replay(a.otl, a.data, out, t_args + p_args)
            c = m["comparators"]
            if k == 0 and not quality:
                pc = c["perfect_camera"]
                quality.append(quality_row("perfect camera (ground-truth 2D boxes; every run's perfect_camera)",
                                           pc["pseudo_labels"], pc["samples_learned_per_class"]))
            if k == 0:
                quality.append(quality_row(t_name, m["pseudo_labels"], m["samples_learned"]))
            held = m["held_out"]
            absent = ", ".join(held["classes_absent"]) or "none"
            pc = c["perfect_camera"]
            if restriction:
                p_name = p_name.replace("20-129", "100-129") + (" (frames 100-129)" if k == 0 else "")
            scores.append("| %s | %s | %d (%s) | %s | %s | %s | %s | %s |" % (
                t_name, p_name, held["clusters"],
                "car %d, ped. %d, cyc. %d; absent: %s" % (held["per_class"]["car"], held["per_class"]["pedestrian"],
                                                          held["per_class"]["cyclist"], absent),
                f3(c["learned"]["macro_f1"]), f3(c["gt_balanced_teacher"]["macro_f1"]),
                f3(pc["macro_f1"] if pc else None), f3(c["majority"]["macro_f1"]),
                f3(c["learned_over_gt_balanced_teacher"])))
    print("| teacher | car: labelled / precision / recall | pedestrian | cyclist | samples learned (car / ped. / cyc.) |")
    print("|---|---|---|---|---|")
    print("\n".join(quality))
    print()
    print("| teacher | protocol | held-out clusters | per class | learned | gt_balanced_teacher | perfect_camera | majority | learned / gt_balanced |")
    print("|---|---|---|---|---|---|---|---|---|")
    print("\n".join(scores))


if __name__ == "__main__":
    main()
