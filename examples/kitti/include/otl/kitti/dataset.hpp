#pragma once
// Recognises what a directory holds: a tracking training dir (velodyne/<seq>/), an object
// training dir (velodyne/*.bin or velodyne_reduced/), a raw drive (velodyne_points/data/),
// a raw date dir (calib_cam_to_cam.txt + drives), a benchmark dir holding training/, or a
// dataset root holding tracking/, object/, raw/ (and detections/tracking/training/).

#include <string>
#include <vector>

#include "otl/kitti/detections.hpp"
#include "otl/kitti/error.hpp"
#include "otl/kitti/sequence.hpp"

namespace otl::kitti {

struct DatasetGroup {
  SequenceKind kind = SequenceKind::tracking;
  std::string path;      ///< training dir (tracking, object) or drive dir (raw)
  std::string sequence;  ///< tracking sequence ("0000"); empty otherwise
};

/// A detector output file found next to a tracking sequence:
/// <root>/detections/tracking/training/<detector>/<seq>.txt or <training>/detections/<detector>/<seq>.txt.
struct DetectorFile {
  std::string detector;  ///< the directory name, e.g. "pointrcnn_Car"
  std::string path;
  std::string sequence;
  DetectionFormat format = DetectionFormat::kitti;  ///< guessed from the first line
  DetectionClass cls = DetectionClass::other;       ///< from a class suffix of the name (rrc_Car -> car)
};

struct DatasetLayout {
  std::vector<DatasetGroup> groups;
  std::vector<DetectorFile> detector_files;
};

/// Error "path: not a KITTI tracking, object or raw directory (...)" when nothing matches.
Expected<DatasetLayout> discover_dataset(const std::string& path);

}  // namespace otl::kitti
