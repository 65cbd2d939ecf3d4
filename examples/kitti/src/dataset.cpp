#include "otl/kitti/dataset.hpp"

#include "files.hpp"
#include "text.hpp"

namespace otl::kitti {
namespace {

using detail::is_directory;
using detail::join;

bool is_raw_drive(const std::string& dir) { return is_directory(join(join(dir, "velodyne_points"), "data")); }
bool is_raw_date(const std::string& dir) { return detail::is_regular_file(join(dir, "calib_cam_to_cam.txt")); }
bool is_tracking_training(const std::string& dir) {
  return is_directory(join(dir, "calib")) && !detail::subdirectories(join(dir, "velodyne")).empty();
}
bool is_object_training(const std::string& dir) {
  return is_directory(join(dir, "calib")) &&
         (!detail::files_with_extension(join(dir, "velodyne"), ".bin").empty() ||
          is_directory(join(dir, "velodyne_reduced")));
}

/// Detector files <detections_dir>/<detector>/<seq>.txt whose format the first line tells.
void find_detector_files(const std::string& detections_dir, const std::string& sequence, DatasetLayout& layout) {
  for (const std::string& detector : detail::subdirectories(detections_dir)) {
    DetectorFile file{detector, join(join(detections_dir, detector), sequence + ".txt"), sequence,
                      DetectionFormat::kitti};
    auto text = detail::read_text_file(file.path);
    if (!text) continue;
    // An unrecognised first line keeps kitti: its parser then names the bad line.
    guess_detection_format(text.value(), file.format);
    class_of_detector_name(detector, file.cls);
    layout.detector_files.push_back(file);
  }
}

void add_tracking(const std::string& training_dir, DatasetLayout& layout) {
  const std::string root = detail::parent_directory(detail::parent_directory(training_dir));
  for (const std::string& sequence : detail::subdirectories(join(training_dir, "velodyne"))) {
    layout.groups.push_back(DatasetGroup{SequenceKind::tracking, training_dir, sequence});
    find_detector_files(join(training_dir, "detections"), sequence, layout);
    find_detector_files(join(join(join(root, "detections"), "tracking"), "training"), sequence, layout);
  }
}

void add_raw_date(const std::string& date_dir, DatasetLayout& layout) {
  for (const std::string& drive : detail::subdirectories(date_dir)) {
    const std::string drive_dir = join(date_dir, drive);
    if (is_raw_drive(drive_dir)) layout.groups.push_back(DatasetGroup{SequenceKind::raw, drive_dir, ""});
  }
}

/// Adds every group dir holds; false when it holds none of the known layouts.
bool add_groups(const std::string& dir, DatasetLayout& layout) {
  const std::size_t before = layout.groups.size();
  if (is_raw_drive(dir)) {
    layout.groups.push_back(DatasetGroup{SequenceKind::raw, dir, ""});
  } else if (is_raw_date(dir)) {
    add_raw_date(dir, layout);
  } else if (is_tracking_training(dir)) {
    add_tracking(dir, layout);
  } else if (is_object_training(dir)) {
    layout.groups.push_back(DatasetGroup{SequenceKind::object, dir, ""});
  } else if (is_directory(join(dir, "training"))) {
    add_groups(join(dir, "training"), layout);
  } else {
    // A dataset root: tracking/, object/, raw/<date>/.
    for (const char* benchmark : {"tracking", "object"}) {
      if (is_directory(join(dir, benchmark))) add_groups(join(dir, benchmark), layout);
    }
    for (const std::string& date : detail::subdirectories(join(dir, "raw"))) add_raw_date(join(join(dir, "raw"), date), layout);
  }
  return layout.groups.size() > before;
}

}  // namespace

Expected<DatasetLayout> discover_dataset(const std::string& path) {
  if (!is_directory(path)) return error_at(path, 0, "no such directory");
  DatasetLayout layout;
  if (!add_groups(path, layout)) {
    return error_at(path, 0,
                    "not a KITTI tracking, object or raw directory (expected velodyne/<seq>/, velodyne/*.bin, "
                    "velodyne_points/data/, calib_cam_to_cam.txt, training/, or tracking/, object/, raw/)");
  }
  return layout;
}

std::string describe_groups(const DatasetLayout& layout) {
  std::string present;
  for (const DatasetGroup& g : layout.groups) {
    present += (present.empty() ? "" : ", ") + std::string(to_string(g.kind)) +
               (g.sequence.empty() ? std::string() : " --sequence " + g.sequence);
  }
  return present;
}

Expected<std::string> find_tracking_sequence(const std::string& path, const std::string& sequence) {
  auto layout = discover_dataset(path);
  if (!layout) return layout.error();
  for (const DatasetGroup& g : layout.value().groups) {
    if (g.kind == SequenceKind::tracking && g.sequence == sequence) return g.path;
  }
  const std::string present = describe_groups(layout.value());
  return Error{path + ": no tracking sequence " + sequence + " found" + (present.empty() ? "" : "; present: " + present)};
}

}  // namespace otl::kitti
