#pragma once
// What `otl replay` exports per frame for other tools (docs/replay.md "Exports"): the
// clusters' predictions as KITTI object results (label_2 layout, for the KITTI object devkit),
// the clusters' points with their class as PCD, and the frame's ground-truth boxes for the
// bird's-eye view.  Internal to otl::replay; the formats are otl::kitti's and otl::report's.

#include <string>
#include <vector>

#include "otl/kitti/sequence.hpp"
#include "otl/pipeline/pipeline.hpp"
#include "otl/report/bev.hpp"
#include "otl/report/exports.hpp"

namespace otl::replay::detail {

/// Under the output directory, in the devkits' results layout (<results>/data/<file>).
constexpr const char* kObjectExportDir = "export/kitti_object/data";      ///< one NNNNNN.txt a frame
constexpr const char* kTrackingExportDir = "export/kitti_tracking/data";  ///< <sequence>.txt
constexpr const char* kCloudExportDir = "export/clusters";                ///< NNNNNN.pcd (pictured frames)

/// One KITTI object results line per cluster of the last step that the forest classified
/// and whose box projects into image_02 (KITTI labels, and so the devkit, cover the camera's
/// view only): type from the predicted class, score its probability (ClusterOutput::confidence).
std::string object_results(const pipeline::Pipeline& p, const kitti::Calibration& calibration);

/// The points of every cluster of the last step (LiDAR frame) with the cluster's predicted
/// class (-1 when not classified) and index.
std::vector<report::LabelledPoint> cluster_points(const pipeline::Pipeline& p);

/// The frame's labelled boxes in the LiDAR frame (DontCare left out), predicted_class =
/// their learning class (Car/Van car, Pedestrian/Person_sitting pedestrian, Cyclist), the
/// other KITTI types kUnlabelled.
std::vector<report::BevBox> truth_boxes(const kitti::Frame& frame);

}  // namespace otl::replay::detail
