#pragma once
// Annotator: labels the clusters of one frame with the camera detector's 2D boxes
// (issue 9 "Annotator"; docs/design/label.md).
//
//   Annotator annotator;
//   std::vector<unsigned char> buffer(Annotator::required_bytes(config));  // host; static array on the ECU
//   otl::Arena arena(buffer.data(), buffer.size());
//   annotator.init(config, arena);
//   per frame: annotator.annotate(clusters, detections, camera, annotations);  // annotations.size() >= clusters.size()
//
// Matching rule (deterministic, one-to-one, resolved globally):
//   1. Each cluster's box (oriented, or the reference's centroid-centred axis-aligned one) is
//      projected with project_box_visibility(); clusters not in the image get no label.
//   2. Usable detections: finite, class in 0..kClassCount-1, non-empty valid box,
//      score > min_detection_score (strictly).
//   3. Candidate pairs (cluster, detection) with IoU >= iou_threshold[detection class] and
//      IoU > 0.
//   4. Candidates are taken greedily by IoU descending, ties broken by cluster index then
//      detection index ascending (a total order, so the result does not depend on the sort);
//      a pair is accepted when neither its cluster nor its detection is taken yet.
//   Unlike the reference (Q6, docs/design/reference-code.md), a cluster that loses its best detection to a
//   better-overlapping cluster can still take its next-best free detection.

#include <cstddef>
#include <cstdint>

#include "otl/cluster/cluster_set.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/span.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/status.hpp"
#include "otl/label/camera.hpp"
#include "otl/label/classes.hpp"

namespace otl::label {

/// One 2D detection of the camera detector, pixels.
struct Detection2D {
  Box2 box;                                ///< x1 <= x2, y1 <= y2, pixels
  std::int32_t class_id = kUnknownClass;   ///< 0 car, 1 pedestrian, 2 cyclist
  float score = 0.0F;                      ///< detector confidence, [0, 1]
};

/// Which 3D box of a cluster is projected.
enum class BoxSource : std::uint8_t {
  oriented,                 ///< Cluster::box: centre, minimum-area rectangle yaw and size (fixed mode)
  reference_axis_aligned,   ///< centroid +- box size / 2, axis-aligned (the reference, Q6)
};

/// How IoU is computed.
enum class IouArithmetic : std::uint8_t {
  continuous,          ///< float boxes, otl::iou
  reference_integer,   ///< the reference's integer pixel arithmetic (Q6), see reference_integer_iou()
};

/// Compile-time ceilings for the runtime caps (validate() rejects more).
constexpr std::uint32_t kMaxAnnotatorClusters = 1U << 16;
constexpr std::uint32_t kMaxAnnotatorDetections = 1U << 12;
constexpr std::uint32_t kMaxAnnotatorCandidates = 1U << 20;

struct AnnotatorConfig {
  /// Detections are used when score > this (strictly; the reference's 0.5).  [0, 1).
  float min_detection_score = 0.5F;
  /// A pair matches when IoU >= iou_threshold[detection class]; paper {car 0.7, ped 0.5,
  /// cyc 0.5}.  (0, 1].  (The reference tests IoU > 0.5; equality is measure-zero in
  /// continuous arithmetic and rare in integer arithmetic.)
  float iou_threshold[kClassCount] = {0.7F, 0.5F, 0.5F};
  BoxSource box_source = BoxSource::oriented;
  IouArithmetic iou = IouArithmetic::continuous;
  /// Camera near plane for clipping, m in the rectified camera frame; (0, 100].
  float near_plane_m = 0.1F;
  /// Clusters annotated per call; more are left unknown and counted.  1 .. kMaxAnnotatorClusters.
  std::uint32_t max_clusters = 1024;
  /// Detections looked at per call; more are ignored and counted.  1 .. kMaxAnnotatorDetections.
  std::uint32_t max_detections = 128;
  /// Candidate pairs kept per call; more are dropped (counted) before matching.
  /// 1 .. kMaxAnnotatorCandidates.
  std::uint32_t max_candidates = 4096;

