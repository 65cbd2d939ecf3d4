// libFuzzer target: every text reader of the KITTI calibration (object, tracking and raw
// layouts) on arbitrary text; the label, oxts, timestamp and detection parsers share the
// same line and number code and run on the same input.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "otl/kitti/calibration.hpp"
#include "otl/kitti/detections.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/oxts.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto calibration = otl::kitti::parse_calibration(text, "fuzz.txt");
  if (calibration.ok()) {
    otl::Vec2f pixel;
    calibration.value().velo_to_image().project(otl::Vec3f(10.0F, 0.0F, 0.0F), pixel);
    const auto labels = otl::kitti::parse_tracking_labels(text, "fuzz.txt");
    (void)labels;
  }
  const otl::kitti::NamedText named{text, "fuzz.txt"};
  (void)otl::kitti::parse_raw_calibration(named, named, named);
  const auto labels = otl::kitti::parse_object_labels(text, "fuzz.txt");
  if (labels.ok() && calibration.ok()) {
    for (const auto& label : labels.value()) (void)otl::kitti::label_box_velodyne(label, calibration.value());
  }
  (void)otl::kitti::parse_oxts(text, "fuzz.txt");
  (void)otl::kitti::parse_timestamps(text, "fuzz.txt");
  for (auto format : {otl::kitti::DetectionFormat::kitti, otl::kitti::DetectionFormat::pointrcnn,
                      otl::kitti::DetectionFormat::yolov8, otl::kitti::DetectionFormat::one_class_2d}) {
    (void)otl::kitti::parse_detections(text, "fuzz.txt", format, 0, otl::kitti::DetectionClass::car);
  }
  return 0;
}
