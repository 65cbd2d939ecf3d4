// The otl commands and their flag tables (args.hpp): the help texts and every usage error
// are generated from these tables, so a flag documented here is a flag the command parses.

#include "command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "args.hpp"

namespace otl::cli {
namespace {

using K = ValueKind;

// ---- shared flag groups -------------------------------------------------------------------

/// The crop / cluster flags of `otl cluster`, shared by features and dataset (cluster_frame.hpp).
std::vector<FlagSpec> cluster_flags() {
  return {
      {"--method", K::choice, "", "grid", "clustering method",
       {{"grid", "the grid Euclidean clusterer (the ECU path)"}, {"kdtree", "the nanoflann KD-tree reference"}}},
      {"--tolerance", K::number, "M", "0.5",
       "neighbour distance on the x-y projection: i, j are neighbours iff dx*dx + dy*dy < tol*tol", {}, 0.001, 100},
      {"--rings", K::none, "", nullptr,
       "distance rings 15/30/45/60 m with tolerances 0.5/1.1/1.6/2.1/2.6 m and the 1.5 m centroid\nmerge (--tolerance is then unused)"},
      {"--min-points", K::integer, "N", "10", "smallest cluster kept, points", {}, 1, 2147483647},
      {"--max-points", K::integer, "N", "25000", "largest cluster kept, points", {}, 1, 2147483647},
      {"--z-min", K::number, "M", "-1.5", "the crop drops points with z below this", {}, -1000, 1000},
      {"--max-range", K::number, "M", "50", "the crop drops points with x*x + y*y > max-range^2", {}, 0.001, 1e6},
      {"--no-crop", K::none, "", nullptr, "no crop (non-finite points are still never clustered)"},
      {"--preprocess", K::choice, "", "none", "what runs before the clusterer",
       {{"none", "the crop above"},
        {"paper", "the full chain instead of the crop: range 2..100 m, 0.1 m voxel grid, z in [-2, 0] m,\n"
                  "seeded RANSAC ground removal (docs/design/cluster.md)"}}},
      {"--volumetric", K::none, "", nullptr,
       "keep clusters with box length, width in [0.1, 5] m and height in [0.3, 5] m"},
      {"--strict", K::none, "", nullptr,
       "suspicious input (an empty frame, NaN/Inf points) exits 1 instead of a warning"},
  };
}

std::vector<FlagSpec> joined(std::vector<FlagSpec> a, const std::vector<FlagSpec>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// The forest flags of orf-curve and orf-train (ForestConfig's defaults).
std::vector<FlagSpec> forest_flags() {
  constexpr double kMax32 = 4294967295.0;
  return {
      {"--trees", K::integer, "T", "100", "trees in the forest", {}, 1, 1024},
      {"--depth", K::integer, "D", "50", "maximum tree depth", {}, 1, 255},
      {"--tests", K::integer, "N", "30", "random tests per leaf", {}, 1, 65535},
      {"--projection", K::integer, "P", "2", "features per random projection", {}, 1, 255},
      {"--counter", K::integer, "N", "50", "samples a leaf sees before it may split (counter threshold)", {}, 1, kMax32},
      {"--epochs", K::integer, "E", nullptr,
       "orf-train: E shuffled batch epochs instead of the one online pass (unset: online)", {}, 1, 100000},
      {"--memory-bytes", K::integer, "B", "33554432", "arena bytes the forest may take", {}, 1, 1e15},
      {"--nodes", K::integer, "N", nullptr, "instead of --memory-bytes: room for N nodes per tree on average", {}, 1,
       65535},
      {"--seed", K::integer, "S", "2021", "the forest's random seed", {}, 0, 1.8446744073709552e19},
      {"--score", K::choice, "", "gain", "split score",
       {{"gain", "information gain (Saffari 2009)"}, {"reference", "the released research code's score"}}},
      {"--scaling", K::choice, "", "per-feature", "feature scaling after the warm-up",
       {{"per-feature", nullptr}, {"common", "one scale for every feature"}}},
      {"--classes", K::integer, "K", "3", "classes (labels 0..K-1)", {}, 2, 255},
      {"--features", K::integer, "F", "61", "features per sample", {}, 1, 255},
      {"--min-gain", K::number, "G", "0", "smallest score a split must reach", {}, 0, 1e6},
      {"--warmup", K::integer, "N", "50", "samples that fix the feature scaling", {}, 0, kMax32},
      {"--replace-interval", K::integer, "N", "1000", "samples between tree replacement checks; 0: never", {}, 0, kMax32},
      {"--replace-oob-error", K::number, "E", "0.5", "a tree with a worse out-of-bag error is regrown", {}, 0, 1},
      {"--replay", K::integer, "M", "0", "replay buffer of the last M samples (0: off)", {}, 0, kMax32},
      {"--replay-updates", K::integer, "R", "0", "of the buffer, R learned again after each new sample", {}, 0, kMax32},
  };
}

// ---- the commands -------------------------------------------------------------------------

CommandSpec make_info() {
  return {"info", "PATH [--strict]",
          "PATH is a KITTI tracking training dir (.../tracking/training), an object training dir\n"
          "(.../object/training), a raw date or drive dir (.../raw/2011_09_26[/<drive>]), or a dataset root\n"
          "holding tracking/, object/, raw/ and detections/tracking/training/.",
          1, 1,
          "Prints, per group: frames, points per frame (min/median/max), non-finite points, labels per class,\n"
          "LiDAR points inside the labelled boxes, detections per class per detector file, and a calibration\n"
          "summary.  A malformed file is reported as file:line: what, exit 1.  Suspicious input is a warning\n"
          "on stderr (labels or detections of frames without a cloud, empty frames, label boxes of size <= 0\n"
          "or > 30 m, detection boxes with x1 > x2, y1 > y2 or beyond 1e5 px, a degenerate calibration, time\n"
          "going back, oxts lines missing or out of order).",
          {{"--strict", K::none, "", nullptr, "suspicious input exits 1 instead of a warning"}},
          {},
          {"otl info ../shared/data/kitti", "otl info ../shared/data/kitti/tracking/training --strict"}};
}

CommandSpec make_write_sample() {
  return {"write-sample", "DIR",
          "DIR: the directory to write (created).", 1, 1,
          "Writes a synthetic tracking-format directory: velodyne/0000/000000..000002.bin (a ground plane and\n"
          "one box-shaped car, fixed seed), calib/0000.txt, label_02/0000.txt and oxts/0000.txt, so\n"
          "`otl info DIR` has something to read without the KITTI data.",
          {},
          {},
          {"otl write-sample /tmp/sample", "otl info /tmp/sample"}};
}

CommandSpec make_orf_synth() {
  return {"orf-synth", "TRAIN.libsvm TEST.libsvm [flags]",
          "TRAIN.libsvm, TEST.libsvm: the two files to write (atomically).", 2, 2,
          "Classes car/pedestrian/cyclist at 60/25/15 %, feature blocks laid out like the 61-D descriptor (a\n"
          "point count, metres, a covariance block up to 10^3, fractions); overlapping, imbalanced classes.",
          {{"--train-samples", K::integer, "N", "1000", "rows of TRAIN.libsvm", {}, 0, 10000000},
           {"--test-samples", K::integer, "N", "2000", "rows of TEST.libsvm", {}, 0, 10000000},
           {"--seed", K::integer, "S", "2021", "generator seed (the test set uses S + 1000003)", {}, 0, 1.8446744073709552e19},
           {"--features", K::integer, "F", "61", "features per row", {}, 2, 255}},
          {},
          {"otl orf-synth /tmp/train.libsvm /tmp/test.libsvm",
           "otl orf-synth /tmp/train.libsvm /tmp/test.libsvm --train-samples 5000 --seed 7"}};
}

CommandSpec make_orf_curve() {
  return {"orf-curve", "TRAIN.libsvm TEST.libsvm [flags]",
          "TRAIN.libsvm: the stream, learned in file order; TEST.libsvm: the evaluation set.", 2, 2,
          "After every step evaluates on the test set (accuracy, macro-F1, confusion); repeats with seeds\n"
          "seed..seed+seeds-1 and prints mean +- std (sample std).  Default: the pure online pass;\n"
          "--per-step-epochs E trains E epochs over each newly arrived step (the research code's per-batch\n"
          "style), or with --epochs-over all over every sample so far.  A bad line: file:line, exit 1.",
          joined({{"--step", K::integer, "N", "100", "samples per step", {}, 1, 1e9},
                  {"--steps", K::integer, "N", "10", "steps (evaluations)", {}, 1, 1e9},
                  {"--seeds", K::integer, "N", "10", "runs with seeds seed .. seed+N-1", {}, 1, 100000},
                  {"--per-step-epochs", K::integer, "E", "0", "epochs over each new step (0: the online pass)", {}, 0,
                   100000},
                  {"--epochs-over", K::choice, "", "step", "what --per-step-epochs trains on",
                   {{"step", "the newly arrived step"}, {"all", "every sample so far"}}},
                  {"--json", K::text, "OUT.json", nullptr, "also write the curve as JSON"}},
                 forest_flags()),
          {{"--train", nullptr}, {"--test", nullptr}},
          {"otl orf-curve /tmp/train.libsvm /tmp/test.libsvm --step 100 --steps 10 --seeds 10",
           "otl orf-curve /tmp/train.libsvm /tmp/test.libsvm --per-step-epochs 20 --json curve.json"}};
}

CommandSpec make_orf_train() {
  return {"orf-train", "TRAIN.libsvm --out MODEL [flags]",
          "TRAIN.libsvm: the training samples (LIBSVM rows \"class 1:v ... F:v\").", 1, 1,
          "Default one online pass in file order; --epochs E trains E shuffled epochs (batch).  --resume\n"
          "continues from a checkpoint (its parameters win).  Files are written atomically.",
          joined({{"--out", K::text, "MODEL", nullptr, "the compact model to write (required)"},
                  {"--checkpoint-out", K::text, "FILE", nullptr, "also write a checkpoint (learning can continue)"},
                  {"--resume", K::text, "FILE", nullptr, "continue from this checkpoint"}},
                 forest_flags()),
          {},
          {"otl orf-train /tmp/train.libsvm --out /tmp/model.otlm",
           "otl orf-train /tmp/train.libsvm --out /tmp/model.otlm --checkpoint-out /tmp/ckpt.otlc --trees 50",
           "otl orf-train /tmp/more.libsvm --resume /tmp/ckpt.otlc --out /tmp/model2.otlm"}};
}

CommandSpec make_orf_predict() {
  return {"orf-predict", "TEST.libsvm --model MODEL [--predictions FILE]",
          "TEST.libsvm: the samples to classify (their labels are the ground truth).", 1, 1,
          "Prints accuracy, macro-F1 and the confusion matrix.",
          {{"--model", K::text, "MODEL", nullptr, "the compact model (otl orf-train --out, otl replay's model.otl); required"},
           {"--predictions", K::text, "FILE", nullptr, "write one \"class confidence\" line per sample"}},
          {},
          {"otl orf-predict /tmp/test.libsvm --model /tmp/model.otlm",
           "otl orf-predict /tmp/test.libsvm --model otl-replay/model.otl --predictions /tmp/pred.txt"}};
}

CommandSpec make_model() {
  return {"model", "info FILE | verify FILE | merge A.ckpt B.ckpt ... --out MERGED.ckpt [flags]",
          "info FILE: header, trees, nodes, depth histogram, bytes.  verify FILE: CRC and full structure\n"
          "check; exit 1 on any defect.  merge A.ckpt B.ckpt ...: the fleet merge (up to 64 checkpoints).",
          2, 65,
          "merge: every tree of every input is a candidate, ranked by its out-of-bag error e = (m + 1) / (n + 2),\n"
          "divided by the mean e of its own forest's trees (--ranking relative) or as it is (absolute), with\n"
          "trees younger than --min-age samples after all older ones (ties: lower e, older, then input order,\n"
          "tree order); the best T that fit the merged forest's pools are kept in input order, fresh roots\n"
          "fill up.  The first checkpoint is the base: its parameters (with --trees and --memory-bytes),\n"
          "generator and counters carry over.  Inputs must share classes, features, parameters (the seed may\n"
          "differ) and the warm-up feature scaling, i.e. start from one base checkpoint (otl replay --model-in\n"
          "BASE).  Every input is fully validated; a refused one: FILE: what, exit 1.  The output is read\n"
          "back, then written atomically (with --model-out, both or neither).  Same inputs in the same order\n"
          "give the same bytes.  docs/design/orf.md \"Fleet merge\".",
          {{"--out", K::text, "MERGED.ckpt", nullptr, "merge: the merged checkpoint (required)"},
           {"--model-out", K::text, "MERGED.otl", nullptr, "merge: also the merged compact model"},
           {"--trees", K::integer, "T", nullptr, "merge: trees of the merged forest (default: the base's)", {}, 1, 1024},
           {"--memory-bytes", K::integer, "B", nullptr, "merge: its arena budget (default: the base's)", {}, 1, 1e15},
           {"--min-age", K::integer, "N", "500", "merge: trees younger than N samples rank after the others", {}, 0,
            1.8446744073709552e19},
           {"--ranking", K::choice, "", "relative", "merge: how out-of-bag errors are compared",
            {{"relative", "divided by the mean error of the tree's own forest (each vehicle its own stream)"},
             {"absolute", "as they are"}}}},
          {},
          {"otl model info otl-replay/model.otl", "otl model verify otl-replay/checkpoint.otl",
           "otl model merge car1/checkpoint.otl car2/checkpoint.otl car3/checkpoint.otl --out fleet.ckpt",
           "otl model merge a.ckpt b.ckpt --out m.ckpt --model-out m.otl --memory-bytes 8388608"}};
}

CommandSpec make_track() {
  return {"track", "DIR [flags]",
          "DIR: a KITTI root, a tracking training dir (.../tracking/training) or one written by otl synth.", 1, 1,
          "Runs otl::track (default config) over the sequence and prints, per class with ground truth, the\n"
          "KITTI-style 3D MOT evaluation (CLEAR MOT with the devkit's rules: Hungarian matching by 3D IoU >=\n"
          "each --eval-iou and by bird's-eye centre distance <= --eval-distance m, DontCare areas, Van /\n"
          "Person_sitting as neighbour classes, truncation > 0, occlusion > 2 and outputs <= 25 px high\n"
          "ignored; MOTA, MOTP, IDS, FRAG, MT/PT/ML; sAMOTA, AMOTA, AMOTP over 40 recall steps and the best\n"
          "MOTA over those score thresholds) and the legacy centre-distance counts.  --tracker ab3dmot runs\n"
          "the baseline instead: the AB3DMOT algorithm (Weng et al. 2020, 3D Kalman filter + Hungarian on\n"
          "GIoU-3D >= -0.2, min_hits 3, max_age 2, one tracker per class) re-implemented, with the same ego\n"
          "frame, output format and evaluation.  Suspicious input (frames or labels that match nothing, oxts\n"
          "lines missing or out of order, degenerate calibration, absurd boxes, empty frames) is printed as\n"
          "warnings.  docs/design/track.md gives every rule.",
          {{"--sequence", K::text, "NNNN", "0000", "the tracking sequence; a wrong one: the error lists those present"},
           {"--measurements", K::choice, "", "gt-centres", "what the tracker is fed",
            {{"gt-centres", "the label_02 box centres in the velodyne frame"},
             {"detections", "the 3D boxes of --detections files (PointRCNN)"}}},
           {"--detections", K::text, "FILE", nullptr, "a PointRCNN detection file (one per class)", {}, 0, 0, false, true},
           {"--format", K::choice, "", "pointrcnn", "the --detections format", {{"pointrcnn", nullptr}}},
           {"--min-score", K::text, "CLASS=S", nullptr,
            "drop detections of CLASS (car, pedestrian, cyclist) scored below S\n(default for PointRCNN 0.5 each; gt-centres and ab3dmot: none)",
            {}, 0, 0, false, true},
           {"--ego", K::choice, "", "auto", "the tracking frame",
            {{"auto", "a world frame from the oxts poses when the sequence has them"},
             {"oxts", "the world frame; the oxts poses are required"},
             {"none", "the sensor frame"}}},
           {"--out", K::text, "FILE", nullptr,
            "write the KITTI tracking results file (frame id type -1 -1 alpha x1 y1 x2 y2 h w l x y z ry score)"},
           {"--evaluate", K::text, "FILE", nullptr, "score this results file instead of tracking"},
           {"--eval-classes", K::text, "LIST", "car,pedestrian,cyclist", "classes evaluated (comma-separated)"},
           {"--eval-iou", K::text, "LIST", "0.25,0.7", "3D IoU thresholds, each in (0, 1] (comma-separated)"},
           {"--eval-distance", K::number, "M", "2", "bird's-eye centre distance threshold", {}, 0.001, 1000},
           {"--eval-dontcare", K::choice, "", "on", "DontCare areas in the evaluation", {{"on", nullptr}, {"off", nullptr}}},
           {"--no-sweep", K::none, "", nullptr, "skip the sAMOTA sweep over score thresholds"},
           {"--eval-list-fp", K::none, "", nullptr, "list the false positives (frame:id) at the best MOTA"},
           {"--tracker", K::choice, "", "otl", "which tracker",
            {{"otl", "otl::track, IMM-UKF-PDA"}, {"ab3dmot", "the AB3DMOT baseline re-implemented"}}},
           {"--strict", K::none, "", nullptr, "suspicious input exits 1 instead of a warning"}},
          {{"--kitti-tracking", nullptr}},
          {"otl track ../shared/data/kitti/tracking/training --out /tmp/results.txt",
           "otl track ../shared/data/kitti/tracking/training --tracker ab3dmot --eval-iou 0.25",
           "otl track ../shared/data/kitti/tracking/training --evaluate /tmp/results.txt --eval-list-fp"}};
}

/// The flags of an `otl synth` drive (otl::synth::apply_drive_option), shared with replay --synth.
/// with_detector: --detector paper|perfect|none (otl synth; replay has its own --detector).
std::vector<FlagSpec> drive_flags(bool with_detector) {
  std::vector<FlagSpec> flags = {
      {"--agents", K::text, "LIST", "cars=12,pedestrians=8,cyclists=4,parked=6",
       "class mix (any subset, any order)"},
      {"--ego-speed", K::number, "MPS", "6", "ego speed, 0 for a parked sensor", {}, 0, 40},
      {"--range-noise", K::number, "M", "0.02", "LiDAR range noise sigma", {}, 0, 1},
      {"--dropout", K::number, "P", "0.03", "random return dropout", {}, 0, 1},
      {"--azimuth-step", K::number, "DEG", "0.17", "horizontal resolution", {}, 0.01, 10},
      {"--intensity-scale", K::number, "K", "1", "reflectance gain of the sensor", {}, 0.1, 5},
      {"--object-scale", K::number, "K", "1", "every agent's length, width, height x K", {}, 0.5, 2},
      {"--object-height-scale", K::number, "K", "1", "agents' height x K on top", {}, 0.5, 2},
      {"--van-fraction", K::number, "P", "0.2", "share of cars built as vans", {}, 0, 1},
      {"--late-entry", K::number, "P", "0.35", "share of agents entering after frame 0", {}, 0, 1},
      {"--entry-window", K::number, "P", "0.7", "late entries enter within the first P of the drive", {}, 0.01, 1},
      {"--retire-distance", K::number, "M", "0", "agents farther than M from the ego wait or leave; 0 off", {}, 0, 10000},
      {"--no-gait", K::none, "", nullptr, "pedestrians without leg motion"},
      {"--no-plaza", K::none, "", nullptr, "no open square (no circling agents)"},
  };
  for (FlagSpec& f : flags) f.section = with_detector ? "drive flags" : "drive flags (with --synth only; otl synth --help)";
  if (with_detector) {
    flags.insert(flags.begin() + 1, FlagSpec{"--detector", K::choice, "", "paper", "the simulated camera",
                                             {{"paper", "the paper's detector model: misses, false alarms, box noise"},
                                              {"perfect", "every visible object, exact boxes"},
                                              {"none", "no detections"}}});
    flags[1].section = flags[0].section;
  }
  return flags;
}

CommandSpec make_synth() {
  return {"synth", "--out DIR [flags]",
          "No input: the drive is generated.", 0, 0,
          "Writes a synthetic drive in the KITTI tracking layout under DIR (velodyne, label_02, calib, oxts,\n"
          "detections/yolo_coco), with ground truth and simulated detections; docs/synth.md.",
          joined({{"--out", K::text, "DIR", nullptr, "output directory (created; required)"},
                  {"--sequence", K::text, "NNNN", "0000", "sequence name, four digits"},
                  {"--frames", K::integer, "N", "300", "number of sweeps at 10 Hz", {}, 1, 1000000},
                  {"--seed", K::integer, "S", "1", "random seed, unsigned 64-bit", {}, 0, 1.8446744073709552e19}},
                 drive_flags(true)),
          {},
          {"otl synth --out /tmp/drive --frames 300 --seed 2021",
           "otl synth --out /tmp/parked --ego-speed 0 --agents cars=4,pedestrians=10 --quiet",
           "otl synth --out /tmp/big --object-scale 1.3 --intensity-scale 0.5"}};
}

CommandSpec make_replay() {
  return {"replay", "DIR [flags]   |   otl replay --synth SEED --frames N [flags]   |   otl replay --resume OUTDIR",
          "DIR is a KITTI root, a tracking training dir or a raw drive (real, or written by otl synth).\n"
          "--synth SEED --frames N: no DIR; the drive otl synth --seed SEED --frames N would write, generated in\n"
          "memory frame by frame as it is replayed (every otl synth drive flag below applies; --detector is then\n"
          "the simulated camera: paper|perfect|none; docs/synth.md).",
          0, 1,
          "Each frame goes through otl::pipeline as on the ECU; the forest learns from the camera's pseudo-labels.\n"
          "Detections: without --detections the files next to the sequence are discovered\n"
          "(detections/tracking/training/<detector>/<seq>.txt; folders <family>_<Class> such as rrc_Car +\n"
          "rrc_Pedestrian form one family) in this order: rrc, then yolox, yolov8s_coco_filtered, another YOLO,\n"
          "kitti_2d (pointrcnn only when named with --detector).  The files used are printed.\n"
          "Held out (never learned from): --eval DIR, --eval-frames A:B, else the last --eval-split of the frames.\n"
          "Scores on the held-out ground-truth clusters, macro-F1 over the classes present: learned (the\n"
          "camera-taught forest), gt_balanced_teacher (ground truth through the same selection, balance and\n"
          "forest), perfect_camera (the pipeline with the ground-truth 2D boxes as detections), majority.\n"
          "OUTDIR gets model.otl, checkpoint.otl, samples.libsvm, tracks.txt, metrics.json, pictures, exports\n"
          "and index.html (docs/replay.md).  An OUTDIR that is not empty is refused unless --force.\n"
          "Ctrl-C stops after the current frame and saves (exit 130); --resume OUTDIR continues a stopped run\n"
          "with its saved flags (otl replay DIR --resume OUTDIR works too); on a finished run it says so and\n"
          "changes nothing.  metrics.json \"prequential_windows\": per --prequential-window frames, the\n"
          "prequential scores, samples learned, forest nodes, trees replaced and the peak RSS so far.",
          joined({{"--sequence", K::text, "NNNN", "0000", "the tracking sequence; a wrong one: the error lists those present"},
                  {"--layout", K::choice, "", "auto", "what DIR holds",
                   {{"auto", "a tracking sequence --sequence, else a raw drive"},
                    {"tracking", nullptr}, {"raw", nullptr}, {"object", "object frames (no tracking)"}}},
                  {"--detections", K::text, "[CLASS=]FILE", nullptr,
                   "a detection file; CLASS car, pedestrian or cyclist when the file holds one class; the format\n"
                   "is guessed per file (2d frame,x1,y1,x2,y2,score / yolov8 / pointrcnn / kitti)",
                   {}, 0, 0, false, true},
                  {"--format", K::choice, "", nullptr, "force the --detections format (default: guessed per file)",
                   {{"yolo", nullptr}, {"yolov8", nullptr}, {"pointrcnn", nullptr}, {"kitti", nullptr}, {"2d", nullptr}}},
                  {"--labels", K::choice, "", "auto", "ground-truth labels",
                   {{"auto", "read when present (scores need them)"}, {"none", "ignored, as on a vehicle"}}},
                  {"--wiring", K::choice, "", "full", "which stages teach the forest",
                   {{"full", "segmentor, annotator, tracker, discriminator (the paper)"},
                    {"no-tracker", "each frame's camera matches label its clusters directly"},
                    {"volumetric-only", "no camera: only the volumetric filter's clusters"}}},
                  {"--config", K::choice, "", "paper", "pipeline preset",
                   {{"paper", "PipelineConfig::paper()"},
                    {"ecu", "PipelineConfig::ecu(): the pipeline in <= 16 MiB (docs/benchmarks.md)"}}},
                  {"--model-in", K::text, "CHECKPOINT", nullptr,
                   "continue learning from a checkpoint (another run's checkpoint.otl)"},
                  {"--checkpoint-every", K::integer, "N", "0", "frames between checkpoints (0: at the end only)", {}, 0,
                   100000000},
                  {"--out", K::text, "OUTDIR", "otl-replay", "the run's directory"},
                  {"--force", K::none, "", nullptr, "replace a previous run in OUTDIR (once the new one has finished)"},
                  {"--resume", K::text, "OUTDIR", nullptr, "continue the stopped run in OUTDIR"},
                  {"--seed", K::integer, "S", "2021", "forest, class balance and RANSAC seeds derive from it", {}, 0,
                   2147483647},
                  {"--frames", K::range, "", nullptr,
                   "replay frames A <= n < B only (default: all); with --synth: N, the drive's length,\n"
                   "or A:B, frames A <= n < B of a B-frame drive (a wrong range: the error gives those present)",
                   {}, 0, 0, false, false, true},
                  {"--eval", K::text, "DIR", nullptr, "held out: another drive or a KITTI object directory"},
                  {"--eval-frames", K::range, "", nullptr, "held out: frames A <= n < B of this drive (a time block)"},
                  {"--eval-split", K::number, "F", "0.2", "held out: the last fraction F of the frames", {}, 0, 1, true},
                  {"--ablation", K::none, "", nullptr, "also run the other two wirings, side by side"},
                  {"--no-comparators", K::none, "", nullptr, "skip the perfect_camera comparator (a second replay)"},
                  {"--pictures", K::integer, "N", "6", "bird's-eye views of evenly spaced frames", {}, 0, 1000},
                  {"--strict", K::none, "", nullptr, "a run that used no detection or learned nothing exits 1"},
                  {"--no-tree-replacement", K::none, "", nullptr, "trees are never discarded and regrown"},
                  {"--prequential-window", K::integer, "N", "1000", "frames per prequential window", {}, 1, 100000000},
                  {"--synth", K::text, "SEED", nullptr, "replay a generated drive (see above); needs --frames"},
                  {"--crash-after-frames", K::integer, "N", nullptr,
                   "testing aid: exit 137 after N frames without saving, as a SIGKILL would", {}, 1, 100000000}},
                 joined({{"--detector", K::text, "NAME", nullptr,
                          "the detector family to use (rrc, yolox, pointrcnn, ...; default: discovered, see above);\n"
                          "with --synth the simulated camera: paper (default), perfect or none"}},
                        drive_flags(false))),
          {},
          {"otl replay ../shared/data/kitti --eval-frames 100:130",
           "otl replay ../shared/data/kitti --detections car=D/rrc_Car/0000.txt --detections cyclist=D/pointrcnn_Cyclist/0000.txt",
           "otl replay --synth 2021 --frames 300 --out /tmp/run --config ecu",
           "otl replay --resume /tmp/run"}};
}

CommandSpec make_cluster() {
  return {"cluster", "FRAME.bin [flags]",
          "FRAME.bin: one KITTI velodyne frame (float32 x y z reflectance).", 1, 1,
          "Clusters the frame on the x-y projection: points i, j are neighbours iff dx*dx + dy*dy < tol*tol\n"
          "(float); clusters are the connected components with min..max points.  The default crop drops\n"
          "non-finite points, z < z-min and x*x + y*y > max-range^2.  Prints the cluster count, a size\n"
          "histogram and the median preprocessing and clustering times; the last line is RESULT clusters=N\n"
          "points_in=N cluster_ms=X, where points_in counts the points handed to the clusterer and cluster_ms\n"
          "includes the volumetric filter if asked.  Other tools rely on this contract (docs/design/cluster.md).",
          joined(cluster_flags(),
                 {{"--labels-out", K::text, "FILE", nullptr,
                   "one little-endian int32 per point of FRAME.bin, in file order: -1 for a point removed by\n"
                   "crop or preprocessing or in no kept cluster, else the rank of its cluster when the kept\n"
                   "clusters are ordered by smallest input index"},
                  {"--repeat", K::integer, "N", "1", "run N times; timings are medians", {}, 1, 100000}}),
          {},
          {"otl cluster ../shared/data/kitti/tracking/training/velodyne/0000/000100.bin",
           "otl cluster FRAME.bin --preprocess paper --volumetric --labels-out labels.bin",
           "otl cluster FRAME.bin --method kdtree --repeat 20"}};
}

CommandSpec make_features() {
  return {"features", "FRAME.bin [flags]",
          "FRAME.bin: one KITTI velodyne frame.", 1, 1,
          "Clusters the frame exactly as otl cluster does, then computes the 61-float descriptor\n"
          "(otl::features, docs/design/features.md) of every kept cluster on the points handed to the\n"
          "clusterer, sensor at the origin.  One row per kept cluster, row r = rank r of otl cluster\n"
          "--labels-out.  A cluster the descriptor refuses (fewer than 5 points) gets a row of zeros and a\n"
          "warning.  Files are written atomically.  The last line is RESULT clusters=N described=N.",
          joined(cluster_flags(),
                 {{"--convention", K::choice, "", "paper", "descriptor convention",
                   {{"paper", nullptr}, {"reference", "the released research code's f3, f4, f6"}}},
                  {"--csv", K::text, "FILE", nullptr, "write header rank,f1,...,f61 then one line per cluster"},
                  {"--libsvm", K::text, "FILE", nullptr, "write one line per cluster: -1 1:v1 ... 61:v61 (label unknown)"}}),
          {},
          {"otl features FRAME.bin --csv rows.csv", "otl features FRAME.bin --convention reference --libsvm rows.libsvm"}};
}

CommandSpec make_dataset() {
  return {"dataset", "DIR --out FILE.libsvm [flags]",
          "DIR: a KITTI root, a tracking training dir, a drive written by otl synth (tracking layout), or a KITTI\n"
          "object training dir (--layout object, or found by its label_2 folder).", 1, 1,
          "For every frame (with --frames A:B, those numbered A <= n < B): clusters it as otl cluster does,\n"
          "describes every kept cluster (otl features), matches the clusters to the frame's ground-truth boxes\n"
          "(a cluster holding >= 50 % of a box's points takes its class: Car/Van 0, Pedestrian/Person_sitting 1,\n"
          "Cyclist 2) and writes one LIBSVM row \"class 1:v1 ... 61:v61\" per matched cluster, in frame order\n"
          "then cluster rank order.  Unmatched clusters, clusters on Truck/Tram/Misc boxes and clusters the\n"
          "descriptor refuses are skipped and counted.  The file is written atomically.  The last line is\n"
          "RESULT frames=N rows=N car=N pedestrian=N cyclist=N.  Suspicious input (labels of frames without a\n"
          "cloud, empty frames, boxes of size <= 0 or > 30 m, a degenerate calibration, time going back, oxts\n"
          "lines missing) is a warning; --strict: exit 1.",
          joined({{"--out", K::text, "FILE.libsvm", nullptr, "the file to write (required)"},
                  {"--layout", K::choice, "", "auto", "what DIR holds",
                   {{"auto", "object when DIR has label_2/, else tracking"}, {"tracking", nullptr}, {"object", nullptr}}},
                  {"--sequence", K::text, "NNNN", "0000", "tracking: the sequence; a wrong one: the error lists those present"},
                  {"--frames", K::range, "", nullptr,
                   "only frames A <= n < B (default: all; a wrong range: the error gives those present)"},
                  {"--convention", K::choice, "", "paper", "descriptor convention",
                   {{"paper", nullptr}, {"reference", "the released research code's f3, f4, f6"}}}},
                 cluster_flags()),
          {{"--tracking", nullptr, "--layout", "tracking"},
           {"--synth", nullptr, "--layout", "tracking"},
           {"--object", nullptr, "--layout", "object"}},
          {"otl dataset ../shared/data/kitti/tracking/training --frames 100:120 --out /tmp/train.libsvm",
           "otl dataset ../shared/data/kitti/object/training --frames 0:3 --out /tmp/obj.libsvm",
           "otl dataset /tmp/drive --out /tmp/drive.libsvm --convention reference"}};
}

CommandSpec make_view() {
  return {"view", "FRAME.bin [--out FRAME.png] [flags]",
          "FRAME.bin: one KITTI velodyne frame (float32 x y z reflectance).", 1, 1,
          "Draws FRAME.bin from above as otl replay's report does (docs/report.md): x forward up, 0.1 m/px,\n"
          "60 m ahead, 20 m behind, 40 m each side; range rings every 10 m, labelled; a metre scale bar; a\n"
          "legend.  Boxes are coloured by class (car blue, pedestrian red, cyclist green, other yellow).\n"
          "Bad input: file: what is wrong, exit 1.",
          {{"--out", K::text, "FILE.png", nullptr, "the picture (default: FRAME.png in the current directory)"},
           {"--calib", K::text, "FILE", nullptr,
            "KITTI calibration (object calib/NNNNNN.txt or tracking calib/SSSS.txt): boxes are converted\n"
            "from the camera frame; draws the camera's field of view"},
           {"--labels", K::text, "FILE", nullptr,
            "ground truth, drawn dashed: KITTI object label_2 (15 columns) or tracking label_02 (17 columns;\n"
            "the lines of frame N); needs --calib"},
           {"--predictions", K::text, "FILE", nullptr,
            "predictions, drawn solid: KITTI object results (16 columns, e.g. otl replay's\n"
            "export/kitti_object/data/NNNNNN.txt) or tracking results (18, e.g. tracks.txt); needs --calib"},
           {"--frame", K::integer, "N", nullptr, "the frame of a tracking file (default: the number FRAME.bin is named by)",
            {}, 0, 999999},
           {"--shade", K::choice, "", "intensity", "point grey",
            {{"intensity", "from reflectance"}, {"height", "from height (-2..1 m)"}}}},
          {},
          {"otl view ../shared/data/kitti/tracking/training/velodyne/0000/000042.bin --out frame42.png",
           "otl view ../shared/data/kitti/tracking/training/velodyne/0000/000042.bin --calib "
           "../shared/data/kitti/tracking/training/calib/0000.txt --labels "
           "../shared/data/kitti/tracking/training/label_02/0000.txt --out frame42.png"}};
}

}  // namespace

const CommandSpec& spec_of(const char* name) {
  for (const Command& c : commands()) {
    if (std::string(c.name) == name) return c.spec();
  }
  static const CommandSpec none{"?", "", "", 0, 0, "", {}};
  return none;
}

const std::vector<Command>& commands() {
  // make_X() runs once: each spec is a function-local static.
#define OTL_SPEC(fn)                     \
  [] () -> const CommandSpec& {          \
    static const CommandSpec spec = fn(); \
    return spec;                         \
  }
  static const std::vector<Command> table = {
      {"info", "summarise a KITTI tracking, object or raw directory", OTL_SPEC(make_info), run_info, false},
      {"write-sample", "write a tiny synthetic KITTI tracking directory (demo fallback)", OTL_SPEC(make_write_sample),
       run_write_sample, true},
      {"orf-synth", "write a synthetic 3-class LIBSVM train/test pair (overlap, imbalance, mixed scales)",
       OTL_SPEC(make_orf_synth), run_orf_synth, false},
      {"orf-curve", "learning curve of the Online Random Forest (paper Fig. 3)", OTL_SPEC(make_orf_curve), run_orf_curve,
       false},
      {"orf-train", "train a forest on a LIBSVM file; write the compact model (and a checkpoint)",
       OTL_SPEC(make_orf_train), run_orf_train, false},
      {"orf-predict", "evaluate a compact model on a LIBSVM file", OTL_SPEC(make_orf_predict), run_orf_predict, false},
      {"model", "inspect, verify or merge compact models and checkpoints", OTL_SPEC(make_model), run_model, false},
      {"track", "IMM-UKF-PDA tracking of a KITTI sequence; KITTI results file, KITTI 3D MOT evaluation",
       OTL_SPEC(make_track), run_track, false},
      {"replay", "replay a KITTI drive through the pipeline: learn on-line from the camera, evaluate, report",
       OTL_SPEC(make_replay), run_replay, false},
      {"cluster", "cluster one velodyne frame (otl::cluster) and report counts and timings", OTL_SPEC(make_cluster),
       run_cluster, false},
      {"features", "61-D descriptor of every cluster of one frame (CSV or LIBSVM rows)", OTL_SPEC(make_features),
       run_features, false},
      {"dataset", "labelled LIBSVM rows from the ground-truth-matched clusters of KITTI(-format) frames",
       OTL_SPEC(make_dataset), run_dataset, false},
      {"synth", "write a synthetic KITTI-format drive with ground truth and simulated detections", OTL_SPEC(make_synth),
       run_synth, false},
      {"view", "bird's-eye picture (PNG) of one velodyne frame, with ground-truth and predicted boxes",
       OTL_SPEC(make_view), run_view, false},
  };
#undef OTL_SPEC
  return table;
}


int usage_error(const char* command_name, const std::string& message) {
  std::fprintf(stderr, "otl %s: %s; see 'otl %s --help'\n", command_name, message.c_str(), command_name);
  return kExitUsage;
}

}  // namespace otl::cli
