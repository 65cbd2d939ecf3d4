#include "command.hpp"

#include <cstdio>

#include "otl/synth/options.hpp"

namespace otl::cli {

// `otl cluster` usage: other tools rely on this contract (docs/design/cluster.md).
static const char* const kClusterUsage =
    "usage: otl cluster FRAME.bin [--method grid|kdtree] [--tolerance 0.5] [--rings] [--min-points 10]\n"
    "                   [--max-points 25000] [--z-min -1.5] [--max-range 50] [--no-crop]\n"
    "                   [--preprocess none|paper] [--volumetric] [--labels-out FILE] [--repeat N]\n"
    "                   [--strict]\n"
    "\n"
    "Clusters one KITTI velodyne frame on the x-y projection: points i, j are neighbours iff\n"
    "dx*dx + dy*dy < tol*tol (float); clusters are the connected components with min..max points.\n"
    "  default crop   drop non-finite points, z < z-min, and x*x + y*y > max-range^2 (float)\n"
    "  --no-crop      no crop (the clusterer still never clusters non-finite points)\n"
    "  --preprocess paper   the full chain instead of the crop: range 2..100 m, 0.1 m voxel grid,\n"
    "                 z in [-2, 0] m, seeded RANSAC ground removal (algorithms.md section 2)\n"
    "  --rings        distance rings 15/30/45/60 m with tolerances 0.5/1.1/1.6/2.1/2.6 m and the\n"
    "                 1.5 m centroid merge (--tolerance is then unused)\n"
    "  --volumetric   keep clusters with box length, width in [0.1, 5] m and height in [0.3, 5] m\n"
    "  --labels-out FILE   one little-endian int32 per point of FRAME.bin, in file order: -1 for a\n"
    "                 point removed by crop or preprocessing or in no kept cluster, else the rank\n"
    "                 of its cluster when the kept clusters are ordered by smallest input index\n"
    "  --repeat N     run N times; timings are medians\n"
    "  --strict       exit 1 on suspicious input (an empty frame, NaN/Inf points), which is\n"
    "                 otherwise a warning on stderr\n"
    "Prints the cluster count, a size histogram and the median preprocessing and clustering\n"
    "times; the last line is RESULT clusters=N points_in=N cluster_ms=X, where points_in counts\n"
    "the points handed to the clusterer and cluster_ms includes the volumetric filter if asked.\n";

// `otl features` usage: the rows follow the rank order of `otl cluster --labels-out`.
static const char* const kFeaturesUsage =
    "usage: otl features FRAME.bin [the crop/cluster flags of otl cluster] [--convention paper|reference]\n"
    "                    [--csv FILE | --libsvm FILE]\n"
    "crop/cluster flags: [--method grid|kdtree] [--tolerance 0.5] [--rings] [--min-points 10]\n"
    "                    [--max-points 25000] [--z-min -1.5] [--max-range 50] [--no-crop]\n"
    "                    [--preprocess none|paper] [--volumetric] [--strict]   (otl cluster --help)\n"
    "\n"
    "Clusters the frame exactly as otl cluster does, then computes the 61-float descriptor\n"
    "(otl::features, docs/design/features.md) of every kept cluster on the points handed to the\n"
    "clusterer, sensor at the origin.  One row per kept cluster, row r = rank r of\n"
    "otl cluster --labels-out (kept clusters ordered by smallest input point index).\n"
    "  --convention   paper (default) or reference (the released research code's f3, f4, f6)\n"
    "  --csv FILE     header rank,f1,...,f61, then one line per cluster\n"
    "  --libsvm FILE  one line per cluster: -1 1:v1 ... 61:v61 (label -1: unknown)\n"
    "A cluster the descriptor refuses (fewer than 5 points) gets a row of zeros and a warning.\n"
    "Files are written atomically.  Prints clusters, described, too few points and the\n"
    "extraction time; the last line is RESULT clusters=N described=N.\n";

// `otl dataset` usage: how the KITTI-derived learning-curve streams are made (docs/benchmarks.md).
static const char* const kDatasetUsage =
    "usage: otl dataset (--tracking DIR [--sequence 0000] | --object DIR | --synth DIR [--sequence 0000])\n"
    "                   --out FILE.libsvm [the crop/cluster flags of otl cluster] [--convention paper|reference]\n"
    "                   [--frames A:B]\n"
    "crop/cluster flags: [--method grid|kdtree] [--tolerance 0.5] [--rings] [--min-points 10]\n"
    "                    [--max-points 25000] [--z-min -1.5] [--max-range 50] [--no-crop]\n"
    "                    [--preprocess none|paper] [--volumetric] [--strict]   (otl cluster --help)\n"
    "\n"
    "For every frame (with --frames, those numbered A..B inclusive): clusters it as otl cluster does,\n"
    "describes every kept cluster (otl features), matches the clusters to the frame's ground-truth\n"
    "boxes (a cluster holding >= 50 % of a box's points takes its class: Car/Van 0, Pedestrian/\n"
    "Person_sitting 1, Cyclist 2) and writes one LIBSVM row \"class 1:v1 ... 61:v61\" per matched\n"
    "cluster, in frame order then cluster rank order.  Unmatched clusters, clusters on Truck/Tram/Misc\n"
    "boxes and clusters the descriptor refuses are skipped and counted.  --tracking reads a KITTI\n"
    "tracking training dir, --object an object training dir, --synth a drive written by otl synth\n"
    "(tracking layout).  The file is written atomically.  Prints the counts per class; the last line\n"
    "is RESULT frames=N rows=N car=N pedestrian=N cyclist=N.  Bad input: file:line: what, exit 1.\n"
    "Suspicious input (labels of frames without a cloud, empty frames, boxes of size <= 0 or > 30 m,\n"
    "a degenerate calibration, time going back, oxts lines missing) is a warning; --strict: exit 1.\n";

const std::vector<Command>& commands() {
  // Later commands (cluster, features, orf-curve, track, synth, replay, model) add a row here.
  static const std::vector<Command> table = {
      {"info", "summarise a KITTI tracking, object or raw directory",
       "usage: otl info PATH [--strict]\n"
       "\n"
       "PATH is a KITTI tracking training dir (.../tracking/training), an object training dir\n"
       "(.../object/training), a raw date or drive dir (.../raw/2011_09_26[/<drive>]), or a dataset\n"
       "root holding tracking/, object/, raw/ and detections/tracking/training/.  Prints, per group:\n"
       "frames, points per frame (min/median/max), non-finite points, labels per class, LiDAR\n"
       "points inside the labelled boxes, detections per class per detector file, and a\n"
       "calibration summary.  A malformed file is reported as file:line: what, exit code 1.\n"
       "Suspicious input is a warning on stderr (labels or detections of frames without a cloud,\n"
       "empty frames, label boxes of size <= 0 or > 30 m, detection boxes with x1 > x2, y1 > y2 or\n"
       "beyond 1e5 px, a degenerate calibration, time going back, oxts lines missing or out of\n"
       "order); --strict: exit 1 on any.\n",
       run_info, false},
      {"write-sample", "write a tiny synthetic KITTI tracking directory (demo fallback)",
       "usage: otl write-sample DIR\n"
       "\n"
       "Writes a synthetic tracking-format directory to DIR: velodyne/0000/000000..000002.bin\n"
       "(a ground plane and one box-shaped car, fixed seed), calib/0000.txt, label_02/0000.txt\n"
       "and oxts/0000.txt, so `otl info DIR` has something to read without the KITTI data.\n",
       run_write_sample, true},
      {"orf-synth", "write a synthetic 3-class LIBSVM train/test pair (overlap, imbalance, mixed scales)",
       "usage: otl orf-synth TRAIN.libsvm TEST.libsvm [--train-samples 1000] [--test-samples 2000]\n"
       "                     [--seed 2021] [--features 61]\n"
       "\n"
       "Classes car/pedestrian/cyclist at 60/25/15 %, feature blocks laid out like the 61-D\n"
       "descriptor (a point count, metres, a covariance block up to 10^3, fractions).\n",
       run_orf_synth, false},
      {"orf-curve", "learning curve of the Online Random Forest (paper Fig. 3)",
       "usage: otl orf-curve --train TRAIN.libsvm --test TEST.libsvm [--step 100] [--steps 10] [--seeds 10]\n"
       "                     [--per-step-epochs E [--epochs-over step|all]] [--json OUT.json] [forest flags]\n"
       "forest flags: --trees 100 --depth 50 --tests 30 --projection 2 --counter 50 --epochs 20 (orf-train)\n"
       "              --memory-bytes 33554432 (or --nodes N: N nodes per tree on average) --seed 2021\n"
       "              --score gain|reference --scaling per-feature|common --classes 3 --features 61\n"
       "              --min-gain 0 --warmup 50 --replace-interval 1000 (0: off) --replace-oob-error 0.5\n"
       "              --replay M --replay-updates R (replay buffer of the last M samples, R of them\n"
       "              learned again after each new one; 0 0: off)\n"
       "\n"
       "Streams the training samples in file order; after every step evaluates on the test set\n"
       "(accuracy, macro-F1, confusion); repeats with seeds seed..seed+seeds-1 and prints mean +- std\n"
       "(sample std).  Default: the pure online pass; --per-step-epochs E trains E epochs over each\n"
       "newly arrived step (the research code's per-batch style), or with --epochs-over all over every\n"
       "sample so far.  A bad line: file:line, exit 1.\n",
       run_orf_curve, false},
      {"orf-train", "train a forest on a LIBSVM file; write the compact model (and a checkpoint)",
       "usage: otl orf-train TRAIN.libsvm --out MODEL [--checkpoint-out FILE] [--resume FILE] [forest flags]\n"
       "\n"
       "Default one online pass; --epochs E trains E shuffled epochs (batch).  --resume continues\n"
       "from a checkpoint (its parameters win).  Files are written atomically.\n",
       run_orf_train, false},
      {"orf-predict", "evaluate a compact model on a LIBSVM file",
       "usage: otl orf-predict --model MODEL TEST.libsvm [--predictions FILE]\n"
       "\n"
       "Prints accuracy, macro-F1 and the confusion matrix; --predictions writes one\n"
       "\"class confidence\" line per sample.\n",
       run_orf_predict, false},
      {"model", "inspect, verify or merge compact models and checkpoints",
       "usage: otl model info FILE | otl model verify FILE\n"
       "       otl model merge A.ckpt B.ckpt ... --out MERGED.ckpt [--model-out MERGED.otl]\n"
       "                       [--trees T] [--memory-bytes B] [--min-age 500] [--ranking relative|absolute]\n"
       "\n"
       "info: header, trees, nodes, depth histogram, bytes.  verify: CRC and full structure\n"
       "check; exit 1 on any defect.\n"
       "merge (fleet merge): one forest from several vehicles' checkpoints (up to 64).  Every tree of\n"
       "every input is a candidate, ranked by its out-of-bag error e = (m + 1) / (n + 2), divided by\n"
       "the mean e of its own forest's trees (--ranking relative, default: each vehicle's errors are\n"
       "measured on its own stream) or as it is (absolute), with trees younger than --min-age samples\n"
       "after all older ones (ties: lower e, older, then input order, tree order);\n"
       "the best T that fit the merged forest's pools are kept in input order, fresh roots fill up.\n"
       "The first checkpoint is the base: its parameters (with --trees and --memory-bytes), generator\n"
       "and counters carry over.  Inputs must share classes, features, parameters (the seed may\n"
       "differ) and the warm-up feature scaling, i.e. start from one base checkpoint (otl replay\n"
       "--model-in BASE).  Every input is fully validated; a refused one: FILE: what, exit 1.  The\n"
       "output is read back, then written atomically (with --model-out, both or neither).\n"
       "Same inputs in the same order give the same bytes.  docs/design/orf.md \"Fleet merge\".\n"
       "examples: otl model merge car1/checkpoint.otl car2/checkpoint.otl car3/checkpoint.otl --out fleet.ckpt\n"
       "          otl model merge a.ckpt b.ckpt --out m.ckpt --model-out m.otl --memory-bytes 8388608\n",
       run_model, false},
      {"track", "IMM-UKF-PDA tracking of a KITTI sequence; KITTI results file, KITTI 3D MOT evaluation",
       "usage: otl track --kitti-tracking DIR [--sequence 0000] [--measurements gt-centres|detections]\n"
       "                 [--detections FILE ... --format pointrcnn] [--min-score CLASS=S ...]\n"
       "                 [--ego auto|oxts|none] [--out results.txt] [--evaluate results.txt]\n"
       "                 [--eval-classes car,pedestrian,cyclist] [--eval-iou 0.25,0.7] [--eval-distance 2]\n"
       "                 [--eval-dontcare on|off] [--no-sweep] [--eval-list-fp]\n"
       "                 [--tracker otl|ab3dmot] [--strict]\n"
       "\n"
       "Runs otl::track (default config) over the sequence.  gt-centres: the label_02 box centres in the\n"
       "velodyne frame are the measurements; detections: the 3D boxes of PointRCNN files (--detections\n"
       "repeatable: one file per class).  --min-score CLASS=S drops detections of CLASS (car, pedestrian,\n"
       "cyclist) scored below S (default for PointRCNN: 0.5 each; gt-centres and ab3dmot: none).  --ego: auto (default)\n"
       "tracks in a world frame from the oxts poses when the sequence has them, oxts requires them, none\n"
       "tracks in the sensor frame.  --out writes the KITTI tracking results format (frame id type -1 -1\n"
       "alpha x1 y1 x2 y2 h w l x y z ry score).  With labels present prints, per class with ground\n"
       "truth, the KITTI-style 3D MOT evaluation (CLEAR MOT with the devkit's rules: Hungarian matching\n"
       "by 3D IoU >= each --eval-iou and by bird's-eye centre distance <= --eval-distance m, DontCare\n"
       "areas, Van / Person_sitting as neighbour classes, truncation > 0, occlusion > 2 and outputs <= 25\n"
       "px high ignored; MOTA, MOTP, IDS, FRAG, MT/PT/ML; sAMOTA, AMOTA, AMOTP over 40 recall steps and\n"
       "the best MOTA over those score thresholds) and the legacy centre-distance counts (every label,\n"
       "previous pairs kept first, then greedy).  --evaluate scores an existing results file instead of\n"
       "tracking; --eval-list-fp lists the false positives (frame:id) at the best MOTA.  --tracker ab3dmot runs the baseline instead: the AB3DMOT algorithm (Weng et al. 2020,\n"
       "3D Kalman filter + Hungarian on GIoU-3D >= -0.2, min_hits 3, max_age 2, one tracker per class)\n"
       "re-implemented, with the same ego frame, output format and evaluation.  Suspicious input (frames\n"
       "or labels that match nothing, oxts lines missing or out of order, degenerate calibration, absurd\n"
       "boxes, empty frames) is printed as warnings; --strict makes them an error (exit 1).\n"
       "docs/design/track.md gives every rule.\n",
       run_track, false},
      {"replay", "replay a KITTI drive through the pipeline: learn on-line from the camera, evaluate, report",
       "usage: otl replay DIR [--sequence 0000] [--layout tracking|raw|auto]\n"
       "                  [--detections [CLASS=]FILE ... [--format yolov8|pointrcnn|kitti|2d] | --detector FAMILY]\n"
       "                  [--labels auto|none] [--wiring full|no-tracker|volumetric-only] [--model-in CHECKPOINT]\n"
       "                  [--checkpoint-every N] [--out OUTDIR] [--seed S] [--frames A:B]\n"
       "                  [--eval DIR | --eval-split 0.2 | --eval-frames A:B] [--ablation] [--no-comparators]\n"
       "                  [--strict] [--force] [--pictures 6] [--resume OUTDIR] [--config paper|ecu]\n"
       "                  [--no-tree-replacement] [--prequential-window 1000]\n"
       "       otl replay --synth SEED --frames N [otl synth drive options] [the options above but the\n"
       "                  DIR ones: --layout, --detections, --format]\n"
       "\n"
       "DIR is a KITTI root, a tracking training dir or a raw drive (real, or written by otl synth).  Each\n"
       "frame goes through otl::pipeline as on the ECU; the forest learns from the camera's pseudo-labels.\n"
       "Detections: --detections CLASS=FILE (repeatable; CLASS car, pedestrian or cyclist; the format is\n"
       "guessed per file: 2d frame,x1,y1,x2,y2,score / yolov8 / pointrcnn / kitti) or FILE (a file that\n"
       "names its classes).  Without them the files next to the sequence are discovered\n"
       "(detections/tracking/training/<detector>/<seq>.txt; folders <family>_<Class> such as rrc_Car +\n"
       "rrc_Pedestrian form one family): rrc, then yolox, yolov8s_coco_filtered, another YOLO, kitti_2d;\n"
       "--detector FAMILY picks one (pointrcnn only when named).  The files used are printed.\n"
       "Held out (never learned from): --eval DIR (another drive or a KITTI object directory),\n"
       "--eval-frames A:B (a time block of this drive, frames A <= n < B), else the last 20 % of the frames.\n"
       "Scores on the held-out ground-truth clusters, macro-F1 over the classes present: learned (the\n"
       "camera-taught forest), gt_balanced_teacher (ground truth through the same selection, balance and\n"
       "forest), perfect_camera (the whole pipeline with the ground-truth 2D boxes as detections;\n"
       "--no-comparators skips it), majority (the training ground truth's most frequent class).\n"
       "A run that used no detection or learned nothing warns; --strict then exits 1.\n"
       "OUTDIR gets model.otl, checkpoint.otl (atomic, every N frames and at the end), samples.libsvm,\n"
       "tracks.txt, metrics.json, pictures and index.html (docs/replay.md).  An OUTDIR holding a previous\n"
       "run is refused unless --force (the old run is replaced only once the new one has finished).\n"
       "Ctrl-C stops after the current frame and saves (exit 130); --resume continues a stopped run.\n"
       "--config ecu: PipelineConfig::ecu() (the pipeline in <= 16 MiB, docs/benchmarks.md) instead of paper.\n"
       "--synth SEED --frames N: no DIR; the drive otl synth --seed SEED --frames N would write, generated in\n"
       "memory frame by frame as it is replayed (the same frames, labels and yolo_coco detections the\n"
       "readers load from that drive on disk; the source holds one frame at a time).  Every otl synth drive\n"
       "option applies (--agents, --object-scale, --intensity-scale ...; --detector paper|perfect|none is\n"
       "the simulated camera; docs/synth.md); --frames A:B with it replays frames A <= n < B of a B-frame\n"
       "drive.  --no-tree-replacement: trees are never discarded and regrown.\n"
       "metrics.json \"prequential_windows\": per --prequential-window frames, the prequential scores, samples\n"
       "learned, forest nodes, trees replaced and the peak RSS so far.\n"
       "examples: otl replay ../shared/data/kitti --eval-frames 100:130\n"
       "          otl replay ../shared/data/kitti --detections car=D/rrc_Car/0000.txt --detections cyclist=D/pointrcnn_Cyclist/0000.txt\n",
       run_replay, false},
      {"cluster", "cluster one velodyne frame (otl::cluster) and report counts and timings", kClusterUsage, run_cluster,
       false},
      {"features", "61-D descriptor of every cluster of one frame (CSV or LIBSVM rows)", kFeaturesUsage,
       run_features, false},
      {"dataset", "labelled LIBSVM rows from the ground-truth-matched clusters of KITTI(-format) frames",
       kDatasetUsage, run_dataset, false},
      {"synth", "write a synthetic KITTI-format drive with ground truth and simulated detections",
       otl::synth::usage(), run_synth, false},
      {"view", "bird's-eye picture (PNG) of one velodyne frame, with ground-truth and predicted boxes",
       "usage: otl view FRAME.bin [--out FRAME.png] [--calib CALIB.txt [--labels FILE] [--predictions FILE]]\n"
       "                [--frame N] [--shade intensity|height]\n"
       "\n"
       "Draws FRAME.bin (KITTI velodyne: float32 x y z reflectance) from above as otl replay's report does\n"
       "(docs/report.md): x forward up, 0.1 m/px, 60 m ahead, 20 m behind, 40 m each side; range rings\n"
       "every 10 m, labelled; a metre scale bar; a legend.  --out defaults to FRAME.png in the current\n"
       "directory (the frame's name with .png).\n"
       "  --calib FILE        KITTI calibration (object calib/NNNNNN.txt or tracking calib/SSSS.txt):\n"
       "                      boxes are converted from the camera frame; draws the camera's field of view\n"
       "  --labels FILE       ground truth, drawn dashed: KITTI object label_2 (15 columns) or tracking\n"
       "                      label_02 (17 columns; the lines of frame N)\n"
       "  --predictions FILE  predictions, drawn solid: KITTI object results (16 columns, e.g. otl replay's\n"
       "                      export/kitti_object/data/NNNNNN.txt) or tracking results (18, e.g. tracks.txt)\n"
       "  --frame N           the frame of a tracking file (default: the number FRAME.bin is named by)\n"
       "  --shade             point grey from reflectance (default) or from height (-2..1 m)\n"
       "Boxes are coloured by class (car blue, pedestrian red, cyclist green, other types yellow).\n"
       "Bad input: file: what is wrong, exit 1.\n"
       "example: otl view ../shared/data/kitti/tracking/training/velodyne/0000/000042.bin \\\n"
       "           --calib ../shared/data/kitti/tracking/training/calib/0000.txt \\\n"
       "           --labels ../shared/data/kitti/tracking/training/label_02/0000.txt --out frame42.png\n",
       run_view, false},
  };
  return table;
}

static const Command* find_command(const char* name) {
  for (const Command& command : commands()) {
    if (std::string(command.name) == name) return &command;
  }
  return nullptr;
}

int usage_error(const char* command_name, const std::string& message) {
  std::fprintf(stderr, "otl %s: %s\n", command_name, message.c_str());
  const Command* command = find_command(command_name);
  if (command != nullptr) std::fputs(command->usage, stderr);
  return kExitUsage;
}

bool positional_only(const char* command_name, const Args& args, Args& positional, int& exit_code) {
  for (const std::string& arg : args) {
    if (arg.size() > 1 && arg[0] == '-') {
      exit_code = usage_error(command_name, "unknown option " + arg);
      return false;
    }
    positional.push_back(arg);
  }
  return true;
}

}  // namespace otl::cli
