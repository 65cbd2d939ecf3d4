#pragma once
// KITTI-style 3D multi-object tracking evaluation (host code), written from the published
// definitions: CLEAR MOT (Bernardin & Stiefelhagen 2008: MOTA, MOTP), the KITTI tracking
// devkit's counting rules (Hungarian matching per frame, DontCare areas, the neighbour class
// Van (car) / Person_sitting (pedestrian) never a false positive, truncation / occlusion /
// minimum-height ignore rules, its ID-switch and fragmentation rule, MT/PT/ML) and sAMOTA /
// AMOTA / AMOTP (Weng et al., IROS 2020: a sweep over track-score thresholds).
// docs/design/track.md, section "Evaluation", gives every rule with its formula.
//
// Input are KITTI tracking records (kitti::Label: label_02 ground truth, and tracker output
// with a score column), camera frame, grouped by frame.  Matching is 3D IoU (oriented boxes:
// bird's-eye polygon intersection x height overlap) or bird's-eye centre distance.

#include <cstddef>
#include <limits>
#include <map>
#include <utility>
#include <string>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/kitti/labels.hpp"

namespace otl::cli::mot {

/// The evaluated class; its neighbour class (Van for car, Person_sitting for pedestrian)
/// is loaded too and never counted as a miss or a false positive.
enum class EvalClass { car, pedestrian, cyclist };
enum class Matching { iou_3d, centre_distance };

const char* to_string(EvalClass c) noexcept;
bool parse_eval_class(const std::string& name, EvalClass& out) noexcept;

struct EvalOptions {
  EvalClass cls = EvalClass::car;
  Matching matching = Matching::iou_3d;
  double min_iou = 0.25;            ///< iou_3d: a pair needs IoU >= this
  double max_distance_m = 2.0;      ///< centre_distance: a pair needs distance <= this (bird's eye)
  int max_truncation = 0;           ///< ground truth truncated more is ignored (devkit: 0)
  int max_occlusion = 2;            ///< ground truth occluded more is ignored (devkit: 2)
  double min_height_px = 25.0;      ///< an unmatched output whose image box is <= this high is ignored
  bool dont_care = true;            ///< unmatched outputs inside a DontCare area are ignored
  double dont_care_fraction = 0.5;  ///< ... when more than this fraction of their image box is inside
  /// Outputs of tracks whose mean score (over the whole sequence) is below this are removed
  /// before counting (the sAMOTA sweep; -inf keeps every output).
  double score_threshold = -std::numeric_limits<double>::infinity();
  /// The recall r the sMOTA of this evaluation is taken at (1 = plain MOTA clipped to [0, 1]).
  double smota_recall = 1.0;
};

/// One frame of a sequence: the records of that frame (any class; the evaluator selects).
struct FrameRecords {
  int frame = 0;
  std::vector<kitti::Label> truth;    ///< label_02 records, DontCare included
  std::vector<kitti::Label> outputs;  ///< tracker records (track_id = output id, score used)
};

/// Counts of one evaluation (every count over the non-ignored objects).
struct ClearMot {
  std::size_t frames = 0;
  std::size_t gt = 0;                ///< evaluated ground-truth objects (TP + FN)
  std::size_t ignored_gt = 0;        ///< ground truth removed by the ignore rules
  std::size_t outputs = 0;           ///< outputs of the class (and neighbour) after the score filter
  std::size_t ignored_outputs = 0;   ///< unmatched outputs removed (neighbour, height, DontCare, matched to ignored GT)
  std::size_t tp = 0, fn = 0, fp = 0;
  std::size_t id_switches = 0;       ///< devkit rule (see mot_eval.cpp)
  std::size_t fragmentations = 0;    ///< devkit rule
  std::size_t mismatches = 0;        ///< CLEAR MOT mismatches: matched to another id than at its last match
  std::size_t trajectories = 0;      ///< ground-truth tracks with at least one evaluated frame
  std::size_t mostly_tracked = 0, partly_tracked = 0, mostly_lost = 0;
  std::size_t output_ids = 0;        ///< distinct output ids after the score filter
  double similarity_sum = 0.0;       ///< sum over TP of IoU (iou_3d) or distance in m (centre_distance)
  std::vector<double> tp_scores;     ///< the track score of every TP (threshold sweep)
  std::vector<std::pair<int, int>> false_positive_records;  ///< (frame, output id) of every FP
  double smota_recall = 1.0;

