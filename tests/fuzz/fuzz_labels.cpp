// libFuzzer target: the ground-truth label readers (tracking label_02 and object label_2)
// on arbitrary text, unconditionally (fuzz_calib reaches the tracking reader only behind a
// valid calibration); accepted labels turn into velodyne boxes and print back as lines the
// reader accepts again.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "otl/kitti/calibration.hpp"
#include "otl/kitti/labels.hpp"

namespace {

const otl::kitti::Calibration& calibration() {
  // KITTI tracking sequence 0000's calibration, rounded.
  static const otl::kitti::Calibration calib = [] {
    const auto parsed = otl::kitti::parse_calibration(
        "P0: 721.5 0 609.6 0 0 721.5 172.9 0 0 0 1 0\n"
        "P1: 721.5 0 609.6 -387.6 0 721.5 172.9 0 0 0 1 0\n"
        "P2: 721.5 0 609.6 44.86 0 721.5 172.9 0.2164 0 0 1 0.002746\n"
        "P3: 721.5 0 609.6 -339.5 0 721.5 172.9 2.2 0 0 1 0.002733\n"
        "R_rect 0.9999 0.0098 -0.0074 -0.0099 0.9999 -0.0043 0.0074 0.0044 1\n"
        "Tr_velo_cam 0.0075 -1 -0.0006 -0.0040 0.0148 0.0007 -0.9999 -0.0763 0.9999 0.0075 0.0148 -0.2718\n"
        "Tr_imu_velo 1 0.0008 -0.002 -0.8087 -0.0008 0.9999 -0.0148 0.3196 0.002 0.0148 0.9999 -0.7997\n",
        "calib.txt");
    if (!parsed.ok()) __builtin_trap();
    return parsed.value();
  }();
  return calib;
}

void use(const otl::kitti::Label& label, bool tracking) {
  if (label.dont_care()) return;
  const otl::Box3 box = otl::kitti::label_box_velodyne(label, calibration());
  (void)otl::kitti::box_contains(box, otl::Vec3f(1.0F, 2.0F, 0.0F));
  if (!tracking) return;
  const std::string line = otl::kitti::format_tracking_label(label);
  if (!otl::kitti::parse_tracking_labels(line, "again").ok()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (const auto tracking = otl::kitti::parse_tracking_labels(text, "label_02/0000.txt"); tracking.ok()) {
    for (const auto& label : tracking.value()) use(label, true);
  }
  if (const auto object = otl::kitti::parse_object_labels(text, "label_2/000000.txt"); object.ok()) {
    for (const auto& label : object.value()) use(label, false);
  }
  return 0;
}