  /// invalid_config for a field outside the range given with it.
  Status validate() const noexcept;
  /// The released code: IoU 0.5 for every class, the centroid-centred axis-aligned box and
  /// integer IoU (Q6 of docs/design/reference-code.md).
  static AnnotatorConfig reference_preset() noexcept;
};

/// What the annotator said about one cluster.
struct Annotation {
  std::int32_t class_id = kUnknownClass;  ///< the matched detection's class, or kUnknownClass
  float detection_score = 0.0F;           ///< the matched detection's score (0 when unknown)
  float iou = 0.0F;                       ///< IoU with the matched detection (0 when unknown)
  std::int32_t detection = -1;            ///< index of the matched detection in the input, -1 when none
  bool in_image = false;                  ///< the projected box is a non-empty rectangle in the image
  BoxVisibility visibility = BoxVisibility::non_finite;  ///< why it is (not) in the image
  Box2 image_box;                         ///< the clipped projected rectangle (valid when in_image)
};

/// Counters of the last annotate() call.
struct AnnotatorStats {
  std::uint32_t detections_used = 0;          ///< usable detections (score, class and box valid)
  std::uint32_t detections_below_score = 0;   ///< score <= min_detection_score
  std::uint32_t detections_malformed = 0;     ///< non-finite, class out of range or empty/invalid box
  std::uint32_t detections_non_finite = 0;    ///< of the malformed: a NaN/Inf box or score
  std::uint32_t detections_over_capacity = 0; ///< beyond max_detections, not looked at
  std::uint32_t clusters_in_image = 0;
  std::uint32_t clusters_behind_camera = 0;
  std::uint32_t clusters_outside_image = 0;
  std::uint32_t clusters_non_finite = 0;      ///< box not finite: not projected
  std::uint32_t clusters_over_capacity = 0;   ///< beyond max_clusters: left unknown
  std::uint32_t candidates = 0;               ///< candidate pairs kept
  std::uint32_t candidates_dropped = 0;       ///< candidate pairs beyond max_candidates
  std::uint32_t matches = 0;                  ///< clusters that got a label
};

/// The reference's IoU (docs/design/label.md, Matching rule): every coordinate truncated toward zero to an
/// int, intersection from the truncated corners; the projected box's area from the
/// truncated width/height (int(x2 - x1) * int(y2 - y1)), the detection's from its truncated
/// corners.  0 when the intersection is empty or the union is not positive.
float reference_integer_iou(const Box2& projected, const Box2& detection) noexcept;

class Annotator {
 public:
  Annotator() noexcept = default;
  Annotator(const Annotator&) = delete;
  Annotator& operator=(const Annotator&) = delete;

  /// Arena bytes init() takes for config.
  static std::size_t required_bytes(const AnnotatorConfig& config) noexcept;

  /// Validates config (invalid_config) and takes its scratch from arena (capacity_exceeded
  /// when too small); on failure the annotator stays uninitialised.
  Status init(const AnnotatorConfig& config, Arena& arena) noexcept;

  /// Annotates clusters[i] into out[i] for every i < clusters.size() (out[j] for j >=
  /// clusters.size() is untouched).  Refused calls (nothing written): not_initialized,
  /// invalid_argument (out.size() < clusters.size(), or a camera that fails validate()).
  /// Otherwise every cluster is annotated and the status is the most severe condition met
  /// (the tracker's order): non_finite_input (a cluster box or a detection was NaN/Inf and
  /// skipped; other malformed detections are skipped and counted only), capacity_exceeded (clusters, detections or candidates over their cap: what
  /// fitted was matched, the rest counted), ok.  Allocation-free.
  Status annotate(Span<const cluster::Cluster> clusters, Span<const Detection2D> detections,
                  const CameraModel& camera, Span<Annotation> out) noexcept;

  const AnnotatorStats& stats() const noexcept { return stats_; }
  const AnnotatorConfig& config() const noexcept { return config_; }
  bool initialized() const noexcept { return initialized_; }

 private:
  struct Candidate {
    std::uint32_t cluster = 0;
    std::uint32_t detection = 0;
    float iou = 0.0F;
  };

  void project_clusters(Span<const cluster::Cluster> clusters, const CameraModel& camera,
                        Span<Annotation> out) noexcept;
  void select_detections(Span<const Detection2D> detections) noexcept;
  void collect_candidates(std::size_t cluster_count, Span<const Detection2D> detections,
                          Span<const Annotation> out) noexcept;
  void match(Span<const Detection2D> detections, Span<Annotation> out) noexcept;
  float pair_iou(const Box2& projected, const Box2& detection) const noexcept;

  AnnotatorConfig config_{};
  AnnotatorStats stats_{};
  BoundedVector<Candidate> candidates_;
  BoundedVector<std::uint32_t> usable_;        ///< indices of usable detections, ascending
  BoundedVector<std::uint8_t> detection_taken_;  ///< per input detection (< max_detections)
  bool initialized_ = false;
};

}  // namespace otl::label