  double mota() const noexcept;      ///< 1 - (FN + FP + IDS) / GT
  double motp() const noexcept;      ///< mean IoU (iou_3d) or mean distance in m (centre_distance)
  double recall() const noexcept;    ///< TP / GT
  double precision() const noexcept; ///< TP / (TP + FP)
  /// Weng et al.: max(0, min(1, 1 - (IDS + FP + FN - (1 - r) GT) / (r GT))) at r = smota_recall.
  double smota() const noexcept;
};

/// CLEAR MOT counts of one sequence under options (frames in time order).
ClearMot evaluate(const std::vector<FrameRecords>& frames, const EvalOptions& options);

/// One point of the threshold sweep.
struct SweepPoint {
  double threshold = 0.0;  ///< track score threshold
  double recall = 0.0;     ///< the recall r this point stands for (grid 1/L, 2/L, ...)
  ClearMot counts;
};

struct Sweep {
  std::vector<SweepPoint> points;
  std::size_t recall_steps = 40;  ///< L
  double samota = 0.0;            ///< (1/L) sum of sMOTA_r; missing recalls count 0
  double amota = 0.0;             ///< (1/L) sum of MOTA_r
  double amotp = 0.0;             ///< (1/L) sum of MOTP_r
  double best_threshold = -std::numeric_limits<double>::infinity();  ///< the point with the best MOTA
  ClearMot best;                  ///< counts at best_threshold (or of every output when no point is better than 0)
  ClearMot all;                   ///< counts of every output (no threshold)
};

/// sAMOTA / AMOTA / AMOTP (Weng et al. 2020) over L = recall_steps recall levels: the TP scores
/// of the unthresholded run, sorted decreasingly, give for each r = k/L the threshold of the
/// k-th recall step; every step is evaluated with that threshold.
Sweep evaluate_sweep(const std::vector<FrameRecords>& frames, const EvalOptions& options, std::size_t recall_steps = 40);

/// The score thresholds and recall levels of the sweep from the unthresholded TP scores and
/// GT count (exposed for the tests).
void sweep_thresholds(std::vector<double> tp_scores, std::size_t gt, std::size_t recall_steps,
                      std::vector<double>& thresholds, std::vector<double>& recalls);

// --- geometry (exposed for the tests) ---

/// Bird's-eye polygon of a label box (camera frame: x right, z forward), counter-clockwise
/// in (x, z) order of the devkit's corners.
void bev_corners(const kitti::Label& box, double xz[4][2]) noexcept;
/// Area of the intersection of two convex polygons given counter-clockwise or clockwise.
double convex_intersection_area(const double (*a)[2], std::size_t na, const double (*b)[2], std::size_t nb) noexcept;
/// 3D IoU of two label boxes: bird's-eye intersection x vertical overlap / union volume.
double iou_3d(const kitti::Label& a, const kitti::Label& b) noexcept;
/// Bird's-eye centre distance, m.
double centre_distance(const kitti::Label& a, const kitti::Label& b) noexcept;

/// Minimum-cost assignment of a rows x cols cost matrix (row-major), Hungarian method;
/// assignment[r] = column or -1.  Every row and column is used at most once; as many pairs as
/// min(rows, cols) are made (the caller rejects pairs above its gate).
void hungarian(const std::vector<double>& cost, std::size_t rows, std::size_t cols, std::vector<int>& assignment);

}  // namespace otl::cli::mot
