#pragma once
// Ground truth for clusters: which KITTI box (and learning class) a LiDAR cluster is.
//
// Rule (issue 8's evaluation rule): a box's points are the points of the cloud inside
// label_box_velodyne(label, calib) (box_contains, borders included); a cluster that holds
// at least min_box_fraction (default 50 %) of a box's points takes that box's class.
//  - A cluster meeting the rule for several boxes takes the box of which it holds the most
//    points; ties go to the lower label index.
//  - Boxes with no points match nothing; DontCare regions have no 3D box and match nothing.
//  - A box split exactly in half between two clusters is matched by both (each holds 50 %);
//    with any other split at most one cluster reaches 50 %, so otherwise a box is matched by
//    at most one cluster.
//  - A cluster matched to a Truck, Tram or Misc box has class_id -1 and ignored_object set:
//    evaluators skip it instead of counting it as background.
// Cost: O(points x boxes) box tests (each behind a cheap bounding-square test) plus
// O(cluster members + clusters x boxes); no per-cluster rescans of the cloud.
// Host code (std::vector); not part of lib/.

#include <cstdint>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/kitti/calibration.hpp"
#include "otl/kitti/labels.hpp"

namespace otl::kitti {

/// Number of learning classes (car, pedestrian, cyclist).
constexpr std::int32_t kLearningClassCount = 3;

/// Car, Van -> 0 (car); Pedestrian, Person_sitting -> 1 (pedestrian); Cyclist -> 2;
/// Truck, Tram, Misc, DontCare -> -1.
std::int32_t learning_class(ObjectType type) noexcept;

/// The ground truth of one cluster.
struct ClusterTruth {
  std::int32_t class_id = -1;  ///< learning_class of the matched box; -1 when none or ignored
  int label = -1;              ///< index into the labels vector, -1 none
  float box_fraction = 0.0F;   ///< share of that box's points the cluster holds
  /// Matched a box whose class is -1 (Truck, Misc...): evaluators skip it rather than count
  /// it as background.
  bool ignored_object = false;
};

/// One ClusterTruth per cluster, cluster k = points[indices[offsets[k] .. offsets[k + 1])]
/// (compressed rows, as ClusteredFrame and features::extract_batch use; offsets has the
/// cluster count + 1 entries, or is empty for no clusters).  Indices outside points are
/// ignored.  min_box_fraction in (0, 1]; the test is held >= min_box_fraction * box points in
/// double (so 0.5F is exact), and a cluster must also hold at least one point of the box.
std::vector<ClusterTruth> match_clusters_to_labels(otl::PointView points, const std::vector<std::uint32_t>& offsets,
                                                   const std::vector<std::uint32_t>& indices,
                                                   const std::vector<Label>& labels, const Calibration& calib,
                                                   float min_box_fraction = 0.5F);

}  // namespace otl::kitti
