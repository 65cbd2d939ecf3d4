// otl view: one velodyne frame's bird's-eye picture (PNG) with the report's drawing code
// (otl::report::render): points, ground-truth boxes dashed (--labels), predicted boxes solid
// (--predictions, e.g. the KITTI object results `otl replay` exports), the camera's field of
// view, range rings, a metre scale.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cluster_frame.hpp"
#include "args.hpp"
#include "command.hpp"
#include "otl/kitti/calibration.hpp"
#include "otl/kitti/ground_truth.hpp"
#include "otl/kitti/label_input.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/velodyne.hpp"
#include "otl/report/bev.hpp"

namespace otl::cli {
namespace {

constexpr const char* kName = "view";

struct ViewOptions {
  std::string frame_path;
  std::string out;
  std::string calib;
  std::string labels;
  std::string predictions;
  long frame = -1;  ///< tracking files: the frame to draw; -1 = the number in FRAME.bin's name
  report::PointShade shade = report::PointShade::intensity;
};

/// Parses args into options; returns -1 on success or the exit code of a usage error.
int parse(const Args& args, ViewOptions& o) {
  ParsedArgs p;
  const int usage = parse_or_report(spec_of(kName), args, p);
  if (usage >= 0) return usage;
  o.frame_path = p.inputs.front();
  o.out = p.text("--out");
  o.calib = p.text("--calib");
  o.labels = p.text("--labels");
  o.predictions = p.text("--predictions");
  if (p.has("--frame")) o.frame = static_cast<long>(p.integer("--frame"));
  o.shade = p.text("--shade") == "height" ? report::PointShade::height : report::PointShade::intensity;
  if ((!o.labels.empty() || !o.predictions.empty()) && o.calib.empty()) {
    return usage_error(kName, "--labels and --predictions need --calib (their boxes are in the camera frame)");
  }
  if (o.out.empty()) o.out = std::filesystem::path(o.frame_path).stem().string() + ".png";
  return -1;
}

/// The frame number a tracking file's lines are picked by: --frame, else FRAME.bin's name.
bool frame_number(const ViewOptions& o, long& out) {
  if (o.frame >= 0) {
    out = o.frame;
    return true;
  }
  return parse_count(std::filesystem::path(o.frame_path).stem().string(), 0, 999999, out);
}

/// A KITTI object file (label_2: 15 columns, results: 16) or a tracking one (label_02: 17,
/// results: 18), told apart by the first line's column count; the boxes of this frame.
bool read_boxes(const std::string& path, const ViewOptions& o, const kitti::Calibration& calib,
                std::vector<report::BevBox>& out, std::size_t& count, std::string& error) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    error = path + ": cannot open";
    return false;
  }
  char line[1024] = {};
  const bool has_line = std::fgets(line, sizeof line, f) != nullptr;
  std::fclose(f);
  std::size_t columns = 0;
  for (std::size_t i = 0; has_line && line[i] != '\0'; ++i) {
    const bool space = line[i] == ' ' || line[i] == '\t' || line[i] == '\n' || line[i] == '\r';
    if (!space && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) ++columns;
  }
  const bool tracking = columns >= 17;
  auto labels = tracking ? kitti::read_tracking_labels(path) : kitti::read_object_labels(path);
  if (!labels) {
    error = labels.error().message;
    return false;
  }
  long frame = -1;
  if (tracking && !frame_number(o, frame)) {
    error = path + ": a tracking file holds every frame: give --frame N (FRAME.bin's name is not a number)";
    return false;
  }
  for (const kitti::Label& label : labels.value()) {
    if (label.dont_care() || (tracking && label.frame != frame)) continue;
    report::BevBox box;
    box.box = kitti::label_box_velodyne(label, calib);
    const std::int32_t cls = kitti::learning_class(label.type);
    box.predicted_class = cls >= 0 ? static_cast<std::uint32_t>(cls) : report::kUnlabelled;
    out.push_back(box);
    ++count;
  }
  return true;
}

}  // namespace

int run_view(const Args& args) {
  ViewOptions o;
  const int usage = parse(args, o);
  if (usage >= 0) return usage;
  auto cloud = kitti::read_velodyne(o.frame_path);
  if (!cloud) {
    std::fprintf(stderr, "otl view: %s\n", cloud.error().message.c_str());
    return kExitFailure;
  }
  report::BevFrame frame;
  const std::vector<PointXYZI>& points = cloud.value().points;
  frame.points = PointView(points.data(), points.size());
  std::size_t truth = 0;
  std::size_t predicted = 0;
  if (!o.calib.empty()) {
    auto calib = kitti::read_calibration(o.calib);
    if (!calib) {
      std::fprintf(stderr, "otl view: %s\n", calib.error().message.c_str());
      return kExitFailure;
    }
    std::string error;
    if ((!o.labels.empty() && !read_boxes(o.labels, o, calib.value(), frame.truth, truth, error)) ||
        (!o.predictions.empty() && !read_boxes(o.predictions, o, calib.value(), frame.boxes, predicted, error))) {
      std::fprintf(stderr, "otl view: %s\n", error.c_str());
      return kExitFailure;
    }
    frame.draw_fov = kitti::camera_fov_yaw(kitti::camera_model(calib.value()), frame.fov_left_yaw_rad,
                                           frame.fov_right_yaw_rad);
  }
  frame.caption = std::filesystem::path(o.frame_path).filename().string();
  report::BevConfig config;
  config.shade = o.shade;
  report::BevImage image;
  if (image.init(config) != Status::ok) {
    std::fprintf(stderr, "otl view: bird's-eye view configuration refused\n");
    return kExitFailure;
  }
  report::render(frame, image);
  std::string error;
  if (!image.write_png(o.out, error)) {
    std::fprintf(stderr, "otl view: %s\n", error.c_str());
    return kExitFailure;
  }
  std::printf("otl view: %s: %zu points, %zu ground-truth boxes, %zu predicted boxes -> %s (%ux%u px, %.2f m/px)\n",
              o.frame_path.c_str(), points.size(), truth, predicted, o.out.c_str(), image.width(), image.height(),
              static_cast<double>(config.metres_per_px));
  return kExitOk;
}

}  // namespace otl::cli
