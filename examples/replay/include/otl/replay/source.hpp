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

/// One `--detections [CLASS=]FILE`.
struct DetectionArgument {
  std::string cls;   ///< "car", "pedestrian", "cyclist"; empty: FILE names its classes
  std::string path;
};

struct SourceOptions {
  std::string layout = "auto";  ///< tracking | raw | auto (tracking when the directory has both)
  std::string sequence = "0000";
  /// Detector files; empty: auto-discovery next to the sequence (pick_detectors()).
  std::vector<DetectionArgument> detections;
  std::string detector;         ///< --detector FAMILY: the auto-discovered family to use (rrc, yolox, pointrcnn ...)
  std::string format;           ///< yolov8 | pointrcnn | kitti | 2d; empty: guessed from each file
  bool labels = true;           ///< false (--labels none): ignore ground truth
};

/// One detector file a replay reads, and what it gave.
struct DetectionFileUse {
  std::string path;
  std::string detector;           ///< its folder name (rrc_Car) or "" when given on the command line
  kitti::DetectionFormat format = kitti::DetectionFormat::kitti;
  bool has_class = false;         ///< only detections of cls are kept
  kitti::DetectionClass cls = kitti::DetectionClass::other;
  std::size_t used = 0;           ///< detections attached to a frame of the sequence
  std::size_t other_class = 0;    ///< of another class than cls (ignored)
  std::size_t no_frame = 0;       ///< for frame numbers the sequence does not hold (ignored)
};

struct Source {
  kitti::Sequence sequence;
  std::string detector;         ///< what taught: a family ("rrc"), file names, "ground_truth" ("" = none)
  std::vector<DetectionFileUse> detection_files;  ///< empty when the drive has no detections
  /// Velodyne pose of each frame of sequence.frames relative to the first (oxts), empty when
  /// the drive has no oxts.
  std::vector<RigidTransform> poses;
  bool has_labels = false;      ///< some frame has ground truth
  /// What looks wrong in the input but does not stop the run (suspicious_input()): the
  /// replay prints them as warnings, and --strict fails on them.
  std::vector<std::string> warnings;
};

/// The warnings of a drive: detections of its detector files for frames the sequence does
/// not hold, then kitti::suspicious_sequence() of the sequence and its poses (the checks every
/// command that reads a sequence shares).
std::vector<std::string> suspicious_input(const Source& source);

/// Opens dir (a KITTI root, a tracking training dir, a raw drive...).  Errors name the file.
kitti::Expected<Source> open_source(const std::string& dir, const SourceOptions& options);

/// The camera model of a frame (its calibration's P2 and velodyne -> rectified camera).
label::CameraModel camera_of(const kitti::Frame& frame);

/// Auto-discovery of the detector files when none is given: the files of one detector
/// family (folder names <family>_<Class> form one family: rrc_Car + rrc_Pedestrian).  With
/// `family` the files of that family (or of that exact folder); otherwise the first family
/// found of: rrc, yolox (KITTI-trained camera detectors), yolov8s_coco_filtered, another
/// YOLO, kitti_2d (what `otl synth` writes), any other but pointrcnn (a LiDAR detector, used
/// only when asked for).  Empty when none fits.
std::vector<const kitti::DetectorFile*> pick_detectors(const std::vector<kitti::DetectorFile>& files,
                                                       const std::string& sequence, const std::string& family = "");

/// The ground-truth 2D boxes (label_02 x1..y2) of a frame as detections of score 1: Car, Van
/// -> car; Pedestrian, Person_sitting -> pedestrian; Cyclist -> cyclist; others left out.
std::vector<kitti::Detection> ground_truth_detections(const kitti::Frame& frame);

/// One line per detector file: "detections: PATH (FORMAT[, CLASS]): N used[, ...]".
std::string describe_detection_files(const Source& source);

}  // namespace otl::replay
