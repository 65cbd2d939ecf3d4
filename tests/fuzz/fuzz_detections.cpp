// libFuzzer target: the detection readers `otl replay`, `otl info` and `otl track` share
// (kitti, pointrcnn, yolov8 and 2d formats, the format guess, the per-class counts) on
// arbitrary text.  Accepted detections are finite, filed under their own frame, and counted
// once each.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "otl/kitti/detections.hpp"

namespace {

void check(const otl::kitti::DetectionsByFrame& frames) {
  std::size_t total = 0;
  for (const auto& [frame, detections] : frames) {
    for (const otl::kitti::Detection& d : detections) {
      if (d.frame != frame) __builtin_trap();
      const otl::Box2& b = d.box;
      if (!std::isfinite(b.x1) || !std::isfinite(b.y1) || !std::isfinite(b.x2) || !std::isfinite(b.y2) ||
          !std::isfinite(d.score)) {
        __builtin_trap();
      }
      ++total;
    }
  }
  std::size_t counted = 0;
  for (std::size_t n : otl::kitti::count_by_class(frames)) counted += n;
  if (counted != total) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  otl::kitti::DetectionFormat guessed = otl::kitti::DetectionFormat::kitti;
  const bool has_guess = otl::kitti::guess_detection_format(text, guessed);
  for (auto format : {otl::kitti::DetectionFormat::kitti, otl::kitti::DetectionFormat::pointrcnn,
                      otl::kitti::DetectionFormat::yolov8, otl::kitti::DetectionFormat::one_class_2d}) {
    const auto parsed = otl::kitti::parse_detections(text, "fuzz.txt", format, 7, otl::kitti::DetectionClass::pedestrian);
    if (parsed.ok()) check(parsed.value());
  }
  (void)has_guess;
  return 0;
}
