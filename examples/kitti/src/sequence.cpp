#include "otl/kitti/sequence.hpp"

#include <algorithm>
#include <map>

#include "files.hpp"

namespace otl::kitti {
namespace {

using detail::join;

struct FrameFile {
  int index = 0;
  std::string name;  ///< file name without the directory, e.g. "000100.bin"
  std::string path;
};

/// The .bin files of dir in frame order; error when dir is missing, a name is not a number or
/// two names are the same number.
Expected<std::vector<FrameFile>> frame_files(const std::string& dir) {
  if (!detail::is_directory(dir)) return error_at(dir, 0, "no such directory");
  std::vector<FrameFile> files;
  for (const std::string& name : detail::files_with_extension(dir, ".bin")) {
    FrameFile file{0, name, join(dir, name)};
    if (!detail::frame_number(name, file.index)) return error_at(file.path, 0, "file name is not a frame number");
    files.push_back(file);
  }
  std::sort(files.begin(), files.end(), [](const FrameFile& a, const FrameFile& b) { return a.index < b.index; });
  // "12.bin" and "0012.bin" are one frame twice: which cloud is meant is unknowable.
  for (std::size_t i = 1; i < files.size(); ++i) {
    if (files[i].index == files[i - 1].index) {
      return error_at(files[i].path, 0, "frame number " + std::to_string(files[i].index) + " also names " +
                                            files[i - 1].name);
    }
  }
  return files;
}

Frame make_frame(const FrameFile& file, std::shared_ptr<const Calibration> calibration) {
  Frame frame;
  frame.index = file.index;
  frame.timestamp_s = file.index * kFramePeriodS;
  frame.cloud_path = file.path;
  frame.calibration = std::move(calibration);
  return frame;
}

/// The frames of one cloud directory sharing one calibration.
Expected<std::vector<Frame>> frames_of(const std::string& cloud_dir, const Expected<Calibration>& calibration) {
  if (!calibration) return calibration.error();
  auto files = frame_files(cloud_dir);
  if (!files) return files.error();
  const auto shared = std::make_shared<const Calibration>(calibration.value());
  std::vector<Frame> frames;
  for (const FrameFile& file : files.value()) frames.push_back(make_frame(file, shared));
  return frames;
}

/// Returns the number of labels for frames the sequence does not hold (no cloud file).
std::size_t attach_labels(const std::vector<Label>& labels, const std::string& path, std::vector<Frame>& frames) {
  std::map<int, Frame*> by_index;
  for (Frame& frame : frames) {
    frame.has_labels = true;
    frame.labels_path = path;
    by_index[frame.index] = &frame;
  }
  std::size_t without_frame = 0;
  for (const Label& label : labels) {
    const auto found = by_index.find(label.frame);
    if (found != by_index.end()) {
      found->second->labels.push_back(label);
    } else {
      ++without_frame;
    }
  }
  return without_frame;
}

void attach_oxts(std::vector<Frame>& frames, const std::vector<OxtsRecord>& records) {
  for (Frame& frame : frames) {
    if (frame.index >= 0 && static_cast<std::size_t>(frame.index) < records.size()) {
      frame.oxts = records[static_cast<std::size_t>(frame.index)];
    }
  }
}

/// Detections of a whole-sequence file, attached by frame number.
Expected<bool> attach_detection_file(const std::optional<DetectionSource>& source, std::vector<Frame>& frames) {
  if (!source) return true;
  auto detections = read_detections(source->path, source->format, kWholeSequence, source->cls);
  if (!detections) return detections.error();
  for (Frame& frame : frames) {
    const auto found = detections.value().find(frame.index);
    if (found != detections.value().end()) frame.detections = found->second;
  }
  return true;
}

/// out with its oxts records (attached to the frames by number) and a detection file.
Expected<Sequence> with_oxts_and_detections(Sequence out, Expected<std::vector<OxtsRecord>> oxts,
                                            const std::optional<DetectionSource>& detections) {
  if (!oxts) return oxts.error();
  out.oxts = oxts.take();
  attach_oxts(out.frames, out.oxts);
  auto attached = attach_detection_file(detections, out.frames);
  if (!attached) return attached.error();
  return out;
}

Expected<bool> attach_raw_timestamps(const std::string& path, std::vector<Frame>& frames) {
  if (!detail::is_regular_file(path)) return true;
  auto timestamps = read_timestamps(path);
  if (!timestamps) return timestamps.error();
  for (Frame& frame : frames) {
    if (frame.index < 0 || static_cast<std::size_t>(frame.index) >= timestamps.value().size()) {
      return error_at(path, 0, "no timestamp for frame " + std::to_string(frame.index));
    }
    frame.timestamp_s = timestamps.value()[static_cast<std::size_t>(frame.index)];
  }
  return true;
}

/// Raw drives keep one oxts record a file: oxts/data/0000000000.txt ...
Expected<std::vector<OxtsRecord>> read_raw_oxts(const std::string& dir) {
  std::vector<OxtsRecord> records;
  for (const std::string& name : detail::files_with_extension(dir, ".txt")) {
    auto file = read_oxts(join(dir, name));
    if (!file) return file.error();
    records.insert(records.end(), file.value().begin(), file.value().end());
  }
  return records;
}

/// Frame files of the object benchmark: velodyne/ first, velodyne_reduced/ for ids it lacks.
Expected<std::vector<FrameFile>> object_frame_files(const std::string& training_dir) {
  std::map<int, FrameFile> by_index;
  bool any_dir = false;
  for (const char* sub : {"velodyne", "velodyne_reduced"}) {
    const std::string dir = join(training_dir, sub);
    if (!detail::is_directory(dir)) continue;
    any_dir = true;
    auto files = frame_files(dir);
    if (!files) return files.error();
    for (const FrameFile& file : files.value()) by_index.emplace(file.index, file);
  }
  if (!any_dir) return error_at(join(training_dir, "velodyne"), 0, "no such directory (nor velodyne_reduced)");
  std::vector<FrameFile> files;
  for (const auto& entry : by_index) files.push_back(entry.second);
  return files;
}

Expected<Frame> open_object_frame(const std::string& training_dir, const FrameFile& file,
                                  const std::optional<DetectionSource>& detections) {
  const std::string id = detail::stem(file.name);
  auto calibration = read_calibration(join(join(training_dir, "calib"), id + ".txt"));
  if (!calibration) return calibration.error();
  Frame frame = make_frame(file, std::make_shared<const Calibration>(calibration.value()));
  const std::string label_path = join(join(training_dir, "label_2"), id + ".txt");
  if (detail::is_regular_file(label_path)) {
    auto labels = read_object_labels(label_path);
    if (!labels) return labels.error();
    frame.labels = labels.value();
    frame.has_labels = true;
    frame.labels_path = label_path;
  }
  const std::string detection_path = detections ? join(detections->path, id + ".txt") : std::string();
  if (detections && detail::is_regular_file(detection_path)) {
    auto found = read_detections(detection_path, detections->format, frame.index);
    if (!found) return found.error();
    for (const auto& entry : found.value()) {
      frame.detections.insert(frame.detections.end(), entry.second.begin(), entry.second.end());
    }
  }
  return frame;
}

}  // namespace

const char* to_string(SequenceKind kind) noexcept {
  switch (kind) {
    case SequenceKind::tracking: return "tracking";
    case SequenceKind::object: return "object";
    case SequenceKind::raw: return "raw";
  }
  return "?";
}

Expected<Sequence> open_tracking_sequence(const std::string& training_dir, const std::string& sequence,
                                          const std::optional<DetectionSource>& detections) {
  Sequence out;
  out.kind = SequenceKind::tracking;
  out.name = sequence;
  out.path = training_dir;
  const std::string file = sequence + ".txt";
  auto frames = frames_of(join(join(training_dir, "velodyne"), sequence),
                          read_calibration(join(join(training_dir, "calib"), file)));
  if (!frames) return frames.error();
  out.frames = frames.take();
  const std::string label_path = join(join(training_dir, "label_02"), file);
  if (detail::is_regular_file(label_path)) {
    auto labels = read_tracking_labels(label_path);
    if (!labels) return labels.error();
    out.labels_without_frame = attach_labels(labels.value(), label_path, out.frames);
  }
  const std::string oxts_path = join(join(training_dir, "oxts"), file);
  return with_oxts_and_detections(std::move(out),
                                  detail::is_regular_file(oxts_path) ? read_oxts(oxts_path)
                                                                     : Expected<std::vector<OxtsRecord>>(std::vector<OxtsRecord>()),
                                  detections);
}

Expected<Sequence> open_raw_drive(const std::string& drive_dir, const std::optional<DetectionSource>& detections) {
  Sequence out;
  out.kind = SequenceKind::raw;
  out.name = detail::directory_name(drive_dir);
  out.path = drive_dir;
  const std::string cloud_root = join(drive_dir, "velodyne_points");
  auto frames = frames_of(join(cloud_root, "data"), read_raw_calibration(drive_dir));
  if (!frames) return frames.error();
  out.frames = frames.take();
  auto timed = attach_raw_timestamps(join(cloud_root, "timestamps.txt"), out.frames);
  if (!timed) return timed.error();
  return with_oxts_and_detections(std::move(out), read_raw_oxts(join(join(drive_dir, "oxts"), "data")), detections);
}

Expected<Sequence> open_object_benchmark(const std::string& training_dir,
                                         const std::optional<DetectionSource>& detections) {
  Sequence out;
  out.kind = SequenceKind::object;
  out.name = "object";
  out.path = training_dir;
  auto files = object_frame_files(training_dir);
  if (!files) return files.error();
  for (const FrameFile& file : files.value()) {
    auto frame = open_object_frame(training_dir, file, detections);
    if (!frame) return frame.error();
    out.frames.push_back(frame.take());
  }
  return out;
}

}  // namespace otl::kitti
