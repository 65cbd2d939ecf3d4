#pragma once
// Sequence walker: the frames of a KITTI directory in order, each with its timestamp, cloud
// path, calibration, labels and (optionally) detections.  Clouds are not loaded: call
// read_velodyne(frame.cloud_path) while walking.
//
//   tracking  <training>/velodyne/<seq>/*.bin, calib/<seq>.txt, label_02/<seq>.txt (optional),
//             oxts/<seq>.txt (optional); timestamp = frame * 0.1 s (KITTI ships none).
//   raw       <drive>/velodyne_points/data/*.bin, calibration in <drive>/.. (the date dir),
//             velodyne_points/timestamps.txt (else frame * 0.1 s), oxts/data/*.txt (optional).
//   object    <training>/velodyne/*.bin or velodyne_reduced/*.bin, each frame with its own
//             calib/<id>.txt and label_2/<id>.txt (optional); timestamp = id * 0.1 s.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "otl/kitti/calibration.hpp"
#include "otl/kitti/detections.hpp"
#include "otl/kitti/error.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/oxts.hpp"

namespace otl::kitti {

enum class SequenceKind { tracking, object, raw };
const char* to_string(SequenceKind kind) noexcept;

/// Where the detections of a sequence are: for tracking a file (<dir>/<seq>.txt), for raw
/// a file, for object a directory of per-frame KITTI results files (<dir>/<id>.txt).
struct DetectionSource {
  std::string path;
  DetectionFormat format = DetectionFormat::kitti;
  DetectionClass cls = DetectionClass::other;  ///< the class of a 2d (one-class) file
};

struct Frame {
  int index = 0;             ///< frame number from the file name
  double timestamp_s = 0.0;  ///< raw: from timestamps.txt; else index * 0.1
  std::string cloud_path;
  std::shared_ptr<const Calibration> calibration;  ///< never null
  bool has_labels = false;                         ///< a label file covers this frame
  std::string labels_path;                         ///< that file (Label::line is a line of it)
  std::vector<Label> labels;
  std::vector<Detection> detections;
  std::optional<OxtsRecord> oxts;
};

struct Sequence {
  SequenceKind kind = SequenceKind::tracking;
  std::string name;  ///< "0000", the drive directory name, or "object"
  std::string path;  ///< the directory that was opened
  std::vector<Frame> frames;
  std::vector<OxtsRecord> oxts;  ///< every record of the oxts file(s), also for frames without clouds
  std::size_t labels_without_frame = 0;  ///< tracking labels of frames that have no cloud file (not attached)
};

Expected<Sequence> open_tracking_sequence(const std::string& training_dir, const std::string& sequence,
                                          const std::optional<DetectionSource>& detections = std::nullopt);
Expected<Sequence> open_raw_drive(const std::string& drive_dir,
                                  const std::optional<DetectionSource>& detections = std::nullopt);
Expected<Sequence> open_object_benchmark(const std::string& training_dir,
                                         const std::optional<DetectionSource>& detections = std::nullopt);

/// The nominal 10 Hz KITTI frame period, for layouts without timestamps.
constexpr double kFramePeriodS = 0.1;

}  // namespace otl::kitti
