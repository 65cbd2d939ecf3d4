// Real data: KITTI tracking training sequence 0000, frames 100-129, measurements = the
// label_02 box centres in the velodyne frame ("gt-centres", through otl::kitti).  Every
// ground-truth track that lasts >= 10 frames must keep one tracker id for >= 80 % of its frames.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "otl/kitti/calibration.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/oxts.hpp"
#include "test_track_support.hpp"

using namespace otl::track;
using otl::track::test::TrackerHarness;

namespace {

struct GtObject {
  int frame = 0;
  int track_id = 0;
  otl::Box3 box;  ///< velodyne frame
};

std::string data_dir() {
  const char* env = std::getenv("OTL_DATA_DIR");
  return env != nullptr ? std::string(env) : std::string(OTL_DEFAULT_DATA_DIR);
}

std::vector<GtObject> gt_objects(const std::vector<otl::kitti::Label>& labels, const otl::kitti::Calibration& calib) {
  std::vector<GtObject> out;
  for (const otl::kitti::Label& label : labels) {
    if (label.dont_care() || label.track_id < 0) continue;
    out.push_back(GtObject{label.frame, label.track_id, otl::kitti::label_box_velodyne(label, calib)});
  }
  return out;
}

struct Continuity {
  int frames = 0;
  int majority = 0;
};

/// Runs frames [first, last] and returns per GT track: frames present, frames associated
/// with its most frequent tracker id.
std::map<int, Continuity> run_sequence(const std::vector<GtObject>& gt, int first, int last,
                                       const std::vector<otl::RigidTransform>* poses) {
  TrackerHarness h;
  std::map<int, std::map<std::uint32_t, int>> ids_of;
  std::map<int, int> frames_of;
  for (int f = first; f <= last; ++f) {
    std::vector<Measurement> meas;
    for (const GtObject& o : gt) {
      if (o.frame != f) continue;
      Measurement m = otl::track::test::measurement(o.box.center.x(), o.box.center.y(),
                                                    static_cast<std::uint32_t>(o.track_id));
      m.z_m = o.box.center.z();
      m.box = o.box;
      meas.push_back(m);
      ++frames_of[o.track_id];
    }
    const otl::RigidTransform* pose = poses != nullptr ? &(*poses)[static_cast<std::size_t>(f)] : nullptr;
    REQUIRE(h.step(0.1 * f, static_cast<std::uint32_t>(f), meas, pose) == otl::Status::ok);
    for (const Track* t : h.alive()) {
      if (t->history.size() == 0 || t->history.back().frame != static_cast<std::uint32_t>(f)) continue;
      ++ids_of[static_cast<int>(t->history.back().measurement_index)][t->id];
    }
  }
  std::map<int, Continuity> out;
  for (const auto& kv : frames_of) {
    Continuity c;
    c.frames = kv.second;
    for (const auto& id : ids_of[kv.first]) c.majority = std::max(c.majority, id.second);
    out[kv.first] = c;
  }
  return out;
}

void check_continuity(const std::map<int, Continuity>& result, const char* mode) {
  int long_tracks = 0;
  for (const auto& kv : result) {
    if (kv.second.frames < 10) continue;
    ++long_tracks;
    const double fraction = static_cast<double>(kv.second.majority) / kv.second.frames;
    WARN(mode << ": GT track " << kv.first << " frames " << kv.second.frames << ", one id for " << fraction * 100.0
              << " %");
    CHECK(fraction >= 0.8);
  }
  CHECK(long_tracks >= 5);  // 0, 1, 3, 5, 6, 9 in frames 100..129
}

}  // namespace

TEST_CASE("KITTI tracking 0000 frames 100-129, gt-centres: long tracks keep one id", "[track][kitti]") {
  const std::string dir = data_dir() + "/tracking/training";
  auto calib = otl::kitti::read_calibration(dir + "/calib/0000.txt");
  if (!calib) {
    WARN("SKIPPED: KITTI tracking sample not found under " << dir << " (set OTL_DATA_DIR): " << calib.error().message);
    return;
  }
  auto labels = otl::kitti::read_tracking_labels(dir + "/label_02/0000.txt");
  REQUIRE(labels.ok());
  const std::vector<GtObject> gt = gt_objects(labels.value(), calib.value());
  REQUIRE(gt.size() > 100);
  SECTION("sensor frame (reference: no ego compensation)") {
    check_continuity(run_sequence(gt, 100, 129, nullptr), "sensor frame");
  }
  SECTION("world frame from the oxts ego pose") {
    auto oxts = otl::kitti::read_oxts(dir + "/oxts/0000.txt");
    REQUIRE(oxts.ok());
    REQUIRE(oxts.value().size() >= 130);
    const std::vector<otl::RigidTransform> poses = otl::kitti::velodyne_poses(oxts.value(), calib.value(), 100);
    check_continuity(run_sequence(gt, 100, 129, &poses), "world frame");
  }
}
