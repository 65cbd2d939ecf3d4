#pragma once
// What looks wrong in KITTI input but does not stop a command: the one implementation of the
// warnings every `otl` command that reads input prints (and that --strict turns into exit 1).
// Each warning starts with the file or directory it is about.

#include <string>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/kitti/detections.hpp"
#include "otl/kitti/sequence.hpp"
#include "otl/kitti/velodyne.hpp"

namespace otl::kitti {

/// Label boxes larger than this (any side, m) are absurd: no road user is 30 m long.
constexpr double kMaxLabelSizeM = 30.0;
/// 2D boxes with a corner beyond this (pixels) are absurd: the image is 1242 x 375.
constexpr float kMaxDetectionPixel = 1.0e5F;

/// The velodyne pose of every frame of seq relative to its first frame (oxts record i is
/// frame i); empty when the sequence has no oxts or a frame has no record.
std::vector<RigidTransform> frame_poses(const Sequence& seq);

/// The warnings of a sequence with the frame poses of frame_poses(seq): ground-truth labels
/// of frames without a cloud file, empty cloud files, label boxes with a size <= 0 or
/// > kMaxLabelSizeM, label 2D boxes (file:line of the first) and attached detections with
/// x1 > x2, y1 > y2 or a corner beyond
/// kMaxDetectionPixel (NaN included), tracking labels repeating a (frame, track id)
/// (file:line of the first repeat and the line it repeats), a degenerate calibration (P2 or Tr_velo_cam without a rotation), frame
/// times that do not increase, an oxts file shorter than the frames (ego motion off), a pose
/// step that disagrees with the oxts speed (lines deleted or shuffled).
std::vector<std::string> suspicious_sequence(const Sequence& seq, const std::vector<RigidTransform>& poses);
/// The same with the poses computed by frame_poses().
std::vector<std::string> suspicious_sequence(const Sequence& seq);

/// The warnings of a detection file read alone: detections for frames not in `frames` (none
/// checked when it is empty) and boxes as above.
std::vector<std::string> suspicious_detections(const DetectionsByFrame& detections, const std::string& path,
                                               const std::vector<int>& frames);

/// The warnings of one cloud: empty (0 points), points with a NaN/Inf field.
std::vector<std::string> suspicious_cloud(const PointCloud& cloud, const std::string& path);

/// Prints each warning as "warning: W" on stderr.  Returns false (the command then exits 1)
/// when strict and there is a warning, after "otl COMMAND: --strict: N warning(s), exiting
/// with 1"; true otherwise.
bool report_suspicious(const char* command, const std::vector<std::string>& warnings, bool strict);

}  // namespace otl::kitti
