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

/// What a layout holds, for an error that lets the user pick: "tracking --sequence 0000, object, raw".
std::string describe_groups(const DatasetLayout& layout);

/// The training directory of tracking sequence `sequence` under `path` (a KITTI root, a
/// tracking training directory or a synth drive: what discover_dataset takes); else the error
/// "path: no tracking sequence S found; present: ...".
Expected<std::string> find_tracking_sequence(const std::string& path, const std::string& sequence);

}  // namespace otl::kitti
