#pragma once
// The drive `otl replay` feeds the pipeline: a KITTI tracking sequence or raw drive (real, or
// written by `otl synth`), its detector file, calibration, ego poses and ground truth.

#include <string>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/kitti/dataset.hpp"
#include "otl/kitti/error.hpp"
#include "otl/kitti/sequence.hpp"
#include "otl/label/camera.hpp"

namespace otl::replay {

struct SourceOptions {
  std::string layout = "auto";  ///< tracking | raw | auto (tracking when the directory has both)
  std::string sequence = "0000";
  std::string detections;       ///< a detector file; empty: the best one found next to the sequence
  std::string format;           ///< yolo | pointrcnn | kitti; empty: guessed from the file
  bool labels = true;           ///< false (--labels none): ignore ground truth
};

struct Source {
  kitti::Sequence sequence;
  std::string detector;         ///< detector directory name or file name ("" = none)
  std::string detections_path;  ///< "" when the drive has no detections
  /// Velodyne pose of each frame of sequence.frames relative to the first (oxts), empty when
  /// the drive has no oxts.
  std::vector<RigidTransform> poses;
  bool has_labels = false;      ///< some frame has ground truth
};

/// Opens dir (a KITTI root, a tracking training dir, a raw drive...).  Errors name the file.
kitti::Expected<Source> open_source(const std::string& dir, const SourceOptions& options);

/// The camera model of a frame (its calibration's P2 and velodyne -> rectified camera).
label::CameraModel camera_of(const kitti::Frame& frame);

/// Detector choice when none is given: yolov8s_coco_filtered, then another YOLO file, then
/// kitti_2d (what `otl synth` writes), then any but the single-class PointRCNN files.
const kitti::DetectorFile* pick_detector(const std::vector<kitti::DetectorFile>& files, const std::string& sequence);

}  // namespace otl::replay
